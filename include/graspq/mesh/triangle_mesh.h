/// @file
/// @brief An indexed triangle mesh and the construction of one from a polygon soup.
#pragma once

#include <array>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "graspq/types.h"

namespace graspq {

/// An indexed triangle mesh. Vertices are unique (identical coordinates were joined, see
/// MeshBuilder); triangles index into `vertices`.
struct TriangleMesh {
  Points3 vertices;
  Triangles triangles;
};

/// Builds a TriangleMesh from polygons given by corner coordinates (STL) or by indices into a
/// vertex list (OFF, OBJ, PLY), following docs/design.md section 1:
/// - vertices with identical coordinates become one vertex (exact comparison, no tolerance;
///   -0.0 and 0.0 are the same coordinate);
/// - a polygon (v0, v1, ..., vk) is fan-triangulated into (v0, vi, vi+1).
/// Vertices that no polygon uses are dropped. Coordinates must be finite (checked by the caller
/// with the file position in the message; here a non-finite value throws InputError).
class MeshBuilder {
 public:
  /// Adds a vertex and returns its index in the joined mesh (an existing one if identical).
  int addVertex(double x, double y, double z);
  /// Adds a polygon with at least 3 corners, given as indices returned by addVertex.
  void addPolygon(std::span<const int> corners);
  /// Number of polygons added so far.
  std::size_t polygonCount() const { return polygon_count_; }
  /// The mesh: only vertices used by a triangle, renumbered in order of first use.
  TriangleMesh build() const;

 private:
  std::vector<double> coordinates_;  // 3 per joined vertex
  std::vector<int> triangle_indices_;  // 3 per triangle
  std::size_t polygon_count_ = 0;
  struct KeyHash {
    std::size_t operator()(const std::array<double, 3>& key) const noexcept;
  };
  std::unordered_map<std::array<double, 3>, int, KeyHash> index_of_;
};

/// Checks that a mesh can be used: at least one triangle, finite coordinates, indices in range
/// and at least one triangle of non-zero area.
/// @throws InputError naming `source` (a file name) and the first problem found.
void validateMesh(const TriangleMesh& mesh, const std::string& source);

}  // namespace graspq
