// An independent cross-check of the qhull reference: ray shooting and force closure by linear
// programming (GLPK's C API; only lp_ray.cpp includes glpk.h).
//
// For a finite point set G = {g_1..g_N} in R^6 (the GWS points, torques scaled) and a direction v,
// the ray exit scale is
//
//   r(v) = max { t in R : t v in conv(G) }
//        = max t  s.t.  sum_i lambda_i g_i - t v = 0   (6 rows)
//                       sum_i lambda_i         = 1   (1 row)
//                       lambda_i >= 0, t free.
//
// Its LP dual is  min o  s.t.  n . g_i <= o for all i,  n . v = 1:  a halfspace containing conv(G)
// whose plane the ray crosses at t = o. So any n with n . v > 0 gives the upper bound
// r(v) <= max_i (n . g_i) / (n . v), and the optimal n is the normal of the facet the ray leaves
// through. No hull is built, so r(v) is independent of qhull. When the origin is strictly inside
// conv(G) (force closure), r(v) = min over facets j with n_j . v > 0 of o_j / (n_j . v) > 0, hence
// (docs/design.md section 1; Eq. (3) of Liu and Carpin, CASE 2015)
//
//   Q_OWS = min over OWS points v of r(v)   and   r(v) >= Q_OWS for every OWS point v,
//
// and, for unit u, r(u) is the distance from the origin to the boundary along u, so
// Q1 = min over unit u of r(u), attained at u = the normal of the nearest facet.
//
// Cases outside force closure (t is a free variable, so none of them is an error):
// - origin on the boundary of conv(G): r(v) = 0 when v leaves through a facet with o_j = 0,
//   r(v) > 0 when v points into conv(G);
// - origin outside conv(G): the line {t v} may cross conv(G) ahead of the origin (r(v) > 0 is
//   then where the ray leaves, after having entered at some t > 0: it is not an inflation
//   factor), behind it (r(v) < 0), or miss it entirely: the LP is infeasible and r(v) = -inf;
// - v = 0: the constraint reads "0 in conv(G)"; the LP is unbounded (r = +inf) if the origin is
//   in conv(G) and infeasible (r = -inf) otherwise. For v != 0 the LP is never unbounded because
//   conv(G) is bounded.
// So min over v of r(v) is Q_OWS only under force closure; the tests decide force closure first.
//
// Accuracy (LpRefinement). GLPK's floating-point simplex stops within its tolerances (about 1e-7
// primal and dual). glp_exact is NOT exact for general double data: it first replaces every
// non-integral coefficient by a short rational within about 1e-10 relative (set_d_eps/fp2rat in
// GLPK's glpapi07.c), then solves that perturbed LP exactly; on GWS data this moves r(v) by up to
// a few 1e-9 relative. The default refinement therefore takes the optimal basis from the
// simplex and recomputes, in long double from the double data as given, the basic solution and
// the dual, and verifies primal and dual feasibility of that basis (re-running the simplex with
// tolerances 1e-12 if needed). The value is then the optimum of the LP as given to about 1e-15
// relative, with a dual certificate (an upper bound and the exit facet's normal).
#pragma once

#include <Eigen/Dense>

#include "graspq/types.h"

struct glp_prob;  // glpk.h: typedef struct glp_prob glp_prob;

namespace graspq::testing {

enum class LpRefinement {
  kNone,           ///< glp_simplex only (tolerances about 1e-7)
  kVerifiedBasis,  ///< glp_simplex, then its basis recomputed and verified in long double
  kGlpExact,       ///< glp_simplex, then glp_exact (exact only for data that are short rationals)
};

struct LpRayOptions {
  LpRefinement refinement = LpRefinement::kVerifiedBasis;
  /// kVerifiedBasis: largest primal bound violation and wrong-signed reduced cost accepted, as a
  /// fraction of the data's scale (the values involved are O(1) for unit cone edges).
  double verification_tolerance = 1e-12;
  /// glp_simplex's time limit per solve in milliseconds (0: none); past it the solve throws like
  /// any other failure (GLPK can cycle for minutes on the paired points of soft contacts).
  int time_limit_ms = 0;
};

/// One ray's answer.
struct RayExit {
  /// r(v) = max { t : t v in conv(G) }; -inf when the line misses conv(G), +inf when unbounded.
  double scale = 0.0;
  /// kVerifiedBasis with a finite scale: max_i (n . g_i) / (n . v) for the dual normal n, an upper
  /// bound on r(v) evaluated in long double (equal to `scale` up to rounding). NaN otherwise.
  double upper_bound = 0.0;
  /// kVerifiedBasis with a finite scale: the unit normal of the supporting plane through which the
  /// ray leaves (a GWS facet normal when the exit point is interior to a facet). Zero otherwise.
  Wrench exit_normal = Wrench::Zero();
};

/// Ray exit scales for many directions against one point set: the LP is built once and every
/// solve is warm-started from the previous optimal basis (only the column of t changes).
/// Not thread-safe (one object per thread); GLPK's terminal output is switched off while solving.
class RayExitLP {
 public:
  /// @throws std::runtime_error if `points` is empty or not finite.
  explicit RayExitLP(const Eigen::Ref<const WrenchPoints>& points, LpRayOptions options = {});
  ~RayExitLP();
  RayExitLP(const RayExitLP&) = delete;
  RayExitLP& operator=(const RayExitLP&) = delete;

  /// r(direction), see RayExit::scale.
  /// @throws std::runtime_error if the direction is not finite, GLPK fails (return code or a
  /// status other than optimal / no feasible solution / unbounded, named in the message), or the
  /// basis fails verification.
  double exitScale(const Wrench& direction) { return exit(direction).scale; }
  /// r(direction) with its dual certificate.
  RayExit exit(const Wrench& direction);

  Eigen::Index pointCount() const { return points_.rows(); }

 private:
  WrenchPoints points_;
  glp_prob* lp_ = nullptr;
  LpRayOptions options_;
};

/// One-shot r(direction) (builds and frees the LP). See RayExitLP::exitScale.
double rayExitScaleLP(const Eigen::Ref<const graspq::WrenchPoints>& gws, const graspq::Wrench& direction,
                      LpRayOptions options = {});

/// min over the 12 directions +-e_k of r(+-e_k). The origin is strictly inside conv(G) iff this is
/// > 0: if every r(+-e_k) = a_k^+- > 0, conv(G) contains the cross-polytope conv{a_k^+ e_k,
/// -a_k^- e_k}, a neighbourhood of the origin; conversely an interior origin gives r > 0 in every
/// direction. Quantitatively, with m this margin and Q1 = min_j o_j (same torque scaling):
///   Q1 <= m <= sqrt(6) Q1   (the ball of radius Q1 is inside; the cross-polytope of radius m
/// contains the ball of radius m / sqrt(6)). m <= 0 or -inf when the origin is not interior.
double axisRayMarginLP(const Eigen::Ref<const graspq::WrenchPoints>& gws, LpRayOptions options = {});

/// Force closure by LP: axisRayMarginLP(gws) > margin.
bool originStrictlyInsideLP(const Eigen::Ref<const graspq::WrenchPoints>& gws, double margin = 0.0,
                            LpRayOptions options = {});

/// s* = max s s.t. sum lambda_i g_i = 0, sum lambda_i = 1, lambda_i >= s (s free).
/// s* > 0 iff the origin is a strictly positive convex combination of all points, i.e. lies in
/// the relative interior of conv(G); with rank 6 that is the interior (force closure).
/// The lambda_i are otherwise free, so: s* = 0 when the origin is on the relative boundary of
/// conv(G), s* < 0 when it is outside conv(G) but in its affine hull, -inf (infeasible) when it is
/// outside the affine hull (rank deficient G). s* <= 1/N always, so the LP is never unbounded.
double positiveCombinationMarginLP(const Eigen::Ref<const graspq::WrenchPoints>& gws, LpRayOptions options = {});

}  // namespace graspq::testing
