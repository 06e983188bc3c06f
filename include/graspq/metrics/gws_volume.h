/// @file
/// @brief Metric volume: the 6-D volume of the torque-scaled GWS (GraspIt!'s volume quality,
/// Dex-Net's wrench_volume), docs/design.md section 1, "Grasp matrix, resistance, volume".
#pragma once

#include <string>

#include "graspq/hull/convex_hull.h"
#include "graspq/types.h"

namespace graspq {

struct GwsVolume {
  ConvexHullStatus status = ConvexHullStatus::kOk;  ///< kRankDeficient: flat, volume 0
  std::string message;
  double volume = 0.0;
};

/// The volume of CH(gws) by qhull (its total volume of the full hull, with `options`' qhull
/// options and rank test). Never throws: a flat input is volume 0, a qhull error a status.
GwsVolume gwsVolume(const Eigen::Ref<const WrenchPoints>& gws, const ConvexHullOptions& options = {});

}  // namespace graspq
