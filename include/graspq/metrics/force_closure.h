/// @file
/// @brief The force-closure rule, written once for every method (docs/design.md section 1).
///
/// A grasp is force closure iff the origin is strictly inside its GWS: every facet offset o_j
/// exceeds force_closure_tolerance. A GWS of numerical rank < 6 (smallest singular value of the
/// point matrix <= rank_tolerance times the largest; any two-contact grasp) is never force
/// closure. Both are outcomes (QualityStatus::kNotForceClosure), not errors; a hull that cannot
/// be computed is kNumericalFailure with the reason.
///
/// The full hull (qhull) decides it from its facets. The partial hull decides the same thing
/// without the full hull: it grows until every one of its offsets exceeds the tolerance (then
/// every GWS offset does, since the partial hull is inside the GWS) or until it finds a facet of
/// the full GWS with offset <= tolerance. Rank deficiency needs Q1 <= sigma_6 <=
/// rank_tolerance * |GWS|_F, so the singular values are computed only when the smallest partial
/// offset is below that bound: the common case pays nothing.
#pragma once

#include <string>

#include "graspq/hull/convex_hull.h"
#include "graspq/hull/partial_hull.h"
#include "graspq/metrics/grasp_quality.h"
#include "graspq/types.h"

namespace graspq {

/// The tolerances of the rule. Every method uses the same values (their options structs carry
/// them; BruteForceOptions and SupportMethodOptions have the same defaults).
struct ForceClosureTolerances {
  /// Force closure iff every facet offset exceeds this (units of the torque-scaled wrenches,
  /// O(1) for unit cone edges).
  double force_closure_tolerance = 1e-10;
  /// Rank < 6 iff the smallest singular value is <= this times the largest (uncentred).
  double rank_tolerance = 1e-10;
};

/// The verdict: kOk (force closure), kNotForceClosure, or kNumericalFailure (the hull failed).
struct ClosureVerdict {
  QualityStatus status = QualityStatus::kOk;
  std::string message;  ///< why, unless kOk
  /// The smallest facet offset: Q1 of a force-closure grasp from the full hull (0 otherwise, and
  /// for the partial hull, whose smallest offset is not yet Q1).
  double min_offset = 0.0;
  bool forceClosure() const { return status == QualityStatus::kOk; }
};

/// The status of a grasp whose partial hull stopped with `status`: kRankDeficient and
/// kOriginOutside are kNotForceClosure, kFacetLimit and kPointLimit kLimitExceeded, kTimeLimit
/// kTimeLimit, the others kNumericalFailure.
QualityStatus qualityStatusOf(PartialHullStatus status);

/// kLimitExceeded or kTimeLimit: the grasp was refused or stopped by a bound on its work, not by
/// its numbers; methods never fall back to another engine for such a grasp.
bool isWorkLimit(QualityStatus status);

/// The rule on qhull's full hull of the GWS (rank from the hull's own check); a hull stopped by
/// ConvexHullOptions::max_facets or deadline gives kLimitExceeded or kTimeLimit.
ClosureVerdict fullHullClosure(const ConvexHull& hull, double force_closure_tolerance);

/// fullHullClosure() written into a method's result: the facet counts of a hull that was built,
/// and, unless force closure, the status and message (metrics stay 0); force_closure otherwise.
ClosureVerdict applyFullHullClosure(const ConvexHull& hull, double force_closure_tolerance, GraspQuality& result);

/// The rule on the partial hull: resets `engine` on `gws`, grows it until the origin is inside
/// (PartialHull::containOrigin) and checks the rank. On kOk the engine holds a hull whose every
/// offset exceeds the tolerance, ready for PartialHull::minimize. kNumericalFailure means the
/// engine failed (its status and message are in the verdict): callers may fall back to qhull.
ClosureVerdict partialHullClosure(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                                  const ForceClosureTolerances& tolerances);

}  // namespace graspq
