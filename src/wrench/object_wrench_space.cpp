#include "graspq/wrench/object_wrench_space.h"

#include <string>

#include "graspq/hull/convex_hull.h"

namespace graspq {

const SupportQueries& ObjectWrenchSpace::supportIndex() const {
  std::call_once(index_once_, [this] {
    if (cone_edges_ > 0) {
      index_ = std::make_unique<SurfaceSupportIndex>(points_, cone_edges_, arms_);
    } else {
      index_ = std::make_unique<SupportIndex>(points_);
    }
  });
  return *index_;
}

const OriginEllipsoid& ObjectWrenchSpace::enclosingEllipsoid() const {
  std::call_once(ellipsoid_once_, [this] {
    ellipsoid_ = std::make_unique<OriginEllipsoid>(minimumVolumeEnclosingEllipsoid(points_));
  });
  return *ellipsoid_;
}

OwsHullEstimate ObjectWrenchSpace::estimateHull(std::size_t points) {
  OwsHullEstimate estimate;
  estimate.points = points;
  estimate.facets = 250 * points;
  estimate.bytes = 600 * estimate.facets;
  return estimate;
}

const OwsHullVertices& ObjectWrenchSpace::hullVertices(std::size_t memory_budget_bytes) const {
  std::lock_guard lock(hull_mutex_);
  if (!hull_vertices_) {
    const OwsHullEstimate estimate = estimateHull(static_cast<std::size_t>(points_.rows()));
    if (estimate.bytes > memory_budget_bytes) {
      throw InputError("CH(OWS) of " + std::to_string(estimate.points) + " points is estimated at " +
                       std::to_string(estimate.facets / 1000000.0).substr(0, 5) + " million facets and " +
                       std::to_string(estimate.bytes >> 20) + " MiB, over the memory budget of " +
                       std::to_string(memory_budget_bytes >> 20) +
                       " MiB; use all OWS points as vertices (equally exact) or raise the memory budget");
    }
    ConvexHullOptions options;
    options.want_vertices = true;
    const ConvexHull hull = convexHull6(points_, options);
    auto vertices = std::make_unique<OwsHullVertices>();
    vertices->status = hull.status;
    vertices->message = hull.message;
    if (hull.status == ConvexHullStatus::kOk) {
      vertices->indices = hull.vertices;
      vertices->points = points_(hull.vertices, Eigen::all);
    }
    hull_vertices_ = std::move(vertices);
  }
  return *hull_vertices_;
}

}  // namespace graspq
