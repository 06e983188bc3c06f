/// @file
/// @brief The reference method `brute`: the whole GWS by qhull, then Q1 and Q_OWS by their
/// definitions over every facet and every OWS point (docs/design.md sections 1 and 2).
#pragma once

#include <optional>

#include "graspq/hull/convex_hull.h"
#include "graspq/metrics/grasp_quality.h"
#include "graspq/types.h"

namespace graspq {

/// Tolerances and qhull options of the reference method.
struct BruteForceOptions {
  /// Force closure iff every facet offset o_j exceeds this. Offsets are in the units of the
  /// (torque-scaled) wrenches, which are O(1) for unit cone edges.
  double force_closure_tolerance = 1e-10;
  ConvexHullOptions hull;
};

/// The support function h(n) = max_v v . n of a point set (rows), for each row n of `normals`.
/// Computed in blocks so that memory stays bounded for large OWS sets.
Eigen::VectorXd supportFunction(const Eigen::Ref<const WrenchPoints>& points,
                                const Eigen::Ref<const WrenchPoints>& normals);
/// The same, or nullopt once the steady clock is past `deadline` (checked before each block of
/// 2,048 points, each block costing 2,048 x normals dot products).
std::optional<Eigen::VectorXd> supportFunction(const Eigen::Ref<const WrenchPoints>& points,
                                               const Eigen::Ref<const WrenchPoints>& normals, Deadline deadline);

/// Q_K = min over facets j with support(j) > 0 of offsets(j) / support(j): the largest inflation
/// of a disturbance set K (support(j) = h_K(n_j)) inside a hull; +inf if no facet has h_K > 0.
double minimumInflation(const Eigen::Ref<const Eigen::VectorXd>& offsets, const Eigen::Ref<const Eigen::VectorXd>& support);

/// Q1 and Q_OWS of a grasp from its full hull. qhull is stopped by options.hull.max_facets
/// (kLimitExceeded) and options.hull.deadline (kTimeLimit), and the deadline is checked again
/// while h_OWS is computed on the facets.
/// @param gws  GWS points with torques divided by the torque scale (rho for the Q1 convention)
/// @param ows  OWS points with the same torque scaling (may be empty when Q_OWS is not asked for)
/// Q_OWS = min over facets with h(n_j) > 0 of o_j / h(n_j); it is invariant under the torque
/// scale because GWS and OWS are scaled alike.
GraspQuality bruteForceQuality(const Eigen::Ref<const WrenchPoints>& gws,
                               const Eigen::Ref<const WrenchPoints>& ows,
                               const MetricSelection& metrics,
                               const BruteForceOptions& options = {});

}  // namespace graspq
