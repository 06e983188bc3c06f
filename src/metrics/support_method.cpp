// Exact Q1 and Q_K on the partial hull (see include/graspq/metrics/support_method.h).
#include "graspq/metrics/support_method.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "graspq/hull/convex_hull.h"
#include "graspq/metrics/force_closure.h"
#include "../common.h"
#include "keyed_minimum.h"

namespace graspq {
namespace {

using detail::kInf;

// Q_K = min over facets with h(n_j) > 0 of o_j / h(n_j) on a full hull (+inf if there is none).
double inflationOnFullHull(const ConvexHull& hull, const SupportFunction& disturbance) {
  double q = kInf;
  for (Eigen::Index j = 0; j < hull.normals.rows(); ++j) {
    const double h = disturbance(hull.normals.row(j).transpose());
    if (h > 0.0) q = std::min(q, hull.offsets(j) / h);
  }
  return q;
}

// The result from qhull's full hull, after the engine failed (SupportMethodOptions::qhull_fallback).
void fallBackToQhull(GraspQuality& result, const Eigen::Ref<const WrenchPoints>& gws, bool want_q1,
                     const SupportFunction* disturbance, Metric disturbance_metric,
                     const SupportMethodOptions& options, const std::string& why) {
  ConvexHullOptions hull_options;
  hull_options.rank_tolerance = options.rank_tolerance;
  hull_options.max_facets = options.hull.max_facets_built;  // the grasp's limits hold for qhull too
  hull_options.deadline = options.hull.deadline;
  const ConvexHull hull = convexHull6(gws, hull_options);
  result.force_closure = false;
  result.q1 = result.qows = result.qellipsoid = result.qtws = 0.0;
  result.facets_built += hull.facetCount();
  result.full_hull_facets = hull.facetCount();
  const std::string prefix = "the partial hull failed (" + why + "); ";
  const ClosureVerdict closure = fullHullClosure(hull, options.force_closure_tolerance);
  if (!closure.forceClosure()) {
    result.status = closure.status;
    result.message = prefix + closure.message;
    return;
  }
  result.status = QualityStatus::kOk;
  result.force_closure = true;
  result.message = prefix + "values from qhull's full hull";
  if (want_q1) result.q1 = closure.min_offset;
  if (disturbance != nullptr) {
    const double q = inflationOnFullHull(hull, *disturbance);
    if (!(q < kInf)) {
      result.status = QualityStatus::kDegenerateInput;
      result.message = prefix + "the disturbance set has h(n) <= 0 on every GWS facet";
      return;
    }
    result.value(disturbance_metric) = q;
  }
}

// The generic loop of docs/design.md section 2: grow until the origin is strictly inside, then
// minimize o/h for the ball (Q1, if wanted) and for K (if given), on one hull.
GraspQuality evaluateOnEngine(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                              bool want_q1, const SupportFunction* disturbance, Metric disturbance_metric,
                              const SupportMethodOptions& options, Method method) {
  GraspQuality result;
  result.method = method;
  engine.setOptions(options.hull);
  const ClosureVerdict closure =
      partialHullClosure(engine, gws, {options.force_closure_tolerance, options.rank_tolerance});
  result.facets_built = engine.facetsBuilt();
  if (!closure.forceClosure()) {
    result.status = closure.status;
    result.message = closure.message;
    return result;
  }
  result.force_closure = true;
  if (want_q1) {
    const OffsetKey key;
    const std::optional<double> q1 = detail::keyedMinimum(engine, key, result, "Q1");
    if (!q1) return result;
    result.q1 = *q1;
  }
  if (disturbance != nullptr) {
    const SupportKey key(*disturbance);
    const std::optional<double> q = detail::keyedMinimum(engine, key, result, "Q_K");
    if (!q) return result;
    if (!(*q < kInf)) {
      result.status = QualityStatus::kDegenerateInput;
      result.force_closure = true;
      result.q1 = want_q1 ? result.q1 : 0.0;
      result.message = "the disturbance set has h(n) <= 0 on every GWS facet: Q_K is unbounded";
      return result;
    }
    result.value(disturbance_metric) = *q;
  }
  return result;
}

GraspQuality evaluate(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws, bool want_q1,
                      const SupportFunction* disturbance, Metric disturbance_metric,
                      const SupportMethodOptions& options, Method method) {
  GraspQuality result = evaluateOnEngine(engine, gws, want_q1, disturbance, disturbance_metric, options, method);
  if (SupportStats* stats = SupportStatsScope::active()) {
    ++stats->evaluations;
    stats->facets_built += engine.facetsBuilt();
    stats->expansions += engine.iterations();
  }
  if (result.status == QualityStatus::kNumericalFailure && options.qhull_fallback) {
    const std::string why = result.message;
    fallBackToQhull(result, gws, want_q1, disturbance, disturbance_metric, options, why);
  }
  return result;
}

thread_local SupportStats* active_stats = nullptr;

PartialHull& threadEngine() {
  thread_local PartialHull engine;
  return engine;
}

}  // namespace

SupportStats& SupportStats::operator+=(const SupportStats& o) {
  evaluations += o.evaluations;
  exact_queries += o.exact_queries;
  bound_queries += o.bound_queries;
  inherited_bounds += o.inherited_bounds;
  nodes_visited += o.nodes_visited;
  points_scanned += o.points_scanned;
  facets_built += o.facets_built;
  expansions += o.expansions;
  return *this;
}

SupportStatsScope::SupportStatsScope(SupportStats& stats) : previous_(active_stats) { active_stats = &stats; }
SupportStatsScope::~SupportStatsScope() { active_stats = previous_; }
SupportStats* SupportStatsScope::active() { return active_stats; }

BallSupport::BallSupport(double radius) : radius_(radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw InputError("BallSupport: the radius must be finite and > 0, got " + std::to_string(radius));
  }
}

double BallSupport::operator()(const Wrench& /*direction*/) const { return radius_; }

PointSetSupport::PointSetSupport(const Eigen::Ref<const WrenchPoints>& points) : points_(points) {
  if (points.rows() == 0) throw InputError("PointSetSupport: the point set is empty");
  if (!points.allFinite()) throw InputError("PointSetSupport: a point coordinate is not finite");
}

double PointSetSupport::operator()(const Wrench& direction) const {
  if (SupportStats* stats = active_stats) stats->points_scanned += static_cast<std::size_t>(points_.rows());
  // Blocks of rows: the product of a column-major block and n vectorizes over the points.
  constexpr Eigen::Index kBlock = 256;
  Eigen::Matrix<double, kBlock, 1> dots;
  double best = -kInf;
  const Eigen::Index rows = points_.rows();
  for (Eigen::Index start = 0; start < rows; start += kBlock) {
    const Eigen::Index m = std::min(kBlock, rows - start);
    if (m == kBlock) {
      dots.noalias() = points_.middleRows<kBlock>(start) * direction;
      best = std::max(best, dots.maxCoeff());
    } else {
      auto head = dots.head(m);
      head.noalias() = points_.middleRows(start, m) * direction;
      best = std::max(best, head.maxCoeff());
    }
  }
  return best;
}

EllipsoidSupport::EllipsoidSupport(const Eigen::Matrix<double, 6, 6>& shape) {
  if (!shape.allFinite()) throw InputError("EllipsoidSupport: the shape matrix is not finite");
  const double scale = shape.cwiseAbs().maxCoeff();
  if (!((shape - shape.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale)) {
    throw InputError("EllipsoidSupport: the shape matrix is not symmetric");
  }
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(shape);
  if (llt.info() != Eigen::Success || !(scale > 0.0) ||
      !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0.0)) {
    throw InputError("EllipsoidSupport: the shape matrix is not positive definite");
  }
  cholesky_lower_ = llt.matrixL().toDenseMatrix();
}

double EllipsoidSupport::operator()(const Wrench& direction) const {
  // n^T A^-1 n = |L^-1 n|^2 with A = L L^T.
  const Wrench y = cholesky_lower_.triangularView<Eigen::Lower>().solve(direction);
  return y.norm();
}

double SupportKey::operator()(const HullFacet& facet) const {
  if (SupportStats* stats = active_stats) ++stats->exact_queries;
  const double h = support_(facet.normal);
  facet.support_bound = h;
  return h > 0.0 ? facet.offset / h : kInf;
}

double SupportKey::bound(const HullFacet& facet, int level) const {
  if (level == 0 && facet.support_bound < kInf && magnitude_ < kInf) {
    // Inherited from the two planes this facet was rotated from (HullFacet::support_bound),
    // plus the rounding of the normal and of that sum: both are below 1e-15 S (weights <= 2),
    // and |h(n + e) - h(n)| <= S max |e_k|.
    // The norm bound is taken with it: on round objects the inherited bound is loose where the
    // two planes' normals are far apart (docs/support-index.md, "Force and torque norms").
    if (SupportStats* stats = active_stats) ++stats->inherited_bounds;
    const double h = std::min(facet.support_bound + 1e-12 * magnitude_, support_.normBound(facet.normal));
    facet.support_bound = h;
    return h > 0.0 ? facet.offset / h : kInf;
  }
  if (SupportStats* stats = active_stats) ++stats->bound_queries;
  // At a later level the facet's bound is one this key computed (with its slack); at level 0 it
  // may be a raw inherited one, unused without a magnitude.
  double h = support_.upperBound(facet.normal, level);
  if (level == 0) h = std::min(h, support_.normBound(facet.normal));
  else h = std::min(h, facet.support_bound);
  facet.support_bound = h;
  return h > 0.0 ? facet.offset / h : kInf;
}

GraspQuality partialHullQ1(const Eigen::Ref<const WrenchPoints>& gws, const SupportMethodOptions& options) {
  return partialHullQ1(threadEngine(), gws, options);
}

GraspQuality partialHullQ1(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                           const SupportMethodOptions& options) {
  return evaluate(engine, gws, true, nullptr, Metric::kQows, options, Method::kPqh);
}

GraspQuality supportQuality(const Eigen::Ref<const WrenchPoints>& gws, const SupportFunction& h, Metric metric,
                            const SupportMethodOptions& options) {
  return supportQuality(threadEngine(), gws, h, metric, options);
}

GraspQuality supportQuality(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                            const SupportFunction& h, Metric metric, const SupportMethodOptions& options) {
  return evaluate(engine, gws, false, &h, metric, options, Method::kSupport);
}

GraspQuality supportMethodQuality(const Eigen::Ref<const WrenchPoints>& gws, const SupportFunction* ows,
                                  const MetricSelection& metrics, const SupportMethodOptions& options) {
  return supportMethodQuality(threadEngine(), gws, ows, metrics, options);
}

GraspQuality supportMethodQuality(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                                  const SupportFunction* ows, const MetricSelection& metrics,
                                  const SupportMethodOptions& options) {
  if (metrics.qows && ows == nullptr) {
    GraspQuality result;
    result.method = Method::kSupport;
    result.status = QualityStatus::kDegenerateInput;
    result.message = "Q_OWS asked for without an object wrench space";
    return result;
  }
  return evaluate(engine, gws, metrics.q1, metrics.qows ? ows : nullptr, Metric::kQows, options, Method::kSupport);
}

}  // namespace graspq
