/// @file
/// @brief Support queries on the object wrench space for the `support` method: exact answers
/// from a SupportIndex, and cheap upper bounds where bounds suffice (docs/support-index.md).
#pragma once

#include "graspq/hull/support_index.h"
#include "graspq/metrics/support_method.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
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
  /// A direction within kNearDuplicate (in every coordinate) of one of this object's last
  /// kRecent exact answers on this thread takes that answer's point, whose value at the new direction is within
  /// 2 S kNearDuplicate of h (S = magnitude()), and no search: the simplices of one facet of a
  /// hull that is not simplicial share its plane up to rounding, and each is asked for
  /// (docs/support-index.md, "Nearly identical normals").
  double operator()(const Wrench& direction) const override;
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

  /// The largest coordinate difference of two unit normals taken as the same plane: about 10
  /// units in the last place of a coordinate near 1, far below any difference between two
  /// planes of a hull (docs/support-index.md).
  static constexpr double kNearDuplicate = 2e-15;
  static constexpr int kRecent = 16;

 private:
  struct Answer {
    double direction[6];
    int argmax;
  };
  // A thread's last exact answers of one object (`owner`, its serial): each thread keeps its own,
  // so concurrent calls stay safe, and what an object answers on a thread depends on the queries
  // it was asked there alone. (Plain members: constant-initialized, no guard at each access.)
  struct RecentAnswers {
    std::uint64_t owner = 0;
    Answer answers[kRecent];
    int next = 0;    // the slot the next answer takes
    int filled = 0;  // answers kept, <= kRecent
  };
  static std::uint64_t nextSerial() {
    static std::atomic<std::uint64_t> serials{0};
    return ++serials;
  }
  double search(const Wrench& direction, std::size_t budget) const { return searchBound(direction, budget).upper; }
  SupportBound searchBound(const Wrench& direction, std::size_t budget) const {
    thread_local int hint = -1;
    const SupportBound result = index_.query(direction, budget, hint);
    hint = result.argmax;
    if (SupportStats* stats = SupportStatsScope::active()) {
      stats->nodes_visited += result.nodes_visited;
      stats->points_scanned += result.points_scanned;
    }
    return result;
  }
  const SupportQueries& index_;
  std::vector<std::size_t> bound_budgets_;
  std::uint64_t serial_ = nextSerial();  // tells objects apart in RecentAnswers (addresses are reused)
};

inline double IndexedPointSupport::operator()(const Wrench& direction) const {
  thread_local RecentAnswers recent;
  if (recent.owner != serial_) {  // another object's answers: forget them
    recent.owner = serial_;
    recent.next = 0;
    recent.filled = 0;
  }
  for (int back = 1; back <= recent.filled; ++back) {  // the most recent first
    const Answer& a = recent.answers[(recent.next + kRecent - back) % kRecent];
    double apart = 0.0;
    for (int k = 0; k < 6; ++k) apart = std::max(apart, std::abs(a.direction[k] - direction(k)));
    if (apart <= kNearDuplicate) return index_.pointValue(a.argmax, direction);
  }
  const SupportBound result = searchBound(direction, 0);
  if (result.argmax >= 0) {
    Answer& a = recent.answers[recent.next];
    for (int k = 0; k < 6; ++k) a.direction[k] = direction(k);
    a.argmax = result.argmax;
    recent.next = (recent.next + 1) % kRecent;
    if (recent.filled < kRecent) ++recent.filled;
  }
  return result.upper;
}

}  // namespace graspq
