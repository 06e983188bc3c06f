/// @file
/// @brief Support queries on the object wrench space for the `support` method: exact answers
/// from a SupportIndex, and cheap upper bounds where bounds suffice (docs/support-index.md).
#pragma once

#include "graspq/hull/support_index.h"
#include "graspq/metrics/support_method.h"

namespace graspq {

/// h(n) = max_v v . n over a point set, exactly, by branch and bound on a SupportIndex.
class IndexedPointSupport final : public SupportFunction {
 public:
  /// Keeps a reference: `index` must outlive this object.
  explicit IndexedPointSupport(const SupportIndex& index, std::size_t bound_node_budget = 32)
      : index_(index), bound_node_budget_(bound_node_budget) {}
  /// Exact. The previous answer's point seeds the search (facets queried in a row are neighbours
  /// with close normals, so it is usually near the maximum and prunes most of the tree at once).
  double operator()(const Wrench& direction) const override {
    thread_local int hint = -1;
    const SupportBound result = index_.query(direction, 0, hint);
    hint = result.argmax;
    return result.upper;
  }
  /// An upper bound from a search stopped after `bound_node_budget` nodes (measured on
  /// elephant.off: 32 nodes build 25% more facets than exact keys but cost 30% less time).
  double upperBound(const Wrench& direction) const override {
    thread_local int hint = -1;
    const SupportBound result = index_.query(direction, bound_node_budget_, hint);
    hint = result.argmax;
    return result.upper;
  }
  const SupportIndex& index() const { return index_; }

 private:
  const SupportIndex& index_;
  std::size_t bound_node_budget_;
};

}  // namespace graspq
