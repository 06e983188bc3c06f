/// @file
/// @brief Consistent, outward orientation of a triangle mesh, and a report of what the mesh's
/// topology allowed (mixed winding, open or non-orientable surfaces, non-manifold edges and
/// vertices, self-intersections).
///
/// Meshes from CAD exporters and scanners often mix clockwise and counter-clockwise triangles.
/// Mass properties and normals computed from such a mesh are silently wrong (a box with a third of
/// its triangles reversed has a third of its volume), so every GraspedObject orients its mesh with
/// orientMesh() before anything is computed from it.
///
/// The repair, by CGAL Polygon Mesh Processing:
/// 1. consistency: CGAL::Polygon_mesh_processing::orient_polygon_soup walks from triangle to
///    triangle across manifold edges (edges on exactly two triangles) and reverses a neighbour
///    whose winding disagrees. It cannot cross a non-manifold edge (three or more triangles), and
///    on a non-orientable surface (a Moebius strip) it leaves one cut of incompatible edges.
///    The surface then falls into components: pieces joined through manifold edges.
/// 2. outward: the closed components together are oriented by
///    CGAL::Polygon_mesh_processing::orient_to_bound_a_volume (outer shells outward, a shell
///    nested inside another inward, so that the mesh bounds a solid). An open component has no
///    inside: it is oriented so that its signed volume from the mesh's area centroid g (docs/design.md's
///    rule for the whole mesh, applied to the component) is positive, and when that volume is
///    (near) zero, as for a flat patch, it keeps the winding of most of its triangles.
/// 3. the result is returned either as that outward mesh O or, when most triangles of the input
///    wind the other way, as O with every triangle reversed (then `inward` is set): the result is
///    always the consistent mesh nearest to the input, and computeMeshProperties' rule (reverse
///    everything when the signed volume is negative: MeshProperties::orientation_flipped) turns
///    it outward. So `orientation_flipped` keeps its meaning (the file was inward as a whole) and
///    `reoriented_triangles` counts only the triangles that disagreed with the rest.
///
/// Vertices, the number of triangles and their order are unchanged; a triangle is only ever
/// reversed (its corners b and c swapped). Triangles with a repeated vertex index have no winding
/// and are left as they are.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "graspq/mesh/triangle_mesh.h"

namespace graspq {

/// How orientMesh() works.
struct OrientationOptions {
  /// Also test the surface for self-intersections (CGAL::Polygon_mesh_processing::
  /// does_self_intersect on the oriented surface, zero-area triangles left out). Off by default:
  /// on bunny-70k.stl it costs about 0.3 s, more than loading (0.06 s) and orienting (0.2 s)
  /// together, and nothing graspq computes depends on it; `graspq info` asks for it.
  bool check_self_intersections = false;
};

/// What orientMesh() found and did. Counts are of the input mesh.
struct OrientationReport {
  std::size_t triangles = 0;
  /// Triangles reversed in the result relative to the input: those that disagreed with the rest
  /// of their component (mixed winding). 0 for a consistently wound mesh, outward or inward.
  std::size_t reoriented_triangles = 0;
  /// The result winds inward as a whole, as most of the input did; computeMeshProperties reverses
  /// it (MeshProperties::orientation_flipped).
  bool inward = false;
  /// Pieces of the surface joined through manifold edges (each is oriented as one piece).
  std::size_t components = 0;
  std::size_t closed_components = 0;  ///< of those, the ones without a boundary edge
  /// Every edge on exactly two triangles (MeshProperties::closed).
  bool closed = false;
  std::size_t boundary_edges = 0;     ///< edges on one triangle
  std::size_t nonmanifold_edges = 0;  ///< edges on three or more triangles
  /// Vertices whose triangles, joined through manifold edges at the vertex, form more than one
  /// fan (two cones touching at their apex, or any vertex of a non-manifold edge).
  std::size_t nonmanifold_vertices = 0;
  /// Manifold edges whose two triangles still traverse them in the same direction: where the
  /// surface could not be oriented (0 unless it is non-orientable).
  std::size_t incompatible_edges = 0;
  /// No incompatible edge: every component has a consistent orientation.
  bool orientable = true;
  /// Whether two triangles of the surface intersect other than along a shared edge or vertex
  /// (OrientationOptions::check_self_intersections); false when not checked.
  bool self_intersecting = false;
  bool self_intersections_checked = false;
  /// One line per finding, without the file name (the caller prefixes it), for example
  /// "4 of 12 triangles were reoriented to agree with their neighbours (mixed winding)".
  std::vector<std::string> warnings;
};

/// A mesh oriented by orientMesh() and its report.
struct OrientedMesh {
  TriangleMesh mesh;
  OrientationReport report;
};

/// Orients `mesh` consistently and outward (see the file comment). The mesh must have passed
/// validateMesh. O(m log m) for m triangles.
OrientedMesh orientMesh(const TriangleMesh& mesh, const OrientationOptions& options = {});

}  // namespace graspq
