#include "graspq/mesh/triangle_mesh.h"

#include <cmath>
#include <cstring>
#include <functional>

namespace graspq {

std::size_t MeshBuilder::KeyHash::operator()(const std::array<double, 3>& key) const noexcept {
  std::size_t seed = 0;
  for (double value : key) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    seed ^= std::hash<std::uint64_t>{}(bits) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
  }
  return seed;
}

int MeshBuilder::addVertex(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    throw InputError("vertex coordinate is not finite");
  }
  // Identical coordinates are one vertex; +0.0 keeps -0.0 from hashing apart from 0.0.
  const std::array<double, 3> key{x + 0.0, y + 0.0, z + 0.0};
  const auto [it, inserted] = index_of_.try_emplace(key, static_cast<int>(index_of_.size()));
  if (inserted) coordinates_.insert(coordinates_.end(), key.begin(), key.end());
  return it->second;
}

void MeshBuilder::addPolygon(std::span<const int> corners) {
  if (corners.size() < 3) throw InputError("polygon with fewer than 3 corners");
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    triangle_indices_.insert(triangle_indices_.end(), {corners[0], corners[i], corners[i + 1]});
  }
  ++polygon_count_;
}

TriangleMesh MeshBuilder::build() const {
  const std::size_t joined = coordinates_.size() / 3;
  std::vector<int> renumber(joined, -1);
  int used = 0;
  for (int index : triangle_indices_) {
    if (renumber[static_cast<std::size_t>(index)] < 0) renumber[static_cast<std::size_t>(index)] = used++;
  }
  TriangleMesh mesh;
  mesh.vertices.resize(used, 3);
  for (std::size_t v = 0; v < joined; ++v) {
    if (renumber[v] >= 0) {
      mesh.vertices.row(renumber[v]) << coordinates_[3 * v], coordinates_[3 * v + 1], coordinates_[3 * v + 2];
    }
  }
  const Eigen::Index triangles = static_cast<Eigen::Index>(triangle_indices_.size() / 3);
  mesh.triangles.resize(triangles, 3);
  for (Eigen::Index t = 0; t < triangles; ++t) {
    for (int k = 0; k < 3; ++k) {
      mesh.triangles(t, k) = renumber[static_cast<std::size_t>(triangle_indices_[3 * t + k])];
    }
  }
  return mesh;
}

void validateMesh(const TriangleMesh& mesh, const std::string& source) {
  if (mesh.triangles.rows() == 0) throw InputError(source + ": mesh has no triangles");
  if (!mesh.vertices.allFinite()) throw InputError(source + ": mesh has a non-finite vertex coordinate");
  const Eigen::Index vertices = mesh.vertices.rows();
  bool any_area = false;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int index = mesh.triangles(t, k);
      if (index < 0 || index >= vertices) {
        throw InputError(source + ": triangle " + std::to_string(t) + " has vertex index " +
                         std::to_string(index) + " out of range [0, " + std::to_string(vertices) + ")");
      }
    }
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(t, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(t, 2));
    if ((b - a).cross(c - a).squaredNorm() > 0.0) any_area = true;
  }
  if (!any_area) throw InputError(source + ": every triangle of the mesh has zero area");
}

}  // namespace graspq
