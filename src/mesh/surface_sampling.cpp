#include "graspq/mesh/surface_sampling.h"

#include <algorithm>

namespace graspq {

SurfaceSampler::SurfaceSampler(const TriangleMesh& mesh, const MeshProperties& properties)
    : mesh_(mesh), properties_(properties) {
  cumulative_area_.reserve(static_cast<std::size_t>(mesh.triangles.rows()));
  double total = 0.0;
  for (Eigen::Index t = 0; t < properties.oriented_triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(properties.oriented_triangles(t, 0));
    const Eigen::Vector3d b = mesh.vertices.row(properties.oriented_triangles(t, 1));
    const Eigen::Vector3d c = mesh.vertices.row(properties.oriented_triangles(t, 2));
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative_area_.push_back(total);
  }
}

SurfacePoint SurfaceSampler::sample(std::mt19937_64& random) const {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double target = uniform(random) * cumulative_area_.back();
  // upper_bound skips zero-area triangles: their prefix sum equals the previous one.
  auto it = std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), target);
  if (it == cumulative_area_.end()) --it;
  const auto t = static_cast<Eigen::Index>(it - cumulative_area_.begin());
  const Eigen::Vector3d a = mesh_.vertices.row(properties_.oriented_triangles(t, 0));
  const Eigen::Vector3d b = mesh_.vertices.row(properties_.oriented_triangles(t, 1));
  const Eigen::Vector3d c = mesh_.vertices.row(properties_.oriented_triangles(t, 2));
  double r1 = uniform(random), r2 = uniform(random);
  if (r1 + r2 > 1.0) {
    r1 = 1.0 - r1;
    r2 = 1.0 - r2;
  }
  SurfacePoint point;
  point.position = a + r1 * (b - a) + r2 * (c - a);
  point.normal = (b - a).cross(c - a).normalized();
  point.triangle = static_cast<int>(t);
  return point;
}

}  // namespace graspq
