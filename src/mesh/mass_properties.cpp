#include "graspq/mesh/mass_properties.h"

#include <algorithm>
#include <unordered_map>

namespace graspq {

MeshProperties computeMeshProperties(const TriangleMesh& mesh) {
  MeshProperties p;
  const Eigen::Index triangles = mesh.triangles.rows();
  const Eigen::Index vertices = mesh.vertices.rows();
  auto corner = [&](Eigen::Index t, int k) -> Eigen::Vector3d { return mesh.vertices.row(p.oriented_triangles(t, k)); };
  p.oriented_triangles = mesh.triangles;

  // Area centroid g = sum(area_t * centroid_t) / sum(area_t).
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (Eigen::Index t = 0; t < triangles; ++t) {
    const Eigen::Vector3d a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (area == 0.0) ++p.degenerate_triangles;
    p.area += area;
    weighted += area * (a + b + c) / 3.0;
  }
  p.area_centroid = weighted / p.area;  // area > 0: validateMesh guarantees a non-degenerate triangle
  const Eigen::Vector3d g = p.area_centroid;

  // Signed volume from g, and the first moment of the signed tetrahedra (g, a, b, c).
  double signed_volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // sum V_t * (a' + b' + c') / 4, primes relative to g
  for (Eigen::Index t = 0; t < triangles; ++t) {
    const Eigen::Vector3d a = corner(t, 0) - g, b = corner(t, 1) - g, c = corner(t, 2) - g;
    const double volume = a.dot(b.cross(c)) / 6.0;
    signed_volume += volume;
    moment += volume * (a + b + c) / 4.0;
  }
  if (signed_volume < 0.0) {
    p.orientation_flipped = true;
    p.oriented_triangles.col(1).swap(p.oriented_triangles.col(2));
  }
  p.volume = std::abs(signed_volume);

  // Closedness: every undirected edge on exactly two triangles.
  std::unordered_map<std::uint64_t, int> edge_uses;
  edge_uses.reserve(static_cast<std::size_t>(3 * triangles));
  for (Eigen::Index t = 0; t < triangles; ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::uint32_t>(mesh.triangles(t, k));
      const auto v = static_cast<std::uint32_t>(mesh.triangles(t, (k + 1) % 3));
      ++edge_uses[(std::uint64_t{std::min(u, v)} << 32) | std::max(u, v)];
    }
  }
  for (const auto& [edge, uses] : edge_uses) {
    if (uses == 1) ++p.boundary_edges;
    if (uses > 2) ++p.nonmanifold_edges;
  }
  p.closed = p.boundary_edges == 0 && p.nonmanifold_edges == 0;

  // Centre of mass: the volume centroid of a closed mesh, else g. A closed mesh that encloses no
  // volume (a flat double-sided sheet) has no volume centroid either.
  const double volume_scale = std::pow(p.area, 1.5);
  if (p.closed && p.volume > 1e-12 * volume_scale) {
    p.center_of_mass = g + moment / signed_volume;
  } else {
    p.center_of_mass = g;
    p.center_is_area_centroid = true;
  }

  // Area-weighted outward vertex normals, from the oriented triangles.
  p.vertex_normals = Points3::Zero(vertices, 3);
  std::vector<char> used(static_cast<std::size_t>(vertices), 0);
  for (Eigen::Index t = 0; t < triangles; ++t) {
    const Eigen::Vector3d a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) {
      const int v = p.oriented_triangles(t, k);
      p.vertex_normals.row(v) += n.transpose();
      used[static_cast<std::size_t>(v)] = 1;
    }
  }
  for (Eigen::Index v = 0; v < vertices; ++v) {
    const double length = p.vertex_normals.row(v).norm();
    if (used[static_cast<std::size_t>(v)] && length > 0.0) {
      p.vertex_normals.row(v) /= length;
      p.normal_vertices.push_back(static_cast<int>(v));
    } else {
      p.vertex_normals.row(v).setZero();
    }
    if (used[static_cast<std::size_t>(v)]) {
      p.rho = std::max(p.rho, (mesh.vertices.row(v).transpose() - p.center_of_mass).norm());
    }
  }
  return p;
}

}  // namespace graspq
