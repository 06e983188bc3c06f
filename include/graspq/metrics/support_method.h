/// @file
/// @brief Exact grasp metrics on the partial hull: `pqh` (Q1) and `support` (Q_K for a convex
/// disturbance set K given by its support function), docs/design.md section 2.
///
/// Let P be the partial hull of the GWS points (PartialHull), with facets F of unit outward
/// normal n_F and offset o_F. For a compact convex disturbance set K with support function
/// h_K(n) = max_{x in K} n . x, the largest scaling of K that fits in the GWS is
///
///     Q_K = max { t >= 0 : t K inside GWS } = min over GWS facets j with h_K(n_j) > 0 of
///           o_j / h_K(n_j).
///
/// The `support` method orders the facets of P by the key k(F) = o_F / h_K(n_F) (+inf when
/// h_K(n_F) <= 0) and expands the facet with the smallest key until that facet's outside set
/// is empty. Exactness (docs/design.md): P is inside the GWS, so min_F k(F) <= Q_K; the stopping
/// facet's plane supports every GWS point, so Q_K <= its key. Hence Q_K = its key.
///  - K = unit ball, h = 1: Q_K = Q1, the Ferrari-Canny metric (method `pqh`, Liu and Carpin,
///    "Fast grasp quality evaluation with partial convex hull computation", ICRA 2015).
///  - K = the OWS points, h(n) = max_v v . n: Q_K = Q_OWS (Eq. 3 of Liu and Carpin's OWS paper, CASE 2015), the metric of Strandberg
///    and Wahlberg ( "A method for grasp evaluation based on disturbance force rejection",
///    IEEE T-RO 2006), without ever building the hull of the OWS.
///  - K = an origin-centred ellipsoid {x : x^T A x <= 1}: h(n) = sqrt(n^T A^-1 n) (Borst,
///    Fischer and Hirzinger, ICRA 2004).
///
/// Force closure follows the rule of every method (partialHullClosure, metrics/force_closure.h). Every result carries a status, "pqh" or "support" as its
/// method, and facets_built (facets the engine created, including the 7 of the initial simplex);
/// full_hull_facets is 0 (the full hull is never built).
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "graspq/hull/partial_hull.h"
#include "graspq/metrics/grasp_quality.h"
#include "graspq/types.h"

namespace graspq {

/// Counters of support-method evaluations, for benchmarks and profiling (SupportStatsScope).
struct SupportStats {
  std::size_t evaluations = 0;     ///< calls of supportQuality / supportMethodQuality / partialHullQ1
  std::size_t exact_queries = 0;   ///< exact support evaluations h(n) (SupportKey, exact level)
  std::size_t bound_queries = 0;   ///< cheaper upper bounds H_l(n) (SupportKey, other levels)
  std::size_t inherited_bounds = 0;  ///< first-level bounds inherited from parent planes (no query)
  std::size_t nodes_visited = 0;   ///< support-index nodes visited by those queries
  std::size_t points_scanned = 0;  ///< OWS points scanned by those queries (leaves or plain scans)
  std::size_t facets_built = 0;    ///< facets the engine created (as GraspQuality::facets_built)
  std::size_t expansions = 0;      ///< QuickHull steps
  SupportStats& operator+=(const SupportStats& o);
};

/// While a scope lives, support-method evaluations on the constructing thread add their counters
/// to `stats` (scopes nest; the innermost collects). Without a scope nothing is counted beyond a
/// thread-local pointer test.
class SupportStatsScope {
 public:
  explicit SupportStatsScope(SupportStats& stats);
  ~SupportStatsScope();
  SupportStatsScope(const SupportStatsScope&) = delete;
  SupportStatsScope& operator=(const SupportStatsScope&) = delete;
  /// The statistics collected on this thread now, or null.
  static SupportStats* active();

 private:
  SupportStats* previous_;
};

/// The support function h_K(n) = max_{x in K} n . x of a convex disturbance set K.
/// Implementations must be thread safe for concurrent const calls.
class SupportFunction {
 public:
  virtual ~SupportFunction() = default;
  /// @param direction a unit vector (a facet normal)
  virtual double operator()(const Wrench& direction) const = 0;
  /// An upper bound H(n) >= h_K(n), for facets whose key only orders the work (a facet with a
  /// non-empty outside set is never the stopping facet): see SupportKey. Default: exact.
  virtual double upperBound(const Wrench& direction) const { return upperBound(direction, 0); }
  /// Number of levels of cheaper upper bounds (0: only the exact value). SupportKey refines a
  /// facet's key through them (FacetKey::levels).
  virtual int boundLevels() const { return 0; }
  /// An upper bound H(n) >= h_K(n) at `level` < boundLevels() (later levels usually tighter).
  virtual double upperBound(const Wrench& direction, int /*level*/) const { return (*this)(direction); }
  /// S with |h_K(n) - h_K(m)| <= S max_k |n_k - m_k| (for a point set: the sum over the
  /// coordinates of the largest |x_k|), the scale of the rounding slack of bounds that SupportKey
  /// builds from other facets' bounds (HullFacet::support_bound). +inf: SupportKey builds none.
  virtual double magnitude() const { return std::numeric_limits<double>::infinity(); }
  /// A second cheap upper bound H(n) >= h_K(n) (NormBound for point sets), which SupportKey takes
  /// with the first level's bound, as the smaller of the two. +inf: none.
  virtual double normBound(const Wrench& /*direction*/) const { return std::numeric_limits<double>::infinity(); }
};

/// K = the ball of radius r centred at the origin: h(n) = r. With r = 1, Q_K = Q1.
class BallSupport final : public SupportFunction {
 public:
  /// @throws InputError unless radius is finite and > 0.
  explicit BallSupport(double radius = 1.0);
  double operator()(const Wrench& direction) const override;

 private:
  double radius_;
};

/// K = the convex hull of a finite point set (for example the OWS points, or a task wrench
/// space given as points): h(n) = max_v v . n, a plain scan over the points (vectorized).
/// The points are copied once (coordinate-major), so build one per object and reuse it.
class PointSetSupport final : public SupportFunction {
 public:
  /// @throws InputError if there are no points or a coordinate is not finite.
  explicit PointSetSupport(const Eigen::Ref<const WrenchPoints>& points);
  double operator()(const Wrench& direction) const override;
  Eigen::Index size() const { return points_.rows(); }

 private:
  Eigen::Matrix<double, Eigen::Dynamic, 6> points_;  // column-major: each coordinate contiguous
};

/// K = the origin-centred ellipsoid {x : x^T A x <= 1}, A symmetric positive definite:
/// h(n) = sqrt(n^T A^-1 n), evaluated as |L^-1 n| with A = L L^T.
class EllipsoidSupport final : public SupportFunction {
 public:
  /// @throws InputError unless `shape` is finite, symmetric (to 1e-12 relative) and positive
  /// definite.
  explicit EllipsoidSupport(const Eigen::Matrix<double, 6, 6>& shape);
  double operator()(const Wrench& direction) const override;

 private:
  Eigen::Matrix<double, 6, 6> cholesky_lower_;  // L with A = L L^T
};

/// The facet key k(F) = o_F / h_K(n_F), or +inf when h_K(n_F) <= 0.
///
/// When the support function has cheaper upper bounds H_l >= h_K (boundLevels() > 0), the key is
/// refinable: facets are queued by o_F / H_0(n_F) and tightened level by level only when they
/// reach the top of the queue (after the origin is inside, o_F > 0, so these are lower bounds).
/// Exactness is unchanged: the engine acts only on exact keys, and the exact key at the top is at
/// most every other facet's lower bound, hence at most its exact key (docs/support-index.md).
class SupportKey final : public FacetKey {
 public:
  /// Keeps a reference: `support` must outlive the key.
  explicit SupportKey(const SupportFunction& support) : support_(support), magnitude_(support.magnitude()) {}
  /// o_F / h(n_F), exact.
  double operator()(const HullFacet& facet) const override;
  /// o_F / H_level(n_F) with the support function's upper bounds, cheapest first.
  double bound(const HullFacet& facet, int level) const override;
  int levels() const override { return support_.boundLevels() + 1; }
  bool readsOutsideSet() const override { return false; }  // the plane and its support bound only

 private:
  const SupportFunction& support_;
  double magnitude_;  // support_.magnitude()
};

/// Tolerances of the partial-hull methods.
struct SupportMethodOptions {
  /// Force closure iff every facet offset exceeds this; the same value and meaning as
  /// BruteForceOptions::force_closure_tolerance.
  double force_closure_tolerance = 1e-10;
  /// Consistency with `brute`, which calls a GWS whose smallest singular value (uncentred) is
  /// <= rank_tolerance times the largest rank deficient, hence not force closure (see
  /// ConvexHullOptions::rank_tolerance). Such a GWS lies in a slab |u . x| <= sigma_6, so its
  /// Q1 is <= rank_tolerance * |GWS|_F; only when the partial hull's smallest offset is below
  /// that bound is the singular value decomposition computed, so the common case pays nothing.
  double rank_tolerance = 1e-10;
  /// When the engine stops with kNumericalFailure or kIterationLimit (which on
  /// random grasps does not happen; it does on nearly degenerate input such as points
  /// duplicated with a 1e-10 perturbation, whose facets are slivers), compute the result from
  /// qhull's full hull instead (exact, as `brute`). The result keeps its method name, says so in
  /// `message` and counts qhull's facets in facets_built and full_hull_facets. When false, such
  /// a grasp is reported as kNumericalFailure. A grasp stopped by a work limit of the engine
  /// (kFacetLimit, kPointLimit, kTimeLimit: QualityStatus kLimitExceeded or kTimeLimit) never
  /// falls back; a fallback runs qhull under the same limits (max_facets_built, deadline).
  bool qhull_fallback = true;
  PartialHullOptions hull;  ///< tolerances and limits of the engine
};

/// Q1 by partial QuickHull (method "pqh"): Q1 = min_j o_j over the GWS facets.
/// @param gws GWS points, torques divided by the torque scale (rho for the Q1 convention)
/// @returns q1 and force_closure; status kNotForceClosure (also for rank < 6) or
///          kNumericalFailure (message says why) otherwise.
/// @throws InputError if a coordinate is not finite.
/// The overload without an engine uses one engine per thread (no allocation once warm).
GraspQuality partialHullQ1(const Eigen::Ref<const WrenchPoints>& gws,
                           const SupportMethodOptions& options = {});
GraspQuality partialHullQ1(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                           const SupportMethodOptions& options = {});

/// Q_K for the disturbance set K of support function `h` (method "support"), returned in the
/// field of `metric`, the metric K stands for: kQows for the OWS points, kQellipsoid for the OWS's
/// ellipsoid, kQtws for a task wrench space. q1 is not computed (0). Status kDegenerateInput if
/// h <= 0 on every facet normal tried (K has no point on the positive side of any GWS facet: Q_K
/// is unbounded).
GraspQuality supportQuality(const Eigen::Ref<const WrenchPoints>& gws, const SupportFunction& h, Metric metric,
                            const SupportMethodOptions& options = {});
GraspQuality supportQuality(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                            const SupportFunction& h, Metric metric, const SupportMethodOptions& options = {});

/// Q1 and Q_OWS of a grasp on one partial hull (method "support"), the partial-hull
/// counterpart of bruteForceQuality(): Q1 first (K = unit ball), then the same hull keeps
/// growing for Q_OWS (K = the OWS points `ows`, a PointSetSupport built once per object).
/// `ows` may be null when metrics.qows is false; an empty OWS cannot be passed (PointSetSupport
/// refuses it), so kDegenerateInput is reported for a null `ows` with metrics.qows.
GraspQuality supportMethodQuality(const Eigen::Ref<const WrenchPoints>& gws, const SupportFunction* ows,
                                  const MetricSelection& metrics,
                                  const SupportMethodOptions& options = {});
GraspQuality supportMethodQuality(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                                  const SupportFunction* ows, const MetricSelection& metrics,
                                  const SupportMethodOptions& options = {});

}  // namespace graspq
