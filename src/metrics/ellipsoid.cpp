#include "graspq/metrics/ellipsoid.h"

#include <algorithm>
#include <limits>

#include "graspq/hull/convex_hull.h"
#include "graspq/metrics/force_closure.h"

namespace graspq {

Eigen::VectorXd ellipsoidSupportFunction(const OriginEllipsoid& ellipsoid, const Eigen::Ref<const WrenchPoints>& normals) {
  if (!ellipsoid.valid()) {
    throw InputError("ellipsoid support function: the ellipsoid is not defined (" +
                     std::string(toString(ellipsoid.status)) + ")");
  }
  return (normals * ellipsoid.shape_inverse).cwiseProduct(normals).rowwise().sum().cwiseMax(0.0).cwiseSqrt();
}

GraspQuality ellipsoidQualityFullHull(const Eigen::Ref<const WrenchPoints>& gws, const OriginEllipsoid& ellipsoid,
                                      const BruteForceOptions& options) {
  GraspQuality quality;
  quality.method = Method::kEllipsoidQhull;
  if (!ellipsoid.valid()) {
    quality.status = QualityStatus::kDegenerateInput;
    quality.message = "the OWS ellipsoid is not defined (" + std::string(toString(ellipsoid.status)) +
                      (ellipsoid.message.empty() ? "" : ": " + ellipsoid.message) + ")";
    return quality;
  }
  const ConvexHull hull = convexHull6(gws, options.hull);
  const ClosureVerdict closure = applyFullHullClosure(hull, options.force_closure_tolerance, quality);
  if (!closure.forceClosure()) return quality;
  quality.q1 = closure.min_offset;
  quality.qellipsoid = minimumInflation(hull.offsets, ellipsoidSupportFunction(ellipsoid, hull.normals));
  if (ellipsoid.status == EllipsoidStatus::kIterationLimit) {
    quality.message = "approximate: the OWS ellipsoid stopped at its iteration limit (it encloses the OWS, so "
                      "qellipsoid is still a lower bound of Q_OWS, but not the minimum-volume one)";
  }
  return quality;
}

}  // namespace graspq
