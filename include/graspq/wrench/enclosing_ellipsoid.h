/// @file
/// @brief The minimum-volume origin-centred ellipsoid enclosing a wrench point set (the OWS's
/// ellipsoid of Borst, Fischer and Hirzinger, "Grasp planning: how to choose a suitable task
/// wrench space", ICRA 2004). A wrench-set computation: the metrics that use it are in
/// metrics/ellipsoid.h.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "graspq/names.h"
#include "graspq/types.h"

namespace graspq {

/// Tolerances and limits of minimumVolumeEnclosingEllipsoid().
struct EllipsoidOptions {
  /// Relative optimality tolerance (dimensionless). The iteration stops with weights u when
  ///   max_i g_i <= (1 + epsilon) n    and    min_{i : u_i > 0} g_i >= (1 - epsilon) n,
  /// g_i = v_i^T M(u)^-1 v_i, M(u) = sum u_i v_i v_i^T, n = 6 (Todd and Yildirim's
  /// "epsilon-approximately optimal" design). The returned ellipsoid's volume is then at most
  /// (1 + epsilon)^(n/2) times the minimum (see OriginEllipsoid::volume_ratio_bound) and the
  /// Kiefer-Wolfowitz conditions hold to epsilon.
  double epsilon = 1e-7;
  /// Bound on the total number of Wolfe-Atwood steps (toward, away and drop steps).
  long max_iterations = 1'000'000;
  /// The points are declared rank deficient (no bounded origin-centred ellipsoid encloses them
  /// with finite A) when the smallest singular value of the N x 6 point matrix (linear rank:
  /// the centre is fixed at the origin) is at most this times the largest.
  double rank_tolerance = 1e-10;
  /// Violators (points with g_i > (1 + epsilon) n) added to the working set per full pass.
  int working_set_growth = 64;
  /// M(u)^-1 and the g_i of the working set are updated by rank-one (Sherman-Morrison) formulas;
  /// they are recomputed from u by a Cholesky factorization every this many steps, to bound
  /// the drift.
  int refresh_interval = 500;
  /// Every this many Wolfe-Atwood steps, try a Newton step on the current support (the points
  /// with u_i > 0), accepted only if it increases log det M(u). Wolfe-Atwood converges linearly
  /// with a rate that degrades near the optimum (hundreds of thousands of steps at
  /// epsilon = 1e-7 on smooth meshes); these steps make the tail fast (a few hundred steps).
  /// 0 disables them (plain Wolfe-Atwood). The stopping rule does not depend on this.
  int newton_interval = 10;
};

enum class EllipsoidStatus {
  kConverged,       ///< the stopping rule of EllipsoidOptions::epsilon holds
  kIterationLimit,  ///< max_iterations reached: still a true enclosing ellipsoid, not minimal
  kRankDeficient,   ///< the points span fewer than 6 dimensions (or there are none): no A
  kNumericalFailure,  ///< M(u) could not be factorized (message says where): no A
};

/// The status names ("converged", "iteration_limit", "rank_deficient", "numerical_failure"): the
/// spelling of QualityStatus's table, words joined by underscores.
std::span<const NamedValue<EllipsoidStatus>> ellipsoidStatusNames();
std::string_view toString(EllipsoidStatus status);

/// An origin-centred ellipsoid E = {x : x^T A x <= 1} enclosing a point set.
struct OriginEllipsoid {
  EllipsoidStatus status = EllipsoidStatus::kRankDeficient;
  std::string message;  ///< why, when status is not kConverged
  int rank = 0;         ///< numerical (linear) rank of the points
  /// A, symmetric positive definite, scaled so that max_i v_i^T A v_i = 1 (to rounding): every
  /// point is inside E and at least one is on its boundary. Defined unless the status is
  /// kRankDeficient or kNumericalFailure (then zero).
  Eigen::Matrix<double, 6, 6> shape = Eigen::Matrix<double, 6, 6>::Zero();
  /// A^-1 = g_max M(u), for the support function h_E(n) = sqrt(n^T A^-1 n).
  Eigen::Matrix<double, 6, 6> shape_inverse = Eigen::Matrix<double, 6, 6>::Zero();
  double log_det_shape = 0.0;  ///< log det A
  /// log vol(E) = log vol(unit 6-ball) - log det(A) / 2, vol(unit 6-ball) = pi^3 / 6.
  double log_volume = 0.0;
  /// (g_max / n)^(n/2) >= vol(E) / vol(MVEE) >= 1, a certificate from the dual (weights u):
  /// vol(MVEE) >= vol({x : x^T M(u)^-1 x <= n}) for every u on the simplex. At most
  /// (1 + epsilon)^3 when converged.
  double volume_ratio_bound = 0.0;
  /// g_max = max_i v_i^T M(u)^-1 v_i (>= n = 6 always; <= (1 + epsilon) n when converged).
  double max_mahalanobis = 0.0;
  /// min over points with u_i > 0 of v_i^T M(u)^-1 v_i (<= n always).
  double min_support_mahalanobis = 0.0;
  long iterations = 0;  ///< Wolfe-Atwood steps taken
  long newton_steps = 0;  ///< Newton steps accepted (EllipsoidOptions::newton_interval)
  int passes = 0;       ///< full passes over all points (each O(N n^2))
  int working_set_size = 0;  ///< points the iteration ever worked on
  /// The design: indices of the points with u_i > 0 (increasing) and their weights (sum 1).
  /// A^-1 = g_max sum_k weights_k v_{support_k} v_{support_k}^T.
  std::vector<int> support;
  Eigen::VectorXd weights;

  /// True when shape and shape_inverse are defined (converged or iteration limit).
  bool valid() const { return status == EllipsoidStatus::kConverged || status == EllipsoidStatus::kIterationLimit; }
  /// h_E(n) = max_{x in E} n . x = sqrt(n^T A^-1 n).
  double supportFunction(const Wrench& direction) const;
};

/// The minimum-volume origin-centred ellipsoid enclosing `points` (N x 6), by the Wolfe-Atwood
/// algorithm (Khachiyan's first-order method with away steps; Todd and Yildirim, "On Khachiyan's
/// algorithm for the computation of minimum-volume enclosing ellipsoids", Discrete Appl. Math.
/// 2007; Kumar and Yildirim, JOTA 2005) on the D-optimal design dual
///
///     maximize log det M(u),  M(u) = sum_i u_i v_i v_i^T,  u >= 0, sum_i u_i = 1,
///
/// whose optimum gives the MVEE A* = M(u*)^-1 / n (n = 6), with the Kiefer-Wolfowitz conditions
/// v_i^T M^-1 v_i <= n for all i, with equality where u_i > 0. The centred problem needs no
/// lifting: v v^T = (-v)(-v)^T, so the design on {v_i} is the design on {+-v_i}.
///
/// Each step moves u toward the point of largest g_i (or away from the support point of
/// smallest g_i, possibly dropping it) with the exact line search, and updates M^-1 and the g_i
/// by a rank-one (Sherman-Morrison) formula, O(n) per point. Speed (N up to ~300,000):
///  - the steps run on a working set (initially 6 spanning points chosen by pivoted
///    Gram-Schmidt); when the stopping rule holds on it, a full pass over all points
///    (O(N n^2)) either certifies it for every point or adds the largest violators;
///  - every EllipsoidOptions::newton_interval steps, a Newton step on the current support
///    replaces Wolfe-Atwood's slow linear tail by a fast local convergence.
///
/// The result is scaled to A = M(u)^-1 / g_max, so that it encloses every point exactly (to
/// rounding), whichever way the iteration stopped.
/// @throws InputError if a coordinate is not finite or an option is out of range
///         (epsilon not in (0, 1), max_iterations < 0, rank_tolerance not in [0, 1),
///         working_set_growth < 1, refresh_interval < 1, newton_interval < 0).
OriginEllipsoid minimumVolumeEnclosingEllipsoid(const Eigen::Ref<const WrenchPoints>& points,
                                                const EllipsoidOptions& options = {});

}  // namespace graspq
