#include "graspq/metrics/brute_force.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "graspq/metrics/force_closure.h"

namespace graspq {

Eigen::VectorXd supportFunction(const Eigen::Ref<const WrenchPoints>& points,
                                const Eigen::Ref<const WrenchPoints>& normals) {
  return *supportFunction(points, normals, kNoDeadline);
}

std::optional<Eigen::VectorXd> supportFunction(const Eigen::Ref<const WrenchPoints>& points,
                                               const Eigen::Ref<const WrenchPoints>& normals, Deadline deadline) {
  Eigen::VectorXd support = Eigen::VectorXd::Constant(normals.rows(), -std::numeric_limits<double>::infinity());
  // Coordinates as six contiguous rows (structure of arrays): n^T P is then a combination of six
  // contiguous rows, which vectorizes. Blocks of points keep the copy and the product in cache.
  constexpr Eigen::Index kBlock = 2048;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> block;
  Eigen::RowVectorXd dots;
  for (Eigen::Index start = 0; start < points.rows(); start += kBlock) {
    if (pastDeadline(deadline)) return std::nullopt;
    const Eigen::Index rows = std::min(kBlock, points.rows() - start);
    block = points.middleRows(start, rows).transpose();
    for (Eigen::Index j = 0; j < normals.rows(); ++j) {
      dots.noalias() = normals.row(j) * block;
      support(j) = std::max(support(j), dots.maxCoeff());
    }
  }
  return support;
}

double minimumInflation(const Eigen::Ref<const Eigen::VectorXd>& offsets, const Eigen::Ref<const Eigen::VectorXd>& support) {
  double q = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < support.size(); ++j) {
    if (support(j) > 0.0) q = std::min(q, offsets(j) / support(j));
  }
  return q;
}

GraspQuality bruteForceQuality(const Eigen::Ref<const WrenchPoints>& gws, const Eigen::Ref<const WrenchPoints>& ows,
                               const MetricSelection& metrics, const BruteForceOptions& options) {
  GraspQuality result;
  result.method = Method::kBrute;
  const ConvexHull hull = convexHull6(gws, options.hull);
  const ClosureVerdict closure = applyFullHullClosure(hull, options.force_closure_tolerance, result);
  if (!closure.forceClosure()) return result;
  if (metrics.q1) result.q1 = closure.min_offset;
  if (metrics.qows) {
    if (ows.rows() == 0) {
      result.status = QualityStatus::kDegenerateInput;
      result.message = "the object wrench space is empty (no vertex has a usable normal)";
      return result;
    }
    const std::optional<Eigen::VectorXd> support = supportFunction(ows, hull.normals, options.hull.deadline);
    if (!support) {
      result.status = QualityStatus::kTimeLimit;
      result.force_closure = false;
      result.q1 = 0.0;
      result.message = "stopped at the time limit while computing h_OWS over " + std::to_string(ows.rows()) +
                       " OWS points on " + std::to_string(hull.facetCount()) + " facets";
      return result;
    }
    result.qows = minimumInflation(hull.offsets, *support);
  }
  return result;
}

}  // namespace graspq
