/// @file
/// @brief A partial convex hull of an *implicit* 6-D point set: the Minkowski sum of groups,
/// each group the convex hull of the origin and a few given points. This is the L-infinity grasp
/// wrench space of GraspIt! (its LInfGWS): each contact's normal force is at most 1 on its own,
/// so the GWS is the sum over contacts of conv({0} U that contact's wrenches), the hull of
/// prod_g (m_g + 1) points (docs/design.md, "The L-infinity GWS").
///
/// The engine is PartialHull's QuickHull (include/graspq/hull/partial_hull.h: the same facet
/// records, keys, tolerances and consistency checks) with one change: a facet has no stored
/// outside set. Its farthest point is the support point of the implicit set in the direction of
/// its normal n_F, found group by group, because the support function of a Minkowski sum is the
/// sum of the groups' supports:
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

#include "graspq/hull/partial_hull.h"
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
class ImplicitHull {
 public:
  explicit ImplicitHull(const PartialHullOptions& options = {});

  const PartialHullOptions& options() const { return options_; }
  /// Takes effect at the next reset(). max_iterations 0 means kMaxVertices.
  void setOptions(const PartialHullOptions& options) { options_ = options; }

  /// The most hull vertices (materialised points) the engine keeps: sub-ridge keys pack 4 vertex
  /// indices in 16 bits each. Reaching it gives kPointLimit.
  static constexpr std::size_t kMaxVertices = 65535;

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

  /// As PartialHull::containOrigin. The origin is a point of the set (every group at zero), so
  /// it is never outside; kOriginOutside means it is on the boundary to the tolerance.
  PartialHullStatus containOrigin(double tolerance);
  /// As PartialHull::setKey, minimize, resume, top.
  void setKey(const FacetKey& key);
  MinimizeResult minimize(const FacetKey& key, double stop_above = std::numeric_limits<double>::infinity());
  MinimizeResult resume(double stop_above = std::numeric_limits<double>::infinity());
  MinimizeResult top();
  /// Adds the support point of `facet`'s normal (its farthest point) to the hull.
  /// @pre the facet is alive and hasOutside().
  PartialHullStatus expand(FacetId facet);

  // --- inspection ----------------------------------------------------------------------------
  PartialHullStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  std::size_t groupCount() const { return group_begin_.empty() ? 0 : group_begin_.size() - 1; }
  /// prod_g (m_g + 1): the points of the set if they were enumerated (as a double: it can be
  /// astronomically large).
  double implicitPointCount() const;
  /// Materialised points (hull vertices, present or past) and their choice tuples.
  std::size_t vertexCount() const { return points_.size(); }
  const Wrench& vertex(std::int32_t index) const { return points_[static_cast<std::size_t>(index)]; }
  std::span<const int> choiceOf(std::int32_t index) const;
  std::size_t facetSlots() const { return facets_.size(); }
  const HullFacet& facet(FacetId id) const { return facets_[static_cast<std::size_t>(id)]; }
  std::size_t aliveFacetCount() const { return alive_count_; }
  std::vector<FacetId> aliveFacets() const;
  std::size_t facetsBuilt() const { return facets_built_; }
  std::size_t iterations() const { return iterations_; }
  std::size_t supportQueries() const { return support_queries_; }
  std::size_t planeRecomputations() const { return plane_recomputations_; }
  double distanceTolerance() const { return eps_; }
  double scale() const { return scale_; }
  const Wrench& interiorPoint() const { return interior_; }
  /// Full consistency check (for tests): adjacency symmetric, ridges shared, normals unit, the
  /// interior point below every facet, vertices on their planes to `slack` * eps, and for each
  /// facet its stored farthest distance equal to a fresh support query (to `slack` * eps).
  std::string validate(double slack = 4.0) const;

 private:
  struct HeapEntry {
    double key;
    FacetId facet;
    std::uint32_t version;
    int level;
  };
  struct Horizon {
    FacetId visible;
    int slot;
    FacetId kept;
  };
  struct SubRidge {
    std::uint64_t key;
    FacetId facet;
    std::int32_t slot;
    std::int32_t count;
  };

  PartialHullStatus fail(PartialHullStatus status, std::string message);
  bool pastDeadline();
  FacetId allocateFacet();
  void freeFacet(FacetId id);
  bool computePlane(HullFacet& facet) const;
  bool rotatePlane(HullFacet& facet, const HullFacet& visible, const HullFacet& kept, double visible_distance,
                   double kept_distance);
  /// The facet's farthest point: a support query in its normal's direction.
  void findFarthest(HullFacet& facet);
  /// The index of the point of `choice`, materialising it (kNoFacet-like -1 past kMaxVertices).
  std::int32_t vertexFor(const std::vector<int>& choice, bool& is_new);
  double distance(FacetId id, std::int32_t point) const {
    const HullFacet& f = facets_[static_cast<std::size_t>(id)];
    return f.normal.dot(points_[static_cast<std::size_t>(point)]) - f.offset;
  }
  void pushKey(FacetId id, int level = 0);
  HeapEntry keyEntry(FacetId id, int level);
  FacetId heapTop();

  PartialHullOptions options_;
  PartialHullStatus status_ = PartialHullStatus::kRankDeficient;
  std::string message_;

  std::vector<Wrench> wrenches_;        // every group's points
  std::vector<std::size_t> group_begin_;  // group g: wrenches_[group_begin_[g], group_begin_[g + 1])
  std::vector<Wrench> points_;          // materialised points
  std::vector<int> choices_;            // their tuples, groupCount() per point
  std::unordered_map<std::string, std::int32_t> index_of_;  // tuple bytes -> point index
  double scale_ = 0.0;
  double eps_ = 0.0;
  double consistency_eps_ = 0.0;
  Wrench interior_ = Wrench::Zero();
  std::size_t max_iterations_ = 0;

  std::vector<HullFacet> facets_;
  std::vector<FacetId> free_slots_;
  std::size_t alive_count_ = 0;
  std::size_t facets_built_ = 0;
  std::size_t iterations_ = 0;
  std::size_t plane_recomputations_ = 0;
  mutable std::size_t support_queries_ = 0;

  const FacetKey* key_ = nullptr;
  OffsetKey offset_key_;
  std::vector<HeapEntry> heap_;
  std::vector<std::uint32_t> key_version_;

  std::vector<std::uint32_t> visit_mark_;
  std::vector<double> visit_distance_;
  std::uint32_t epoch_ = 0;
  std::vector<FacetId> stack_;
  std::vector<FacetId> visible_;
  std::vector<Horizon> horizon_;
  std::vector<FacetId> new_facets_;
  std::vector<SubRidge> sub_ridges_;
  std::vector<int> choice_scratch_;
};

}  // namespace graspq
