/// @file
/// @brief A partial convex hull of an *implicit* 6-D point set: the Minkowski sum of groups,
/// each group the convex hull of the origin and a few given points. This is the L-infinity grasp
/// wrench space of GraspIt! (its LInfGWS): each contact's normal force is at most 1 on its own,
/// so the GWS is the sum over contacts of conv({0} U that contact's wrenches), the hull of
/// prod_g (m_g + 1) points (docs/design.md, "The L-infinity GWS").
///
/// The engine is PartialHull's QuickHull (include/graspq/hull/partial_hull.h), built on the same
/// core (include/graspq/hull/hull_core.h: the same facet records, keys, plane rules, expansion
/// and consistency checks), with one change: a facet has no stored outside set. Its farthest
/// point is the support point of the implicit set in the direction of its normal n_F, found
/// group by group, because the support function of a Minkowski sum is the sum of the groups'
/// supports:
///
///     h_S(n) = sum_g max(0, max_{w in group g} n . w),
///
/// attained by the point that takes, in each group, the zero wrench or its best wrench. So the
/// point farthest above F costs sum_g m_g dot products instead of a scan of prod_g (m_g + 1)
/// points, as EPA (the expanding polytope algorithm of GJK-based collision libraries) finds the
/// support of a Minkowski difference. A point of the set is identified by its *choice tuple*
/// (for each group 0 = the zero wrench, k = its k-th wrench) and is materialised only when it
/// becomes a vertex of the hull.
///
/// A facet's outside set is empty iff h_S(n_F) - o_F <= eps: this is an exact support query over
/// the whole implicit set (no bookkeeping of outside sets that could miss a point), so the facet
/// at which minimize() stops is certified by construction, as PartialHull certifies it by a scan
/// of every point. The exactness argument of docs/design.md section 2 carries over unchanged.
///
/// Numerics: as PartialHull, with the scale s = sum_g max_{w in g} |w| >= max_{x in S} |x|.
/// A support point that is already a hull vertex lies at most consistency_tolerance * s above
/// the facet (rounding of nearly coplanar facets): the facet is then final (its key is off by at
/// most that); farther is kNumericalFailure. An engine is not thread safe; use one per thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "graspq/hull/hull_core.h"
#include "graspq/types.h"

namespace graspq {

/// The 6-D partial QuickHull over the Minkowski sum of conv({0} U group_g). Use as PartialHull:
/// @code
///   ImplicitHull hull;
///   if (hull.reset(wrenches, group_sizes) != PartialHullStatus::kOk) ...;   // rank < 6
///   if (hull.containOrigin(1e-10) != PartialHullStatus::kOk) ...;           // not force closure
///   OffsetKey key;
///   MinimizeResult r = hull.minimize(key);  // r.key == Q1 of the L-infinity GWS when r.converged
/// @endcode
class ImplicitHull : public HullCore<ImplicitHull> {
 public:
  explicit ImplicitHull(const PartialHullOptions& options = {}) : HullCore(options) {}

  /// The most hull vertices (materialised points) the engine keeps: sub-ridge keys pack 4 vertex
  /// indices in 16 bits each. Reaching it gives kPointLimit. options().max_iterations 0 means
  /// this many expansions.
  static constexpr std::size_t kMaxVertices = kMaxHullPoints;

  /// Loads the groups: `wrenches` holds their points, group g's in the group_sizes[g] rows after
  /// the previous groups' (as graspWrenchPoints() orders a grasp's contacts). Picks an initial
  /// simplex of 7 points of the implicit set by support queries, builds its 7 facets and orders
  /// them by OffsetKey.
  /// @returns kOk, kRankDeficient (the set spans fewer than 6 dimensions) or kNumericalFailure.
  /// @throws InputError if a coordinate is not finite, a group is empty or the sizes do not add
  /// up to the rows.
  PartialHullStatus reset(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes);

  /// The support h_S(n) = max over the implicit set of n . x, and (if `choice` is not null) the
  /// choice tuple of a point attaining it (ties go to the zero wrench, then to the first wrench).
  double support(const Wrench& direction, std::vector<int>* choice = nullptr) const;
  /// The point of a choice tuple.
  Wrench pointOf(std::span<const int> choice) const;

  /// Adds the support point of `facet`'s normal (its farthest point) to the hull.
  /// @pre the facet is alive and hasOutside().
  PartialHullStatus expand(FacetId facet);

  // --- inspection (and HullCore's) -----------------------------------------------------------
  std::size_t groupCount() const { return group_begin_.empty() ? 0 : group_begin_.size() - 1; }
  /// prod_g (m_g + 1): the points of the set if they were enumerated (as a double: it can be
  /// astronomically large).
  double implicitPointCount() const;
  /// Materialised points (hull vertices, present or past) and their choice tuples.
  std::size_t vertexCount() const { return points_.size(); }
  const Wrench& vertex(std::int32_t index) const { return points_[static_cast<std::size_t>(index)]; }
  std::span<const int> choiceOf(std::int32_t index) const;
  std::size_t supportQueries() const { return support_queries_; }
  /// Full consistency check (for tests): adjacency symmetric, ridges shared, normals unit, the
  /// interior point below every facet, vertices on their planes to `slack` * eps, and for each
  /// facet its stored farthest distance equal to a fresh support query (to `slack` * eps).
  std::string validate(double slack = 4.0) const { return validateHull(slack); }

 private:
  friend class HullCore<ImplicitHull>;

  // HullCore's engine steps (see include/graspq/hull/hull_core.h)
  void resizeSlotData(std::size_t /*slots*/) {}
  bool admitHorizon(std::size_t /*ridges*/) { return true; }
  /// The facet's farthest point: a support query in its normal's direction.
  void fillNewFacet(FacetId id, FacetId /*visible*/, FacetId /*kept*/) { findFarthest(id); }
  /// The support query waits until something reads the farthest point (resolveFacet()).
  void deferNewFacet(FacetId id, FacetId /*visible*/, FacetId /*kept*/) {
    HullFacet& f = facets_[static_cast<std::size_t>(id)];
    f.farthest_point = kUnresolvedPoint;
    f.farthest_distance = 0.0;
  }
  void resolveFacet(FacetId id) {
    if (facets_[static_cast<std::size_t>(id)].farthest_point == kUnresolvedPoint) findFarthest(id);
  }
  /// A facet without a point above it got that from an exact support query: it is final.
  bool finalizeTop(FacetId /*id*/, bool& final) {
    final = true;
    return true;
  }
  std::string validateFacetPoints(FacetId id, double slack) const;

  void findFarthest(FacetId id);
  /// The index of the point of `choice`, materialising it (-1 past kMaxVertices).
  std::int32_t vertexFor(const std::vector<int>& choice, bool& is_new);

  /// Group g's wrenches are input rows group_begin_[g] to group_begin_[g + 1] - 1, and rows_
  /// from group_begin_[g] + g: the zero wrench (choice 0), then those wrenches (choices 1 to m_g).
  std::vector<std::size_t> group_begin_;
  std::vector<Wrench> rows_;
  std::vector<int> choices_;              // the tuples of points_, groupCount() per point
  std::unordered_map<std::string, std::int32_t> index_of_;  // tuple bytes -> point index
  mutable std::size_t support_queries_ = 0;
  std::vector<int> choice_scratch_;
};

extern template class HullCore<ImplicitHull>;

}  // namespace graspq
