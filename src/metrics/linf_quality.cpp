// The L-infinity GWS metrics (see include/graspq/metrics/linf_quality.h).
#include "graspq/metrics/linf_quality.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "graspq/hull/convex_hull.h"
#include "graspq/metrics/force_closure.h"
#include "../common.h"
#include "keyed_minimum.h"

namespace graspq {
namespace {

using detail::kInf;

constexpr std::array<NamedValue<GwsNorm>, 2> kGwsNormNames{{
    {GwsNorm::kL1, "l1"},
    {GwsNorm::kLinf, "linf"},
}};

void checkGroups(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes) {
  std::size_t total = 0;
  for (int m : group_sizes) {
    if (m <= 0) throw InputError("L-infinity GWS: every contact needs at least one wrench");
    total += static_cast<std::size_t>(m);
  }
  if (total != static_cast<std::size_t>(wrenches.rows())) {
    throw InputError("L-infinity GWS: the contacts' wrench counts add up to " + std::to_string(total) +
                     ", not to the " + std::to_string(wrenches.rows()) + " wrenches");
  }
}

// The metrics of the disturbance sets on a full hull (used by the fallback): min o_j / h(n_j).
void inflationsOnFullHull(const ConvexHull& hull, const LinfDisturbances& k, GraspQuality& result) {
  const std::array<std::pair<const SupportFunction*, double*>, 3> sets{
      {{k.ows, &result.qows}, {k.tws, &result.qtws}, {k.resist, &result.resistance}}};
  for (const auto& [h, field] : sets) {
    if (h == nullptr) continue;
    double q = kInf;
    for (Eigen::Index j = 0; j < hull.normals.rows(); ++j) {
      const double s = (*h)(hull.normals.row(j).transpose());
      if (s > 0.0) q = std::min(q, hull.offsets(j) / s);
    }
    *field = q;
  }
}

GraspQuality evaluateOnEngine(ImplicitHull& engine, const Eigen::Ref<const WrenchPoints>& wrenches,
                              std::span<const int> group_sizes, const LinfDisturbances& k, bool want_q1,
                              const SupportMethodOptions& options) {
  GraspQuality result;
  result.method = Method::kSupport;
  engine.setOptions(options.hull);
  PartialHullStatus status = engine.reset(wrenches, group_sizes);
  result.facets_built = engine.facetsBuilt();
  if (status == PartialHullStatus::kRankDeficient) {
    result.status = QualityStatus::kNotForceClosure;
    result.message = "GWS has rank < 6: " + engine.message();
    return result;
  }
  if (status != PartialHullStatus::kOk) {
    detail::setEngineFailure(result, engine, status, "GWS");
    return result;
  }
  status = engine.containOrigin(options.force_closure_tolerance);
  result.facets_built = engine.facetsBuilt();
  if (status == PartialHullStatus::kOriginOutside) {
    std::ostringstream os;
    os << "origin is not strictly inside the GWS (a GWS facet has offset " << engine.top().key << ")";
    result.status = QualityStatus::kNotForceClosure;
    result.message = os.str();
    return result;
  }
  if (status != PartialHullStatus::kOk) {
    detail::setEngineFailure(result, engine, status, "growing the partial hull around the origin");
    return result;
  }
  // The rank rule of every method, on W U {0} (the linear span of W, which GWS_inf spans): a
  // GWS_inf of rank < 6 lies in a slab |u . x| <= n sigma_6(W), so only a smallest offset below
  // n rank_tolerance |W|_F can be rank deficient.
  const double n = static_cast<double>(group_sizes.size());
  if (!(engine.top().key > options.rank_tolerance * n * wrenches.norm())) {
    WrenchPoints with_zero(wrenches.rows() + 1, 6);
    with_zero.topRows(wrenches.rows()) = wrenches;
    with_zero.bottomRows<1>().setZero();
    if (numericalRank(with_zero, options.rank_tolerance) < 6) {
      result.status = QualityStatus::kNotForceClosure;
      result.message = "GWS is rank deficient (smallest singular value <= rank_tolerance * largest)";
      return result;
    }
  }
  result.force_closure = true;
  if (want_q1) {
    const OffsetKey key;
    const std::optional<double> q1 = detail::keyedMinimum(engine, key, result, "Q1");
    if (!q1) return result;
    result.q1 = *q1;
  }
  const std::array<std::tuple<const SupportFunction*, double*, const char*>, 3> sets{
      {{k.ows, &result.qows, "Q_OWS"}, {k.tws, &result.qtws, "Q_TWS"}, {k.resist, &result.resistance, "resistance"}}};
  for (const auto& [h, field, name] : sets) {
    if (h == nullptr) continue;
    const SupportKey key(*h);
    const std::optional<double> q = detail::keyedMinimum(engine, key, result, name);
    if (!q) return result;
    if (!(*q < kInf)) {
      result.status = QualityStatus::kDegenerateInput;
      result.message = std::string(name) + ": the disturbance set has h(n) <= 0 on every GWS facet: it is unbounded";
      return result;
    }
    *field = *q;
  }
  return result;
}

ImplicitHull& threadEngine() {
  thread_local ImplicitHull engine;
  return engine;
}

}  // namespace

std::span<const NamedValue<GwsNorm>> gwsNormNames() { return kGwsNormNames; }
std::string_view toString(GwsNorm norm) { return nameOf(gwsNormNames(), norm); }
GwsNorm parseGwsNorm(std::string_view name) { return parseName(gwsNormNames(), name, "GWS norm"); }

double linfPointCount(std::span<const int> group_sizes) {
  double count = 1.0;
  for (int m : group_sizes) count *= static_cast<double>(m) + 1.0;
  return count;
}

WrenchPoints linfGwsPoints(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes,
                           std::size_t limit) {
  checkGroups(wrenches, group_sizes);
  const double count = linfPointCount(group_sizes);
  if (count > static_cast<double>(limit)) {
    std::ostringstream os;
    os.precision(17);
    os << "the L-infinity GWS of " << group_sizes.size() << " contacts would enumerate " << count
       << " points (the product of each contact's wrenches + 1), more than the enumeration limit of " << limit
       << "; the support method computes it without enumerating";
    throw InputError(os.str());
  }
  const auto rows = static_cast<Eigen::Index>(count);
  WrenchPoints points(rows, 6);
  std::vector<std::size_t> begin(group_sizes.size() + 1, 0);
  for (std::size_t g = 0; g < group_sizes.size(); ++g) begin[g + 1] = begin[g] + static_cast<std::size_t>(group_sizes[g]);
  // An odometer over the choices (0 = the zero wrench), the last contact fastest.
  std::vector<int> choice(group_sizes.size(), 0);
  for (Eigen::Index row = 0; row < rows; ++row) {
    Wrench p = Wrench::Zero();
    for (std::size_t g = 0; g < choice.size(); ++g) {
      if (choice[g] > 0) p += wrenches.row(static_cast<Eigen::Index>(begin[g]) + choice[g] - 1).transpose();
    }
    points.row(row) = p.transpose();
    for (std::size_t g = choice.size(); g-- > 0;) {
      if (++choice[g] <= group_sizes[g]) break;
      choice[g] = 0;
    }
  }
  return points;
}

GraspQuality linfSupportQuality(ImplicitHull& engine, const Eigen::Ref<const WrenchPoints>& wrenches,
                                std::span<const int> group_sizes, const LinfDisturbances& disturbances, bool want_q1,
                                const SupportMethodOptions& options) {
  checkGroups(wrenches, group_sizes);
  GraspQuality result = evaluateOnEngine(engine, wrenches, group_sizes, disturbances, want_q1, options);
  if (SupportStats* stats = SupportStatsScope::active()) {
    ++stats->evaluations;
    stats->facets_built += engine.facetsBuilt();
    stats->expansions += engine.iterations();
  }
  if (result.status != QualityStatus::kNumericalFailure || !options.qhull_fallback ||
      linfPointCount(group_sizes) > static_cast<double>(kLinfEnumerationLimit)) {
    return result;
  }
  // The engine failed: qhull's full hull of the enumerated points, within the same limits.
  const std::string why = result.message;
  ConvexHullOptions hull_options;
  hull_options.rank_tolerance = options.rank_tolerance;
  hull_options.max_facets = options.hull.max_facets_built;
  hull_options.deadline = options.hull.deadline;
  const ConvexHull hull = convexHull6(linfGwsPoints(wrenches, group_sizes), hull_options);
  detail::clearMetrics(result);
  result.facets_built += hull.facetCount();
  result.full_hull_facets = hull.facetCount();
  const std::string prefix = "the partial hull failed (" + why + "); ";
  const ClosureVerdict closure = fullHullClosure(hull, options.force_closure_tolerance);
  if (!closure.forceClosure()) {
    result.status = closure.status;
    result.message = prefix + closure.message;
    return result;
  }
  result.status = QualityStatus::kOk;
  result.force_closure = true;
  result.message = prefix + "values from qhull's full hull of the enumerated points";
  if (want_q1) result.q1 = closure.min_offset;
  inflationsOnFullHull(hull, disturbances, result);
  return result;
}

GraspQuality linfSupportQuality(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes,
                                const LinfDisturbances& disturbances, bool want_q1,
                                const SupportMethodOptions& options) {
  return linfSupportQuality(threadEngine(), wrenches, group_sizes, disturbances, want_q1, options);
}

GraspQuality linfBruteQuality(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes,
                              const Eigen::Ref<const WrenchPoints>& ows, const Eigen::Ref<const WrenchPoints>& tws,
                              const Eigen::Ref<const WrenchPoints>& resist, const MetricSelection& metrics,
                              const BruteForceOptions& options, std::size_t limit) {
  const WrenchPoints points = linfGwsPoints(wrenches, group_sizes, limit);
  GraspQuality result;
  result.method = Method::kBrute;
  const ConvexHull hull = convexHull6(points, options.hull);
  const ClosureVerdict closure = applyFullHullClosure(hull, options.force_closure_tolerance, result);
  if (!closure.forceClosure()) return result;
  if (metrics.q1) result.q1 = closure.min_offset;
  const std::array<std::tuple<bool, const Eigen::Ref<const WrenchPoints>*, double*, const char*>, 3> sets{
      {{metrics.qows, &ows, &result.qows, "the object wrench space"},
       {metrics.qtws, &tws, &result.qtws, "the task wrench space"},
       {metrics.resistance, &resist, &result.resistance, "the wrench to resist"}}};
  for (const auto& [asked, set, field, name] : sets) {
    if (!asked) continue;
    if ((*set).rows() == 0) {
      result.status = QualityStatus::kDegenerateInput;
      result.message = std::string(name) + " is empty";
      return result;
    }
    const std::optional<Eigen::VectorXd> support = supportFunction(*set, hull.normals, options.hull.deadline);
    if (!support) {
      detail::clearMetrics(result);
      result.status = QualityStatus::kTimeLimit;
      result.message = std::string("stopped at the time limit while computing the support of ") + name;
      return result;
    }
    *field = minimumInflation(hull.offsets, *support);
  }
  return result;
}

}  // namespace graspq
