/// @file
/// @brief Support queries on the object wrench space for the `support` method: exact answers
/// from a SupportIndex, and cheap upper bounds where bounds suffice (docs/support-index.md).
#pragma once

#include "graspq/hull/support_index.h"
#include "graspq/metrics/support_method.h"

#include <vector>

namespace graspq {

/// h(n) = max_v v . n over a point set, exactly, by branch and bound on a support index.
class IndexedPointSupport final : public SupportFunction {
 public:
  /// Keeps a reference: `index` must outlive this object. `bound_budgets` are the node budgets
  /// of the cheaper upper bounds, increasing (see boundLevels()).
  explicit IndexedPointSupport(const SupportQueries& index, std::vector<std::size_t> bound_budgets = {1, 8, 32})
      : index_(index), bound_budgets_(std::move(bound_budgets)) {}
  /// Exact. The previous answer's point seeds the search (facets queried in a row are neighbours
  /// with close normals, so it is usually near the maximum and prunes most of the tree at once).
  double operator()(const Wrench& direction) const override { return search(direction, 0); }
  /// A search stopped after bound_budgets[level] nodes: its upper end bounds h from above.
  /// Measured (instruction counts) on sphere.off, oblong.off, the bundled ellipsoid, elephant.off
  /// and bunny-70k.stl, a 1-node bound (the root's two children) orders facets well enough, and a
  /// facet that reaches the top of the queue is worth 8- and 32-node bounds before an exact query
  /// or an expansion (docs/support-index.md).
  double upperBound(const Wrench& direction, int level) const override {
    return search(direction, bound_budgets_.at(static_cast<std::size_t>(level)));
  }
  int boundLevels() const override { return static_cast<int>(bound_budgets_.size()); }
  double magnitude() const override { return index_.magnitude(); }
  double normBound(const Wrench& direction) const override { return index_.normBound(direction); }
  const SupportQueries& index() const { return index_; }

 private:
  double search(const Wrench& direction, std::size_t budget) const {
    thread_local int hint = -1;
    const SupportBound result = index_.query(direction, budget, hint);
    hint = result.argmax;
    if (SupportStats* stats = SupportStatsScope::active()) {
      stats->nodes_visited += result.nodes_visited;
      stats->points_scanned += result.points_scanned;
    }
    return result.upper;
  }
  const SupportQueries& index_;
  std::vector<std::size_t> bound_budgets_;
};

}  // namespace graspq
