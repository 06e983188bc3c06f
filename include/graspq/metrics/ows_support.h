/// @file
/// @brief Support queries on the object wrench space for the `support` method: exact answers
/// from a SupportIndex, and cheap upper bounds where bounds suffice (docs/support-index.md).
#pragma once

#include "graspq/hull/support_index.h"
#include "graspq/metrics/support_method.h"

namespace graspq {

/// h(n) = max_v v . n over a point set, exactly, by branch and bound on a support index.
class IndexedPointSupport final : public SupportFunction {
 public:
  /// Keeps a reference: `index` must outlive this object.
  explicit IndexedPointSupport(const SupportQueries& index, std::size_t bound_node_budget = 2)
      : index_(index), bound_node_budget_(bound_node_budget) {}
  /// Exact. The previous answer's point seeds the search (facets queried in a row are neighbours
  /// with close normals, so it is usually near the maximum and prunes most of the tree at once).
  double operator()(const Wrench& direction) const override {
    thread_local int hint = -1;
    const SupportBound result = index_.query(direction, 0, hint);
    hint = result.argmax;
    return result.upper;
  }
  /// An upper bound from a search stopped after `bound_node_budget` nodes. Measured with the
  /// SurfaceSupportIndex (100 force-closure grasps, n = 4, d = 8, mu = 0.5, median per grasp):
  /// budgets 1 / 2 / 4 / 16 give 133 / 139 / 146 / 306 us on elephant.off and 351 / 264 / 267 /
  /// 390 us on bunny-70k.stl: tighter bounds save facets but cost more than they save.
  double upperBound(const Wrench& direction) const override {
    thread_local int hint = -1;
    const SupportBound result = index_.query(direction, bound_node_budget_, hint);
    hint = result.argmax;
    return result.upper;
  }
  bool hasCheapUpperBound() const override { return true; }
  const SupportQueries& index() const { return index_; }

 private:
  const SupportQueries& index_;
  std::size_t bound_node_budget_;
};

}  // namespace graspq
