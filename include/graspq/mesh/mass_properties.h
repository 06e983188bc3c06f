/// @file
/// @brief Orientation, closedness, centre of mass, vertex normals and rho of a triangle mesh,
/// exactly as docs/design.md section 1 defines them.
#pragma once

#include <vector>

#include "graspq/mesh/triangle_mesh.h"

namespace graspq {

/// What docs/design.md section 1 derives from a mesh.
struct MeshProperties {
  /// The triangles, flipped (b and c swapped) when the signed volume was negative, so that
  /// face normals (b-a) x (c-a) point outward.
  Triangles oriented_triangles;
  bool orientation_flipped = false;
  /// Every undirected edge is shared by exactly two triangles.
  bool closed = false;
  std::size_t boundary_edges = 0;     ///< edges on one triangle only
  std::size_t nonmanifold_edges = 0;  ///< edges on three or more triangles
  std::size_t degenerate_triangles = 0;  ///< triangles of zero area (exactly)
  double area = 0.0;
  /// g = sum(area_t * centroid_t) / area.
  Eigen::Vector3d area_centroid = Eigen::Vector3d::Zero();
  /// |sum over triangles of det(a-g, b-g, c-g) / 6|; meaningful for closed meshes only.
  double volume = 0.0;
  /// c: the volume centroid of a closed mesh (signed tetrahedra from g); g for an open mesh or a
  /// closed mesh of zero volume (see center_is_area_centroid).
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  bool center_is_area_centroid = false;
  /// rho = max distance from c to a vertex used by a triangle (the GraspIt! torque scale).
  double rho = 0.0;
  /// Area-weighted outward vertex normals, normalize(sum of (b-a) x (c-a)); zero rows for
  /// skipped vertices (no incident triangle or a zero sum).
  Points3 vertex_normals;
  /// Indices of the vertices with a usable normal, in vertex order: the OWS sample points.
  std::vector<int> normal_vertices;
};

/// Computes MeshProperties. The mesh must have passed validateMesh.
MeshProperties computeMeshProperties(const TriangleMesh& mesh);

}  // namespace graspq
