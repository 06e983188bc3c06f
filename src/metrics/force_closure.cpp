#include "graspq/metrics/force_closure.h"

#include <sstream>

namespace graspq {

ClosureVerdict fullHullClosure(const ConvexHull& hull, double force_closure_tolerance) {
  ClosureVerdict verdict;
  if (hull.status == ConvexHullStatus::kRankDeficient) {
    verdict.status = QualityStatus::kNotForceClosure;
    verdict.message = "GWS has rank " + std::to_string(hull.rank) + " < 6: " + hull.message;
    return verdict;
  }
  if (hull.status == ConvexHullStatus::kFacetLimit || hull.status == ConvexHullStatus::kTimeLimit) {
    verdict.status = hull.status == ConvexHullStatus::kFacetLimit ? QualityStatus::kLimitExceeded
                                                                  : QualityStatus::kTimeLimit;
    verdict.message = hull.message;
    return verdict;
  }
  if (hull.status != ConvexHullStatus::kOk || hull.facetCount() == 0) {
    verdict.status = QualityStatus::kNumericalFailure;
    verdict.message = "qhull: " + (hull.message.empty() ? std::string("no facets") : hull.message);
    return verdict;
  }
  const double min_offset = hull.offsets.minCoeff();
  if (!(min_offset > force_closure_tolerance)) {
    verdict.status = QualityStatus::kNotForceClosure;
    verdict.message = "origin is not strictly inside the GWS (smallest facet offset " + std::to_string(min_offset) + ")";
    return verdict;
  }
  verdict.min_offset = min_offset;
  return verdict;
}

ClosureVerdict applyFullHullClosure(const ConvexHull& hull, double force_closure_tolerance, GraspQuality& result) {
  const ClosureVerdict closure = fullHullClosure(hull, force_closure_tolerance);
  if (hull.status == ConvexHullStatus::kOk) result.facets_built = result.full_hull_facets = hull.facetCount();
  result.force_closure = closure.forceClosure();
  if (!closure.forceClosure()) {
    result.status = closure.status;
    result.message = closure.message;
  }
  return closure;
}

QualityStatus qualityStatusOf(PartialHullStatus status) {
  switch (status) {
    case PartialHullStatus::kOk: return QualityStatus::kOk;
    case PartialHullStatus::kRankDeficient:
    case PartialHullStatus::kOriginOutside: return QualityStatus::kNotForceClosure;
    case PartialHullStatus::kFacetLimit:
    case PartialHullStatus::kPointLimit: return QualityStatus::kLimitExceeded;
    case PartialHullStatus::kTimeLimit: return QualityStatus::kTimeLimit;
    case PartialHullStatus::kIterationLimit:
    case PartialHullStatus::kNumericalFailure: return QualityStatus::kNumericalFailure;
  }
  return QualityStatus::kNumericalFailure;
}

bool isWorkLimit(QualityStatus status) {
  return status == QualityStatus::kLimitExceeded || status == QualityStatus::kTimeLimit;
}

namespace {

ClosureVerdict engineFailure(const PartialHull& engine, PartialHullStatus status, const std::string& stage) {
  ClosureVerdict verdict;
  verdict.status = qualityStatusOf(status);
  const std::string& detail = engine.message();
  verdict.message = stage + ": " + std::string(toString(status)) + (detail.empty() ? "" : " (" + detail + ")");
  return verdict;
}

}  // namespace

ClosureVerdict partialHullClosure(PartialHull& engine, const Eigen::Ref<const WrenchPoints>& gws,
                                  const ForceClosureTolerances& tolerances) {
  PartialHullStatus status = engine.reset(gws);
  if (status != PartialHullStatus::kOk) return engineFailure(engine, status, "GWS");
  status = engine.containOrigin(tolerances.force_closure_tolerance);
  if (status == PartialHullStatus::kOriginOutside) {
    std::ostringstream os;
    os << "origin is not strictly inside the GWS (a GWS facet has offset " << engine.top().key << ")";
    return {QualityStatus::kNotForceClosure, os.str()};
  }
  if (status != PartialHullStatus::kOk) {
    return engineFailure(engine, status, "growing the partial hull around the origin");
  }
  // Every partial offset > tolerance, so every GWS offset is: force closure, unless the full
  // hull's rule would call the GWS rank deficient, which needs Q1 <= sigma_6 <= rank_tolerance
  // * |GWS|_F.
  if (!(engine.top().key > tolerances.rank_tolerance * gws.norm()) &&
      numericalRank(gws, tolerances.rank_tolerance) < 6) {
    return {QualityStatus::kNotForceClosure,
            "GWS is rank deficient (smallest singular value <= rank_tolerance * largest)"};
  }
  return {};
}

}  // namespace graspq
