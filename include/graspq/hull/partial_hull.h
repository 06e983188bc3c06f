/// @file
/// @brief A partial convex hull of a 6-D point set (our own QuickHull, no qhull inside): a hull
/// that is grown only where the caller's priority says, so that a metric defined by a minimum
/// over the facets of the full hull can stop as soon as the minimizing facet is known to be a
/// facet of the full hull (docs/design.md section 2, methods `pqh` and `support`).
///
/// The engine is the classic QuickHull (Barber, Dobkin and Huhdanpaa, "The Quickhull algorithm
/// for convex hulls", ACM TOMS 1996) specialised to dimension 6 and made partial as in Liu and
/// Carpin, "Fast grasp quality evaluation with partial convex hull computation", ICRA 2015, and
/// Strandberg and Wahlberg, "A method for grasp evaluation based on disturbance force rejection",
/// IEEE T-RO 2006:
///  - The hull P starts as a simplex of 7 affinely independent input points.
///  - Every facet F is a 5-simplex with a unit outward normal n_F and an offset o_F
///    (n_F . x <= o_F inside), and an *outside set*: every input point x with
///    n_F . x - o_F > distance tolerance. (Outside sets may overlap: a point is kept in the set of
///    every facet it is above, so an empty set means that F's plane supports the whole input.)
///  - Expanding F adds its farthest outside point p: the facets visible from p (found by a search
///    from F over the adjacency) are deleted and the ridges of the horizon are coned to p.
///  - A priority queue orders the facets by a key the caller chooses (FacetKey). minimize()
///    expands the facet with the smallest key until that facet has an empty outside set; that
///    facet is then a facet of the full hull. For a key k(F) = o_F / h(n_F) that is monotone
///    under inclusion of hulls (P inside CH(all points) implies min_P k <= min_CH k), the key
///    of that facet is the exact minimum over the full hull (proof in docs/design.md section 2).
///
/// Numerics (docs/design.md section 3). All tolerances are relative to the scale s = max_i |x_i|
/// of the input and live in PartialHullOptions:
///  - a point is outside (or sees) a facet iff its signed distance exceeds
///    eps = distance_tolerance * s; points within eps of a plane are on it. Each contact's cone
///    edge wrenches are coplanar in 6-D, so such coplanar points are the rule, not the exception.
///    Visibility uses the same eps as outside sets, so the apex always sees the expanded facet.
///  - a new facet R + {p} on a horizon ridge R is never degenerate in exact arithmetic: the
///    visible facet V that owned R is seen from p by more than eps, so p is more than eps away
///    from the 4-flat of R. Its plane is V's plane rotated about R onto p: with N the kept
///    facet across R, d_V = n_V.p - o_V > eps and d_N = n_N.p - o_N <= eps, the normal is
///    normalize(d_V n_N - d_N n_V) (both planes contain R, so this is the combination through
///    p); if its vertices do not fit it to plane_tolerance, or the interior point is not below
///    it by more than eps, the plane is recomputed from the 6 vertices by elimination. Each new facet is then checked: its vertices fit its plane to
///    eps, the interior point lies below it by more than eps, the dihedral angle with each
///    neighbour is convex to consistency_tolerance, and every new ridge is shared by exactly two
///    new facets (the horizon is a closed ridge cycle). A failed check stops the engine with
///    kNumericalFailure; it never produces a facet that is silently wrong. On random grasps no
///    check fails (see tests/metrics/support_method_test.cpp); inputs with sliver facets, such
///    as points duplicated with a 1e-10 perturbation, can make them fail.
///  - the outside set of a new facet R + {p} is computed from the outside sets of V and N only
///    (a point above R + {p} is above V or above N: the conflict-graph lemma of randomized
///    incremental hulls, de Berg et al., Computational Geometry, lemma 11.6).
///  - when minimize() finds the minimizing facet with an empty outside set it certifies it by a
///    scan over every input point (a support query), so the value returned rests on an explicit
///    check, not only on the bookkeeping of outside sets.
///
/// The facet pool, the queue, the planes and the expansion step are HullCore's
/// (include/graspq/hull/hull_core.h), shared with the L-infinity engine ImplicitHull; PartialHull
/// adds the outside sets and the certification scan.
///
/// Storage: facets live in a pool addressed by index; deleted facets' slots are reused. All
/// buffers are kept across reset() calls, so an engine reused for many grasps stops allocating
/// once it has seen its largest hull. An engine is not thread safe; use one per thread.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "graspq/hull/hull_core.h"
#include "graspq/types.h"

namespace graspq {

/// The 6-D partial QuickHull engine. Typical use:
/// @code
///   PartialHull hull;                       // once; reuse for every grasp
///   if (hull.reset(gws) != PartialHullStatus::kOk) ...;   // rank < 6
///   if (hull.containOrigin(1e-10) != PartialHullStatus::kOk) ...;  // not force closure
///   OffsetKey key;
///   MinimizeResult r = hull.minimize(key);  // r.key == Q1 when r.converged
/// @endcode
class PartialHull : public HullCore<PartialHull> {
 public:
  explicit PartialHull(const PartialHullOptions& options = {}) : HullCore(options) {}

  /// Loads the points (rows), picks the initial simplex, builds its 7 facets and their outside
  /// sets and orders them by OffsetKey. Keeps every buffer's capacity.
  /// @returns kOk, kRankDeficient (fewer than 7 points or rank < 6), kPointLimit (more than
  /// kMaxPoints points: the engine is left empty) or kNumericalFailure.
  /// @throws InputError if a coordinate is not finite.
  PartialHullStatus reset(const Eigen::Ref<const WrenchPoints>& points);

  /// The most points reset() accepts (sub-ridge keys pack 4 point indices in 16 bits each).
  static constexpr std::size_t kMaxPoints = kMaxHullPoints;

  /// Adds the farthest point of `facet`'s outside set to the hull (one QuickHull step).
  /// @pre the facet is alive and has a non-empty outside set.
  PartialHullStatus expand(FacetId facet);

  /// Builds the rest of the hull (minimize with FarthestPointKey), then certifies every facet
  /// against every point. On kOk the facets are those of the full convex hull, triangulated
  /// (coplanar facets are kept apart), every point within eps of it.
  PartialHullStatus growToCompletion();

  // --- inspection (and HullCore's) -----------------------------------------------------------
  std::size_t pointCount() const { return points_.size(); }
  const Wrench& point(std::int32_t index) const { return points_[static_cast<std::size_t>(index)]; }
  /// Certification scans that found a point missing from an outside set (tolerance effects).
  std::size_t outsideRepairs() const { return outside_repairs_; }
  /// Sorted indices of the points that are vertices of alive facets.
  std::vector<std::int32_t> vertexIndices() const;
  /// Full consistency check (for tests; O(facets * points)): adjacency symmetric, each ridge
  /// shared by its two facets, normals unit, the interior point below every facet, every vertex
  /// on its facet's plane to `slack` * eps, every member of an outside set above its facet by
  /// more than eps, and no point above a facet with an empty outside set by more than
  /// `slack` * eps. Returns "" when consistent, otherwise the first problem found.
  std::string validate(double slack = 4.0) const { return validateHull(slack); }

 private:
  friend class HullCore<PartialHull>;

  // HullCore's engine steps (see include/graspq/hull/hull_core.h)
  void resizeSlotData(std::size_t slots) { outside_bits_.resize(slots * words_, 0); }
  bool admitHorizon(std::size_t ridges);
  void fillNewFacet(FacetId id, FacetId visible, FacetId kept);
  /// The candidates (the union of the parents' bits, without vertices: their outside sets, or
  /// their own candidates if those are not scanned yet) kept in the facet's own bits, scanned by
  /// resolveFacet() when something reads the set.
  void deferNewFacet(FacetId id, FacetId visible, FacetId kept);
  void resolveFacet(FacetId id) {
    if (facets_[static_cast<std::size_t>(id)].farthest_point == kUnresolvedPoint) resolveOutside(id);
  }
  void resolveOutside(FacetId id);
  bool finalizeTop(FacetId id, bool& final);
  std::string validateFacetPoints(FacetId id, double slack) const;

  /// Fills the outside set of `id` from the candidate bits (already excluding vertices).
  void fillOutside(FacetId id, const std::uint64_t* candidates);
  std::uint64_t* outsideBits(FacetId id) {
    return outside_bits_.data() + static_cast<std::size_t>(id) * words_;
  }
  const std::uint64_t* outsideBits(FacetId id) const {
    return outside_bits_.data() + static_cast<std::size_t>(id) * words_;
  }
  /// Scans every point against the facet; adds the ones above it to its outside set.
  /// Returns false (and sets a failure) if a hull vertex is above it.
  bool certify(FacetId id, bool& found_outside);

  std::size_t words_ = 0;  // 64-bit words per outside set
  std::vector<std::uint64_t> used_bits_;  // points that are (or were) hull vertices
  std::vector<std::uint64_t> outside_bits_;  // words_ per facet slot
  std::size_t slot_words_ = 0;               // the words_ the slot arrays are sized for
  std::size_t outside_repairs_ = 0;
  FarthestPointKey farthest_key_;
  std::vector<std::uint64_t> candidate_bits_;
  std::vector<Wrench> residual_scratch_;  // reset(): Gram-Schmidt residuals
};

extern template class HullCore<PartialHull>;

}  // namespace graspq
