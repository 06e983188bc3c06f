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

#include "graspq/types.h"

namespace graspq {

/// Tolerances and limits of the partial hull engine.
struct PartialHullOptions {
  /// A point is outside a facet (and sees it) iff n . x - o > distance_tolerance * s, where
  /// s = max_i |x_i| is the scale of the input. Points closer to a plane are on it. Must exceed
  /// the rounding error of a facet plane (about 1e-15 for well-conditioned facets) and stay well
  /// below the accuracy wanted from the metrics.
  double distance_tolerance = 1e-11;
  /// The input has rank < 6 (affinely: it lies in a hyperplane) when the greedy pivoted
  /// Gram-Schmidt that picks the initial simplex finds no point farther than
  /// rank_tolerance * s from the affine span of the points already picked.
  double rank_tolerance = 1e-10;
  /// Limit on expansions (points added) per reset(). 0 means "number of input points + 16":
  /// every expansion makes one point a vertex, so an exact hull needs at most N expansions.
  std::size_t max_iterations = 0;
  /// Limit on the facets alive at once (the pool size). Reaching it gives kFacetLimit.
  std::size_t max_facets = std::size_t{1} << 20;
  /// Limit on the facets created since reset() (facetsBuilt(); 0: none). An expansion that
  /// would pass it stops the engine with kFacetLimit.
  std::size_t max_facets_built = 0;
  /// Limit on the bytes of the outside sets (one bit per point and facet slot: N / 8 bytes a
  /// facet). An expansion that would pass it stops the engine with kFacetLimit.
  std::size_t max_outside_bytes = std::size_t{1} << 30;
  /// The engine stops with kTimeLimit once the steady clock is past this (checked at each
  /// expansion, every 64 steps of minimize() and every 256 facets of setKey(); max(): never).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// A new facet's plane is first obtained by rotating the plane of the deleted facet about the
  /// horizon ridge onto the apex (n = d_V n_N - d_N n_V from the two planes through the ridge,
  /// 30 flops); it is kept if its 6 vertices lie within plane_tolerance * s of it and the
  /// interior point lies below it by more than eps, otherwise the plane is recomputed from the
  /// vertices (a 5 x 6 elimination with complete pivoting).
  double plane_tolerance = 1e-14;
  /// Check every new facet's dihedral angle with each of its neighbours (6 dot products per
  /// facet). A concave angle beyond consistency_tolerance is reported as kNumericalFailure.
  bool check_convexity = true;
  /// A hull vertex may lie up to consistency_tolerance * s above a facet (the neighbour's vertex
  /// across a new ridge, or any vertex when a facet is certified) before the hull is declared
  /// inconsistent (kNumericalFailure): planes are exact only to rounding, so a vertex of a
  /// neighbour that is coplanar to within eps may end up slightly above. >= distance_tolerance.
  double consistency_tolerance = 5e-11;
};

/// Why the engine stopped.
enum class PartialHullStatus {
  kOk,
  kRankDeficient,     ///< no 7 affinely independent points: the input spans < 6 dimensions
  kOriginOutside,     ///< containOrigin(): a facet of the full hull has offset <= tolerance
  kIterationLimit,    ///< max_iterations expansions without an answer
  kFacetLimit,        ///< max_facets alive, max_facets_built built or max_outside_bytes reached
  kNumericalFailure,  ///< a consistency check failed; message() says which
  kPointLimit,        ///< reset(): more than PartialHull::kMaxPoints points
  kTimeLimit,         ///< expand(): past PartialHullOptions::deadline
};

std::string_view toString(PartialHullStatus status);

/// Index of a facet in the engine's pool.
using FacetId = std::int32_t;
inline constexpr FacetId kNoFacet = -1;

/// A facet of the partial hull: a 5-simplex of 6 input points.
struct HullFacet {
  Wrench normal = Wrench::Zero();  ///< unit, outward
  double offset = 0.0;             ///< n . x <= offset inside
  /// Point indices of the 6 vertices. neighbors[i] is the facet across the ridge opposite
  /// vertices[i] (the facet sharing all vertices but vertices[i]).
  std::array<std::int32_t, 6> vertices{};
  std::array<FacetId, 6> neighbors{};
  /// The point of the outside set farthest above the plane, or -1 if the set is empty.
  std::int32_t farthest_point = -1;
  double farthest_distance = 0.0;  ///< its signed distance (0 when the set is empty)
  std::int32_t outside_count = 0;  ///< size of the outside set
  bool alive = false;
  std::uint64_t serial = 0;  ///< creation number (1-based); distinguishes reused slots
  /// An upper bound of a support function h at `normal`, for keys of the form o / h(n)
  /// (SupportKey): +inf when none is known. The key writes it when it computes a bound or the
  /// exact value (a cache: mutable, the key sees facets as const). A new facet whose plane was
  /// rotated about a horizon ridge, n = (d_V n_N - d_N n_V) / L with both coefficients >= 0,
  /// inherits (d_V B_N - d_N B_V) / L from the bounds B_V, B_N of the two planes: a support
  /// function is sublinear, h(x n_N + y n_V) <= x h(n_N) + y h(n_V) for x, y >= 0. The key adds
  /// the rounding of n and of this sum (docs/support-index.md, "Inherited bounds").
  mutable double support_bound = std::numeric_limits<double>::infinity();
  bool hasOutside() const { return farthest_point >= 0; }
};

/// The priority of facets: the engine expands the facet with the smallest key. Evaluated for a
/// facet when it is created (its plane and outside set are final by then), for every alive facet
/// by setKey(), and again when a certification scan adds points to an empty outside set. A key
/// may therefore depend on HullFacet::hasOutside() (for example a cheap bound while the set is
/// non-empty and the exact value once it is empty: only facets with empty sets can stop
/// minimize()). Outside sets of alive facets never shrink.
///
/// A key may also be refinable (levels() > 1): the engine then queues every facet with the
/// cheapest lower bound, key(facet, 0), and when a facet reaches the top of the queue with a
/// level below levels() - 1 it re-queues it with the next, tighter bound, before expanding or
/// certifying it. Only the last level, operator(), may stop minimize(). Facets that never come
/// near the top never pay for a tight key, and a facet is expanded only when even its tightest
/// key is the smallest.
class FacetKey {
 public:
  virtual ~FacetKey() = default;
  /// The exact key (the last level).
  virtual double operator()(const HullFacet& facet) const = 0;
  /// Number of levels, >= 1; the last level is operator(). Read once by setKey() (and
  /// minimize()): it must not change while the key is in use.
  virtual int levels() const { return 1; }
  /// A lower bound of operator() at `level` < levels() - 1 (later levels usually tighter).
  virtual double bound(const HullFacet& facet, int /*level*/) const { return (*this)(facet); }
};

/// k(F) = o_F: for Q1 and for growing until the origin is inside.
class OffsetKey final : public FacetKey {
 public:
  double operator()(const HullFacet& facet) const override { return facet.offset; }
};

/// k(F) = -(distance of the farthest outside point), +inf for an empty outside set: classic
/// QuickHull order; minimize() with this key builds the full hull.
class FarthestPointKey final : public FacetKey {
 public:
  double operator()(const HullFacet& facet) const override {
    return facet.hasOutside() ? -facet.farthest_distance : std::numeric_limits<double>::infinity();
  }
};

/// What minimize() found.
struct MinimizeResult {
  PartialHullStatus status = PartialHullStatus::kOk;
  /// true: the facet with the smallest key has an empty outside set (certified by a scan of all
  /// points): it is a facet of the full hull and `key` is the minimum of the key over the full
  /// hull (for keys monotone under hull inclusion). false: stopped because the smallest key
  /// exceeded `stop_above` (status kOk) or because of a failure (status != kOk).
  bool converged = false;
  FacetId facet = kNoFacet;  ///< the facet with the smallest key when the run stopped
  double key = 0.0;          ///< its key
};

/// The 6-D partial QuickHull engine. Typical use:
/// @code
///   PartialHull hull;                       // once; reuse for every grasp
///   if (hull.reset(gws) != PartialHullStatus::kOk) ...;   // rank < 6
///   if (hull.containOrigin(1e-10) != PartialHullStatus::kOk) ...;  // not force closure
///   OffsetKey key;
///   MinimizeResult r = hull.minimize(key);  // r.key == Q1 when r.converged
/// @endcode
class PartialHull {
 public:
  explicit PartialHull(const PartialHullOptions& options = {});

  const PartialHullOptions& options() const { return options_; }
  /// Takes effect at the next reset().
  void setOptions(const PartialHullOptions& options) { options_ = options; }

  /// Loads the points (rows), picks the initial simplex, builds its 7 facets and their outside
  /// sets and orders them by OffsetKey. Keeps every buffer's capacity.
  /// @returns kOk, kRankDeficient (fewer than 7 points or rank < 6), kPointLimit (more than
  /// kMaxPoints points: the engine is left empty) or kNumericalFailure.
  /// @throws InputError if a coordinate is not finite.
  PartialHullStatus reset(const Eigen::Ref<const WrenchPoints>& points);

  /// The most points reset() accepts (sub-ridge keys pack 4 point indices in 16 bits each).
  static constexpr std::size_t kMaxPoints = 65535;

  /// Grows the hull until the origin is strictly inside: every facet offset > tolerance.
  /// Expands the facet with the smallest offset (a negative offset means the origin lies beyond
  /// that facet). If that facet has an empty outside set and offset <= tolerance, its plane
  /// supports the whole input, so the origin is not strictly inside the full hull:
  /// kOriginOutside (a result, not a failure: the engine stays usable). Leaves the key set to
  /// OffsetKey.
  PartialHullStatus containOrigin(double tolerance);

  /// Orders the facets by `key`: recomputes the key of every alive facet (unless both `key` and
  /// the key in use are OffsetKeys: the queue is in that order already). The engine keeps a
  /// pointer to `key` for the facets that later expansions create, so `key` must outlive every
  /// expand() and resume() call until the next setKey(), minimize(), containOrigin(),
  /// growToCompletion() or reset().
  void setKey(const FacetKey& key);

  /// setKey(key), then resume(stop_above).
  MinimizeResult minimize(const FacetKey& key,
                          double stop_above = std::numeric_limits<double>::infinity());
  /// With the current key: while the facet F with the smallest key has a non-empty outside set
  /// (and its key <= stop_above), expand F. See MinimizeResult.
  MinimizeResult resume(double stop_above = std::numeric_limits<double>::infinity());

  /// The facet with the smallest key under the current key, expanding nothing (converged is
  /// false; status kNumericalFailure if there is no facet or the engine has failed).
  MinimizeResult top();

  /// Adds the farthest point of `facet`'s outside set to the hull (one QuickHull step).
  /// @pre the facet is alive and has a non-empty outside set.
  PartialHullStatus expand(FacetId facet);

  /// Builds the rest of the hull (minimize with FarthestPointKey), then certifies every facet
  /// against every point. On kOk the facets are those of the full convex hull, triangulated
  /// (coplanar facets are kept apart), every point within eps of it.
  PartialHullStatus growToCompletion();

  // --- inspection ----------------------------------------------------------------------------
  PartialHullStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  std::size_t pointCount() const { return points_.size(); }
  const Wrench& point(std::int32_t index) const { return points_[static_cast<std::size_t>(index)]; }
  /// Size of the facet pool (alive and free slots); facet(id) for id < facetSlots().
  std::size_t facetSlots() const { return slots_; }
  const HullFacet& facet(FacetId id) const { return facets_[static_cast<std::size_t>(id)]; }
  std::size_t aliveFacetCount() const { return alive_count_; }
  /// The ids of the alive facets.
  std::vector<FacetId> aliveFacets() const;
  /// Facets created since reset(), including the 7 of the initial simplex.
  std::size_t facetsBuilt() const { return facets_built_; }
  /// The facets the last expand() deleted (their slots are free now; their ids say which facets
  /// they were) and the facets it created. For callers that keep per-facet data, such as the
  /// vertex association of Algorithm 1 of Liu and Carpin's OWS paper (CASE 2015).
  const std::vector<FacetId>& lastVisible() const { return visible_; }
  const std::vector<FacetId>& lastNewFacets() const { return new_facets_; }
  /// Recomputes a facet's key (after the caller changed what the key reads) and reorders it.
  void refreshKey(FacetId id) { pushKey(id); }
  /// Facets re-queued with a tighter key by minimize() (see FacetKey::levels).
  std::size_t keyRefinements() const { return key_refinements_; }
  /// The id (pool slot) of a facet, from a reference handed to a FacetKey.
  FacetId idOf(const HullFacet& facet) const { return static_cast<FacetId>(&facet - facets_.data()); }
  std::size_t iterations() const { return iterations_; }
  /// Certification scans that found a point missing from an outside set (tolerance effects).
  std::size_t outsideRepairs() const { return outside_repairs_; }
  /// New facets whose plane had to be recomputed from the vertices (see plane_tolerance).
  std::size_t planeRecomputations() const { return plane_recomputations_; }
  /// eps = distance_tolerance * scale, the absolute distance tolerance in use.
  double distanceTolerance() const { return eps_; }
  double scale() const { return scale_; }
  /// The centroid of the initial simplex: strictly inside every hull grown from it.
  const Wrench& interiorPoint() const { return interior_; }
  /// Sorted indices of the points that are vertices of alive facets.
  std::vector<std::int32_t> vertexIndices() const;
  /// Full consistency check (for tests; O(facets * points)): adjacency symmetric, each ridge
  /// shared by its two facets, normals unit, the interior point below every facet, every vertex
  /// on its facet's plane to `slack` * eps, every member of an outside set above its facet by
  /// more than eps, and no point above a facet with an empty outside set by more than
  /// `slack` * eps. Returns "" when consistent, otherwise the first problem found.
  std::string validate(double slack = 4.0) const;

 private:
  struct HeapEntry {
    double key;
    FacetId facet;
    std::uint32_t version;
    int level;  // of a refinable key (FacetKey::levels); levels() - 1 is the exact key
  };
  struct Horizon {
    FacetId visible;  // the deleted facet owning the ridge
    int slot;         // the ridge is opposite visible.vertices[slot]
    FacetId kept;     // the facet across the ridge, not visible
  };
  struct SubRidge {
    std::uint64_t key;  // the 4 point indices of R \ {vertex}, sorted and packed
    FacetId facet;      // the first new facet on it; kNoFacet once a second one matched it
    /// stamp * 8 + the first facet's vertex slot opposite the sub-ridge. The entry is empty
    /// unless stamp == ridge_stamp_: expand() empties the table by a new stamp, not a fill.
    std::uint32_t tag;
  };

  PartialHullStatus fail(PartialHullStatus status, std::string message);
  /// Past options_.deadline: fails the engine with kTimeLimit (unless it failed already), true.
  bool pastDeadline();
  FacetId allocateFacet();
  /// Makes room for `more` slots past slots_ in every per-slot array (references into the pool
  /// stay valid until the next call).
  void reserveSlots(std::size_t more);
  void freeFacet(FacetId id);
  /// Normal and offset through the 6 vertices, oriented away from interior_. False if the
  /// vertices do not define a plane to within eps (degenerate facet).
  bool computePlane(HullFacet& facet) const;
  /// Normalizes `n` into the facet's normal, sets the offset to the mean of its vertices' products
  /// and orients it away from interior_; false if a vertex is more than eps off that plane.
  bool finishPlane(HullFacet& facet, Wrench n) const;
  /// The plane of `facet` = (ridge of `visible` opposite `slot`) + apex, by rotation about the
  /// ridge (see plane_tolerance), else computePlane().
  bool rotatePlane(HullFacet& facet, const HullFacet& visible, const HullFacet& kept,
                   double visible_distance, double kept_distance);
  /// Fills the outside set of `id` from the candidate bits (already excluding vertices).
  void fillOutside(FacetId id, const std::uint64_t* candidates);
  std::uint64_t* outsideBits(FacetId id) {
    return outside_bits_.data() + static_cast<std::size_t>(id) * words_;
  }
  const std::uint64_t* outsideBits(FacetId id) const {
    return outside_bits_.data() + static_cast<std::size_t>(id) * words_;
  }
  double distance(FacetId id, std::int32_t point) const {
    const HullFacet& f = facets_[static_cast<std::size_t>(id)];
    return f.normal.dot(points_[static_cast<std::size_t>(point)]) - f.offset;
  }
  void pushKey(FacetId id, int level = 0);
  HeapEntry keyEntry(FacetId id, int level);
  /// Pops stale entries; returns the facet with the smallest key or kNoFacet.
  FacetId heapTop();
  /// Scans every point against the facet; adds the ones above it to its outside set.
  /// Returns false (and sets a failure) if a hull vertex is above it.
  bool certify(FacetId id, bool& found_outside);

  PartialHullOptions options_;
  PartialHullStatus status_ = PartialHullStatus::kRankDeficient;
  std::string message_;

  std::vector<Wrench> points_;
  double scale_ = 0.0;
  double eps_ = 0.0;
  double consistency_eps_ = 0.0;  // consistency_tolerance * scale
  Wrench interior_ = Wrench::Zero();
  std::size_t words_ = 0;  // 64-bit words per outside set
  std::vector<std::uint64_t> used_bits_;  // points that are (or were) hull vertices
  std::size_t max_iterations_ = 0;

  std::vector<HullFacet> facets_;  // slots [0, slots_) in use; the rest kept from earlier hulls
  std::size_t slots_ = 0;
  std::vector<std::uint64_t> outside_bits_;  // words_ per facet slot
  std::size_t slot_words_ = 0;               // the words_ the slot arrays are sized for
  std::vector<FacetId> free_slots_;
  std::size_t alive_count_ = 0;
  std::size_t facets_built_ = 0;
  std::size_t iterations_ = 0;
  std::size_t outside_repairs_ = 0;
  std::size_t plane_recomputations_ = 0;

  const FacetKey* key_ = nullptr;
  int key_levels_ = 1;  // key_->levels(), read once per setKey()
  bool offset_keyed_ = false;  // key_ is an OffsetKey (final): keyEntry() reads the offset itself
  OffsetKey offset_key_;
  FarthestPointKey farthest_key_;
  std::vector<HeapEntry> heap_;
  std::size_t key_refinements_ = 0;
  std::vector<std::uint32_t> key_version_;  // per slot; heap entries carry the version

  // scratch of expand(), kept to avoid allocation
  std::vector<std::uint32_t> visit_mark_;  // per slot: epoch * 2 + visible
  std::vector<double> visit_distance_;     // per slot: the apex's distance, when marked
  std::uint32_t epoch_ = 1;  // only grows (across reset() too), so old marks never match
  std::vector<FacetId> stack_;
  std::vector<FacetId> visible_;
  std::vector<Horizon> horizon_;
  std::vector<FacetId> new_facets_;
  std::vector<SubRidge> sub_ridges_;  // open-addressing hash table, power-of-two size
  std::uint32_t ridge_stamp_ = 0;     // < 2^29; kept across reset() (stale tags never match)
  std::vector<std::uint64_t> candidate_bits_;
  std::vector<Wrench> residual_scratch_;  // reset(): Gram-Schmidt residuals
};

}  // namespace graspq
