/// @file
/// @brief Exact support queries over the object wrench space of a mesh, by branch and bound on a
/// tree of surface patches with friction-cone bounds (docs/support-index.md).
///
/// The OWS point of mesh vertex k and cone edge j is w = (f_kj, r_k x f_kj), with r_k the vertex's
/// arm (position minus centre of mass, divided by the torque scale). For a direction n = (a, b),
///   w . n = f_kj . a + (r_k x f_kj) . b = f_kj . g(r_k),   g(r) = a + b x r,
/// so the support is the largest value of a unit cone edge against a field g that varies linearly
/// over the object. A tree node holds a patch of vertices: a ball (centre c, radius R) around their
/// arms and a cone (unit axis A, half-angle beta) around all their cone edges. For every edge f of
/// a vertex below the node, with g0 = g(c) and theta0 the angle between g0 and A:
///   f . g(r) = f . g0 + f . (b x (r - c)) <= |g0| cos(max(0, theta0 - beta)) + |b| R,
/// because angle(f, g0) >= theta0 - beta and |f| = 1. The node also keeps the 6-D box around its
/// points; the search prunes with the smaller of the two bounds; leaves are scanned exactly. A patch is coherent in position and in normal, so the bound is tight
/// where it matters, far tighter than any box around the 6-D points.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "graspq/hull/support_index.h"

// GCC on x86-64 Linux: the search's node bounds have an AVX2 form, chosen at run time.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define GRASPQ_GROUP_AVX2 1
#endif

namespace graspq {

/// Tuning of a SurfaceSupportIndex. Defaults are what the benchmarks chose.
struct SurfaceSupportIndexOptions {
  int leaf_vertices = 48;  ///< vertices per leaf, at most (each with d cone edges, scanned exactly)
  /// Up to this many points, a query with no budget or a budget above 1 node scans every point
  /// (one vectorized pass) instead of searching the tree: on a small round object nearly every
  /// point ties for the maximum and the search visits most of the tree anyway (sphere.off's 1,296
  /// points; with the lane kernel, instructions per grasp against the tree's: joint.off's 1,768
  /// points 0.81, box.off's 2,000 0.92, oblong.off's 3,376 1.03, and worse on most larger meshes,
  /// docs/support-index.md). 0: the tree unless the probe below chooses the flat scan.
  std::size_t flat_scan_points = 2048;
  /// Above flat_scan_points, while the field arrays that the flat scan reads (3 + 3 + 3 d/2 doubles
  /// a vertex for cones of opposite edges, 144 bytes at d = 8, else 3 + 3 d; every index holds
  /// them) take at most this many bytes, the build sends 32 fixed directions through the tree and
  /// keeps the flat scan for every query if the tree's estimated work (points scanned plus 200 a
  /// visit) exceeds 0.9 times the point count, the flat scan's in the same units
  /// (docs/support-index.md, "Flat or tree by probe queries" and "Leaves in the field form").
  /// 0: by size alone.
  std::size_t flat_probe_bytes = std::size_t{1} << 20;
  /// Scan the field arrays in single precision first and in double only the lanes of 8 vertices
  /// that can hold the maximum (docs/support-index.md, "A single-precision first pass"): the same
  /// values and maximisers to the bit, from about half the memory traffic. false: double only.
  bool single_precision_filter = true;
};

class SurfaceSupportIndex final : public SupportQueries {
 public:
  /// `points` are the OWS points in blocks of `cone_edges` rows per vertex (as objectWrenchPoints
  /// builds them); `arms` holds one row per vertex, with points(k d + j) = (f, arms(k) x f).
  /// @throws InputError if the shapes disagree or the points are not of that form (to 1e-9).
  SurfaceSupportIndex(const Eigen::Ref<const WrenchPoints>& points, int cone_edges, const Eigen::Ref<const Points3>& arms,
                      const SurfaceSupportIndexOptions& options = {});

  /// The search visits groups of up to 4 sibling patches (two levels of the binary tree of
  /// patches, bounded together) and leaves; `node_budget` counts bounded patches, so a budget of
  /// k allows ceil(k / 4) visits (at least 1), and nodes_visited counts visits. A search stopped by
  /// its budget is kept (per thread, the last 4) and resumed by the next query of the same
  /// direction with a larger budget or none: the budget then counts the visits of both, and
  /// nodes_visited only the new ones.
  double pointValue(int point, const Wrench& direction) const override;
  SupportBound query(const Wrench& direction, std::size_t node_budget = 0, int hint = -1) const override;
  std::size_t size() const override { return order_.size(); }
  std::size_t memoryBytes() const override;
  double magnitude() const override;
  /// NormBound over the points as the scans compute them, (f, r x f) in the field form.
  double normBound(const Wrench& direction) const override { return norm_(direction); }
  /// Whether a query with no budget or a budget above 1 node scans every point (by size or probe).
  bool scansFlat() const { return flat_; }
  /// Whether the cone edges are stored as opposite pairs (even d, f_j + f_{j+d/2} the same for every
  /// j of a vertex, as friction cones are): the scans then read the centre and d/2 half-differences.
  bool pairedForm() const { return paired_; }
  /// Nodes of the search tree: groups of up to 4 children bounded together, and leaves.
  std::size_t nodeCount() const { return wide_.size() + leaves_.size(); }

 private:
  struct Node {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // of the arms' ball
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   // of the edges' cone (unit)
    double radius = 0.0;                               // of the arms' ball
    double cos_beta = -1.0, sin_beta = 0.0;            // half-angle of the edges' cone
    int begin = 0, end = 0;                            // range of vertices in tree order
    int left = -1, right = -1;
    // The 6-D box around the node's points: a second valid bound, tighter where the cone bound's
    // |b| R term dominates (torque-heavy directions, wide patches).
    Eigen::Matrix<double, 6, 1> lo = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> hi = Eigen::Matrix<double, 6, 1>::Zero();
  };
  /// The search tree is the binary tree of patches with every second level folded in: a group
  /// holds the bound terms of a binary node's grandchildren (its children where they are leaves),
  /// coordinate by coordinate, so the search bounds the up to 4 of them in one vectorized pass.
  /// child >= 0 is another group, child < 0 the leaf -child - 1; unused lanes have count <= lane.
  struct Group {
    Eigen::Array4d cx = Eigen::Array4d::Zero(), cy = Eigen::Array4d::Zero(), cz = Eigen::Array4d::Zero();
    Eigen::Array4d ax = Eigen::Array4d::Zero(), ay = Eigen::Array4d::Zero(), az = Eigen::Array4d::Zero();
    Eigen::Array4d radius = Eigen::Array4d::Zero(), cos_beta = Eigen::Array4d::Zero(), sin_beta = Eigen::Array4d::Zero();
    Eigen::Array4d lo[6], hi[6];
    int child[4] = {0, 0, 0, 0};
    int count = 0;
  };
  int build(std::vector<int>& vertices, int begin, int end, const Eigen::Ref<const WrenchPoints>& points,
            const Eigen::Ref<const Points3>& arms);
  /// Folds the binary node `index` (not a leaf) and the levels below it into groups; returns its group.
  int fold(int index);
#if defined(GRASPQ_GROUP_AVX2)
  /// The bounds of the up to 4 children of `group` (lane by lane, as the search computes them) in
  /// one 4-wide pass, for x86-64 CPUs with AVX2 (the search's portable form takes two SSE2 packets).
  static void groupBoundsAvx2(const Group& group, const Wrench& n, double b_norm, double slack, double* out);
#endif
  /// Copies the bound terms of `node` into lane `lane` of `group`.
  static void setLane(Group& group, int lane, const Node& node);
  /// The search reference of binary node `index`: a group, or a leaf (-leaf - 1).
  int reference(int index);
  /// The build's choice above flat_scan_points: whether the tree's work on fixed probe directions
  /// exceeds the flat scan's (the tree and the field arrays must be built, and flat_ false).
  bool probeFavoursFlat() const;
  /// The largest point value of `count` vertices from column `begin` of the field arrays (the leaf
  /// or flat kernel of the arrays' form) and the vertex and edge of its first maximiser, when it
  /// exceeds floor; otherwise a value at most floor and vertex = -1 (the single-precision first
  /// pass skips what cannot exceed floor).
  double scanField(const double* direction, Eigen::Index begin, Eigen::Index count, double floor,
                   Eigen::Index& vertex, int& edge) const;
  /// A bound on |float value - double value| of every lane maximum of a scan in `direction`, or
  /// +inf when the filter cannot bound it (values out of float's comfortable range).
  double filterError(const double* direction) const;
  /// Vertices of the object (columns of the field arrays before the padding).
  Eigen::Index vertexCount() const { return static_cast<Eigen::Index>(order_.size()) / d_; }

  SurfaceSupportIndexOptions options_;
  int d_;
  std::uint64_t serial_;  // distinguishes indexes in the per-thread cache of the last exact answer
  std::vector<int> order_;                            // tree position of a point -> original row
  std::vector<int> position_;                         // original row -> tree position
  Node root_;                                          // the binary root: the rounding slack, magnitude()
  Group root_group_;                                   // the root as a group of one, for the first bound
  std::vector<Node> nodes_;                           // the binary tree, during the build only
  std::vector<Group> wide_;
  std::vector<std::pair<int, int>> leaves_;           // vertex range of each leaf, in tree order
  // The points in the field form (w . n = f . g(r), docs/support-index.md), which the leaves and
  // the flat scan read: the arms and the cone edges in tree order, one row per coordinate (edges:
  // row 3 j + c is coordinate c of edge j of each vertex; in the paired form, block 0 the centre
  // of the opposite edges and block 1 + j the half-difference of edges j and j + d/2), and 7
  // columns of zero padding.
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> field_arms_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> field_edges_;
  // Their float copies, for the first pass of a scan (filteredFieldMax): each lane of 8 vertices
  // is bounded in single precision, and only the lanes that may hold the maximum are scanned in
  // double. `filter_`: the copies exist (the field's values are in float's range); the largest
  // norms of the edge rows and of the arms give the filter's rounding bound (filterError).
  Eigen::Matrix<float, 3, Eigen::Dynamic, Eigen::RowMajor> field_arms_f_;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> field_edges_f_;
  bool filter_ = false;
  double field_edge_norm_ = 0.0, field_arm_norm_ = 0.0;
  Eigen::Matrix3Xd mean_edges_;  // during the build only
  bool flat_ = false;            // queries scan every vertex of the field arrays (see scansFlat)
  bool paired_ = false;          // field_edges_ in the paired form (even d, opposite edges)
  NormBound norm_;               // of the field form's points
};

}  // namespace graspq
