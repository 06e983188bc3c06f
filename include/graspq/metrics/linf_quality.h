/// @file
/// @brief The L-infinity grasp wrench space (GraspIt!'s LInfGWS; docs/design.md, "The
/// L-infinity GWS") and its metrics: Q1, Q_OWS, Q_TWS and resistance exactly on the implicit hull
/// (ImplicitHull, method `support`), and the brute reference: the (m_1 + 1) ... (m_n + 1) points
/// enumerated, then qhull's full hull and the definitions (method `brute`).
///
/// With contact i contributing the wrenches W_i (its cone edges: d for a hard contact, 2 d for a
/// soft one, 1 for a frictionless one), the two norms of the contact forces give
///     l1:   GWS_1   = conv(W_1 U ... U W_n)                    (sum of normal forces <= 1)
///     linf: GWS_inf = conv({0} U W_1) + ... + conv({0} U W_n)   (each normal force <= 1),
/// a Minkowski sum. GWS_1 is inside GWS_inf (each w of W_i is the sum choosing w at i and 0
/// elsewhere) and GWS_inf is inside n conv({0} U W) (a sum of n points of conv({0} U W)), which
/// is n GWS_1 when the grasp is force closure. So Q_K(l1) <= Q_K(linf) <= n Q_K(l1) for every
/// disturbance set K, force closure is the same for both norms, and so is the rank.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "graspq/hull/implicit_hull.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/metrics/grasp_quality.h"
#include "graspq/metrics/support_method.h"
#include "graspq/names.h"
#include "graspq/types.h"

namespace graspq {

/// Which norm of the contact forces bounds the grasp wrench space.
enum class GwsNorm {
  kL1,    ///< the sum of the normal forces is at most 1: the hull of the union (the default)
  kLinf,  ///< each normal force is at most 1: the Minkowski sum (GraspIt!'s LInfGWS)
};

/// "l1", "linf".
std::span<const NamedValue<GwsNorm>> gwsNormNames();
std::string_view toString(GwsNorm norm);
/// @throws InputError "unknown GWS norm 'x' (available: l1, linf)".
GwsNorm parseGwsNorm(std::string_view name);

/// The most points the brute reference enumerates (prod_i (|W_i| + 1)): 4 hard contacts at
/// d = 20 make 194,481.
inline constexpr std::size_t kLinfEnumerationLimit = 200000;

/// prod_i (group_sizes[i] + 1), as a double (it can overflow any integer).
double linfPointCount(std::span<const int> group_sizes);

/// The points of GWS_inf enumerated: every sum of one element of {0} U W_i per contact, the
/// origin once (all contacts at 0), in lexicographic order of the choices (contact 0 slowest).
/// `wrenches` holds the contacts' wrenches group after group (graspWrenchPoints()).
/// @throws InputError if there would be more than `limit` points (the message names the count
/// and the limit) or the sizes do not add up to the rows.
WrenchPoints linfGwsPoints(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes,
                           std::size_t limit = kLinfEnumerationLimit);

/// The disturbance sets of one evaluation: each null when its metric is not asked for.
struct LinfDisturbances {
  const SupportFunction* ows = nullptr;     ///< Q_OWS (field qows)
  const SupportFunction* tws = nullptr;     ///< Q_TWS (field qtws)
  const SupportFunction* resist = nullptr;  ///< {-w}: resistance (field resistance)
};

/// Q1 (if metrics.q1) and the Q_K of `disturbances` of GWS_inf on one implicit hull (method
/// "support"): force closure by the rule of every method (the origin strictly inside to
/// force_closure_tolerance, rank of W >= 6), then the facet keys of SupportKey, one after the
/// other on the same hull. If the engine fails numerically and options.qhull_fallback holds,
/// the brute reference computes the values when the enumeration fits kLinfEnumerationLimit
/// (said in `message`). facets_built counts the engine's facets.
GraspQuality linfSupportQuality(ImplicitHull& engine, const Eigen::Ref<const WrenchPoints>& wrenches,
                                std::span<const int> group_sizes, const LinfDisturbances& disturbances,
                                bool want_q1, const SupportMethodOptions& options = {});
/// The same on one engine per thread.
GraspQuality linfSupportQuality(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes,
                                const LinfDisturbances& disturbances, bool want_q1,
                                const SupportMethodOptions& options = {});

/// The brute reference (method "brute"): linfGwsPoints(), then bruteForceQuality() for Q1 and
/// Q_OWS (`ows` points), and for Q_TWS (`tws` points, if any rows) and resistance (`resist`, one
/// row -w, if any) the minimum inflation over the same full hull.
/// @throws InputError past `limit` points (linfGwsPoints()).
GraspQuality linfBruteQuality(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes,
                              const Eigen::Ref<const WrenchPoints>& ows, const Eigen::Ref<const WrenchPoints>& tws,
                              const Eigen::Ref<const WrenchPoints>& resist, const MetricSelection& metrics,
                              const BruteForceOptions& options = {}, std::size_t limit = kLinfEnumerationLimit);

}  // namespace graspq
