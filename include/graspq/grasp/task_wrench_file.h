/// @file
/// @brief Task wrench spaces given as files of wrenches (`graspq eval --tws FILE`).
#pragma once

#include <filesystem>

#include "graspq/types.h"

namespace graspq {

/// Reads a task wrench space: one wrench a line, six numbers [fx fy fz tx ty tz] separated by
/// spaces, tabs or commas; blank lines and `#` comments are skipped. Forces are in the units of
/// the contact forces (unit cone edges, so a TWS of magnitude 1 is comparable with one finger's
/// force), torques are about the object's centre of mass in force x length units; graspq divides
/// them by the torque scale like every other wrench, so Q_TWS does not depend on that scale.
/// The TWS is the convex hull of the wrenches; Q_TWS = the largest t with t * TWS inside the GWS.
/// @throws InputError naming the file and line of the first malformed entry, or if it is empty.
WrenchPoints readTaskWrenchFile(const std::filesystem::path& path);

}  // namespace graspq
