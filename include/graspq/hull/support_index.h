/// @file
/// @brief Exact support queries h(n) = max_v v . n over a large fixed set of 6-D points (the OWS),
/// answered by branch and bound on a bounding-volume tree instead of a scan.
///
/// The OWS of a mesh has m*d points (22,200 for elephant.off, 278,672 for bunny-70k.stl at d = 8)
/// and every facet of a partial hull asks for its support. The points lie on a 3-D manifold in
/// R^6 (a 2-D surface times a 1-D ring of cone edges), so a tree of axis-aligned boxes over them is
/// shallow in effect: most of it is pruned for any query direction.
///
/// Exactness: a node's bound B(node, n) = min(box bound, ball bound) satisfies B >= v . n for every
/// point v below the node (box: sum_k max(n_k lo_k, n_k hi_k); ball: c . n + r |n|). Best-first
/// search keeps the best exact value found, and stops when the largest bound on the frontier is at
/// most that value, so the result is the maximum over all points. A search stopped early (a node
/// budget) still returns a valid interval [lower, upper] containing h(n); see docs/support-index.md.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "graspq/types.h"

namespace graspq {

/// Tuning of a SupportIndex. Defaults are what the benchmarks chose.
struct SupportIndexOptions {
  int leaf_size = 16;  ///< points per leaf (scanned with dot products)
};

/// Result of one query: lower <= h(n) <= upper; exact when lower == upper.
struct SupportBound {
  double lower;
  double upper;
  int argmax = -1;             ///< index (into the original points) of the point attaining `lower`
  std::size_t nodes_visited = 0;
  std::size_t points_scanned = 0;
  bool exact() const { return lower == upper; }
};

/// h(n) <= F |a| + T |b| for a direction n = (a, b), with F and T the largest norms of the force
/// halves and of the torque halves of a point set (Cauchy-Schwarz on each half), plus a relative
/// slack of 1e-12 for the rounding of the point values it bounds. Two 3-D norms a direction: on
/// round objects, where every point nearly ties and a search stopped early bounds little, it is
/// often the tightest cheap bound (docs/support-index.md, "Force and torque norms").
struct NormBound {
  double force = std::numeric_limits<double>::infinity();   ///< F
  double torque = std::numeric_limits<double>::infinity();  ///< T
  /// The |b| coefficient of the slack: the scale of the torque half's rounding, at least T.
  double torque_scale = std::numeric_limits<double>::infinity();
  double operator()(const Wrench& n) const {
    const double fa = force * n.head<3>().norm(), b = n.tail<3>().norm();
    return fa + torque * b + 1e-12 * (fa + torque_scale * b);
  }
};

/// Exact support queries over a fixed point set, by some index (the methods only need this).
class SupportQueries {
 public:
  virtual ~SupportQueries() = default;
  /// Best-first search; with `node_budget` > 0 it stops after that many nodes and returns an
  /// interval (upper is then a valid, cheaper, upper bound). `hint` (a point index) seeds the
  /// lower bound, for example the argmax of a neighbouring facet's query.
  virtual SupportBound query(const Wrench& direction, std::size_t node_budget = 0, int hint = -1) const = 0;
  /// The exact support h(n) = max_v v . n.
  double support(const Wrench& direction) const { return query(direction).upper; }
  /// v . n for the point `point` (an index as query() returns in SupportBound::argmax), computed
  /// as query() computes it, so that it is the bits query() returns when that point is the argmax.
  virtual double pointValue(int point, const Wrench& direction) const = 0;
  /// Number of points indexed.
  virtual std::size_t size() const = 0;
  /// Memory held by the index, in bytes.
  virtual std::size_t memoryBytes() const = 0;
  /// S = sum over the 6 coordinates of the largest |v_k| over the points, so that
  /// |v . e| <= S max_k |e_k| for every point v: the scale of the rounding slack of bounds built
  /// from other bounds (HullFacet::support_bound). +inf when the index does not know it.
  virtual double magnitude() const { return std::numeric_limits<double>::infinity(); }
  /// An upper bound of h(n) from the points' force and torque norms (NormBound), valid for the
  /// values query() computes; +inf when the index does not know them.
  virtual double normBound(const Wrench& /*direction*/) const { return std::numeric_limits<double>::infinity(); }
};

/// A bounding-volume tree of 6-D boxes and balls over any fixed point set, built once
/// (O(N log N)) and then read-only, so it can be shared by threads. For the OWS of a mesh,
/// SurfaceSupportIndex is much faster (it knows the points' structure).
class SupportIndex final : public SupportQueries {
 public:
  explicit SupportIndex(const Eigen::Ref<const WrenchPoints>& points, const SupportIndexOptions& options = {});

  SupportBound query(const Wrench& direction, std::size_t node_budget = 0, int hint = -1) const override;
  double pointValue(int point, const Wrench& direction) const override;

  /// A cheap upper bound: the largest node bound over a fixed cut of the tree (about 64 nodes).
  double upperBound(const Wrench& direction) const;

  std::size_t size() const override { return order_.size(); }
  std::size_t nodeCount() const { return nodes_.size(); }
  std::size_t memoryBytes() const override;
  double magnitude() const override;
  double normBound(const Wrench& direction) const override { return norm_(direction); }

 private:
  struct Node {
    Eigen::Matrix<double, 6, 1> lo = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> hi = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Matrix<double, 6, 1> centre = Eigen::Matrix<double, 6, 1>::Zero();
    double radius = 0.0;
    int begin = 0, end = 0;  // range in the permuted point order
    int left = -1;     // children; -1 for a leaf
    int right = -1;
  };
  int build(int begin, int end, int depth);
  double bound(const Node& node, const Wrench& n) const;

  SupportIndexOptions options_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> points_;  // permuted, one column a point (contiguous)
  std::vector<int> order_;                            // permuted position -> original index
  std::vector<int> position_;                         // original index -> permuted position
  std::vector<Node> nodes_;
  std::vector<int> cut_;                              // node indices of the upperBound cut
  NormBound norm_;
};

}  // namespace graspq
