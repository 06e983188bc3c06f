/// @file
/// @brief The name table of ConvexHullStatus (apart from convex_hull.h, which stays C++17-clean
/// for convex_hull.cpp, the one file that includes qhull's headers).
#pragma once

#include <span>
#include <string_view>

#include "graspq/hull/convex_hull.h"
#include "graspq/names.h"

namespace graspq {

/// "ok", "rank_deficient", "qhull_error".
std::span<const NamedValue<ConvexHullStatus>> convexHullStatusNames();
std::string_view toString(ConvexHullStatus status);

}  // namespace graspq
