#include "graspq/metrics/brute_force.h"

#include <algorithm>
#include <limits>

namespace graspq {

Eigen::VectorXd supportFunction(const Eigen::Ref<const WrenchPoints>& points,
                                const Eigen::Ref<const WrenchPoints>& normals) {
  Eigen::VectorXd support = Eigen::VectorXd::Constant(normals.rows(), -std::numeric_limits<double>::infinity());
  // Coordinates as six contiguous rows (structure of arrays): n^T P is then a combination of six
  // contiguous rows, which vectorizes. Blocks of points keep the copy and the product in cache.
  constexpr Eigen::Index kBlock = 2048;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> block;
  Eigen::RowVectorXd dots;
  for (Eigen::Index start = 0; start < points.rows(); start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, points.rows() - start);
    block = points.middleRows(start, rows).transpose();
    for (Eigen::Index j = 0; j < normals.rows(); ++j) {
      dots.noalias() = normals.row(j) * block;
      support(j) = std::max(support(j), dots.maxCoeff());
    }
  }
  return support;
}

GraspQuality bruteForceQuality(const Eigen::Ref<const WrenchPoints>& gws, const Eigen::Ref<const WrenchPoints>& ows,
                               const MetricSelection& metrics, const BruteForceOptions& options) {
  GraspQuality result;
  result.method = "brute";
  const ConvexHull hull = convexHull6(gws, options.hull);
  if (hull.status == ConvexHullStatus::kRankDeficient) {
    result.status = QualityStatus::kNotForceClosure;
    result.message = "GWS has rank " + std::to_string(hull.rank) + " < 6: " + hull.message;
    return result;
  }
  if (hull.status == ConvexHullStatus::kQhullError) {
    result.status = QualityStatus::kNumericalFailure;
    result.message = "qhull: " + hull.message;
    return result;
  }
  result.facets_built = hull.facetCount();
  result.full_hull_facets = hull.facetCount();
  const double min_offset = hull.offsets.minCoeff();
  if (!(min_offset > options.force_closure_tolerance)) {
    result.status = QualityStatus::kNotForceClosure;
    result.message = "origin is not strictly inside the GWS (smallest facet offset " + std::to_string(min_offset) + ")";
    return result;
  }
  result.force_closure = true;
  if (metrics.q1) result.q1 = min_offset;
  if (metrics.qows) {
    if (ows.rows() == 0) {
      result.status = QualityStatus::kDegenerateInput;
      result.message = "the object wrench space is empty (no vertex has a usable normal)";
      return result;
    }
    const Eigen::VectorXd support = supportFunction(ows, hull.normals);
    double qows = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < support.size(); ++j) {
      if (support(j) > 0.0) qows = std::min(qows, hull.offsets(j) / support(j));
    }
    result.qows = qows;
  }
  return result;
}

}  // namespace graspq
