/// @file
/// @brief Closest surface points and ray casts on a triangle mesh, answered by an AABB tree.
///
/// Used to put contacts on the surface (a grasp file's contact without a normal is moved to the
/// closest surface point and takes that triangle's outward normal) and by the antipodal grasp
/// sampler (a ray cast through the object from one contact finds the opposite one).
#pragma once

#include <memory>
#include <vector>

#include "graspq/mesh/mass_properties.h"
#include "graspq/mesh/surface_sampling.h"

namespace graspq {

/// The surface point closest to a query point.
struct ClosestPoint {
  /// Position on the surface, outward unit normal of its triangle (face normal, not
  /// interpolated) and the index of that triangle in the mesh.
  SurfacePoint point;
  double distance = 0.0;  ///< |query - point.position|, in the mesh's length unit
};

/// Where a ray meets the surface.
struct RayHit {
  SurfacePoint point;     ///< hit position, outward unit normal of the triangle hit, its index
  double distance = 0.0;  ///< t of origin + t * direction (direction normalized), > 0
};

/// Closest points and ray hits on a mesh surface, by a CGAL AABB tree over its triangles (with
/// the tree's k-d tree of hints for distance queries, both built in the constructor).
///
/// Normals are those of the oriented triangles of MeshProperties (outward, docs/design.md section 1).
/// Triangles of zero area (exactly) have no normal and are left out: every point of the surface
/// they would add lies on a segment, and a contact there has no defined normal.
///
/// Building costs O(m log m) for m triangles (about 0.1 s for 70k); a query costs O(log m) on
/// typical meshes. Thread-safe: queries are const and only read the tree.
class SurfaceLocator {
 public:
  /// Keeps no reference to `mesh` or `properties` (the tree holds copies of the triangles).
  /// @throws InputError if the mesh has no triangle of non-zero area.
  SurfaceLocator(const TriangleMesh& mesh, const MeshProperties& properties);
  ~SurfaceLocator();
  SurfaceLocator(const SurfaceLocator&) = delete;
  SurfaceLocator& operator=(const SurfaceLocator&) = delete;

  /// The closest point of the surface to `query` and its distance. When several triangles are
  /// equally close (a point nearest to an edge or a vertex), one of them is returned.
  /// @throws InputError if `query` is not finite.
  ClosestPoint closest(const Eigen::Vector3d& query) const;

  /// Every point where the ray origin + t * direction, t > min_distance, crosses a triangle,
  /// nearest first (equal t: lower triangle index first). Triangles the ray only grazes (ray in
  /// their plane) are not reported. `direction` need not be unit; distances are along the unit
  /// direction.
  /// @throws InputError if origin or direction is not finite or direction is zero.
  std::vector<RayHit> rayHits(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                              double min_distance = 0.0) const;

  /// Every triangle within `radius` of `point` (the projection of `point` on its plane, its outward
  /// unit normal, its index), in mesh triangle order: the triangles that meet at an edge or a vertex
  /// where closest() landed, with a small radius.
  /// @throws InputError if `point` is not finite or radius is negative or not finite.
  std::vector<SurfacePoint> trianglesNear(const Eigen::Vector3d& point, double radius) const;

  /// Number of triangles in the tree (the mesh's triangles of non-zero area).
  std::size_t triangleCount() const;

 private:
  struct Tree;  // the CGAL types live in src/mesh/closest_point.cpp only
  std::unique_ptr<const Tree> tree_;
};

}  // namespace graspq
