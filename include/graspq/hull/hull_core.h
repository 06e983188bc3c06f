/// @file
/// @brief The QuickHull machinery that the partial-hull engines share: the facet records and their
/// pool, the priority queue of facet keys, the plane rules, the expansion of a facet by one apex
/// (visible facets, horizon, new facets, their adjacency) and the consistency checks.
///
/// Two engines build on it (include/graspq/hull/partial_hull.h for the method and the numerics):
///  - PartialHull grows the hull of an explicit point set; a facet's farthest point comes from its
///    outside set (one bit per point), and a facet that reaches the top of the queue with an empty
///    set is certified by a scan of every point.
///  - ImplicitHull grows the hull of a Minkowski sum that is never enumerated; a facet's farthest
///    point comes from a support query (include/graspq/hull/implicit_hull.h).
/// What differs is supplied by the engine (the derived class, statically: the core calls it
/// without a virtual call, once per new facet in the inner loop):
///  - `void resizeSlotData(std::size_t slots)`: the engine's own per-slot arrays, for `slots`;
///  - `bool admitHorizon(std::size_t ridges)`: an engine limit on an expansion that creates
///    `ridges` facets (false after fail());
///  - `void fillNewFacet(FacetId id, FacetId visible, FacetId kept)`: the new facet's farthest
///    point (HullFacet::farthest_point, farthest_distance), from the deleted facet
///    and the kept facet across its horizon ridge;
///  - `void deferNewFacet(FacetId id, FacetId visible, FacetId kept)`: as fillNewFacet, but only
///    what computing the farthest point later takes; farthest_point is then kUnresolvedPoint;
///  - `void resolveFacet(FacetId id)`: computes the farthest point of a facet whose farthest_point
///    is kUnresolvedPoint (nothing otherwise);
///  - `bool finalizeTop(FacetId id, bool& final)`: the facet at the top of the queue has no point
///    above it by the engine's records; `final` true if that is certain, false if the engine found
///    points after all (it has updated the facet); false on failure (after fail());
///  - `std::string validateFacetPoints(FacetId id, double slack) const`: validate()'s check of a
///    facet's farthest point and outside records, "" when consistent.
#pragma once

#include <algorithm>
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

/// HullFacet::farthest_point of a facet whose outside set is not computed yet.
inline constexpr std::int32_t kUnresolvedPoint = -2;

/// A facet of the partial hull: a 5-simplex of 6 input points.
struct HullFacet {
  Wrench normal = Wrench::Zero();  ///< unit, outward
  double offset = 0.0;             ///< n . x <= offset inside
  /// Point indices of the 6 vertices. neighbors[i] is the facet across the ridge opposite
  /// vertices[i] (the facet sharing all vertices but vertices[i]).
  std::array<std::int32_t, 6> vertices{};
  std::array<FacetId, 6> neighbors{};
  /// The point of the outside set farthest above the plane, or -1 if the set is empty.
  /// (ImplicitHull keeps no sets: 0 stands for the support point of `normal`, found again when
  /// the facet is expanded.) No engine needs the set's size, so none counts it.
  /// kUnresolvedPoint: not computed yet (a facet left out of the queue, see
  /// HullCore::queueDeferred()); the engines compute it before anything reads it, and top(),
  /// resume() and the facets they report never have it.
  std::int32_t farthest_point = -1;
  double farthest_distance = 0.0;  ///< its signed distance (0 when the set is empty)
  bool alive = false;
  std::uint64_t serial = 0;  ///< creation number (1-based); distinguishes reused slots
  /// An upper bound of a support function h at `normal`, for keys of the form o / h(n)
  /// (SupportKey): +inf when none is known. The key writes it when it computes a bound or the
  /// exact value (a cache: mutable, the key sees facets as const); it is the bound of this
  /// facet and this key only: a new facet starts at +inf, even in a reused slot, and setKey()
  /// sets every facet's to +inf. A new facet whose plane was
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
  /// Whether the key reads a facet's outside set (farthest_point, farthest_distance,
  /// hasOutside()). If so, the engine computes the set of a facet before it keys the facet;
  /// a key that does not lets the engine leave the sets of facets it never expands uncomputed.
  virtual bool readsOutsideSet() const { return true; }
};

/// k(F) = o_F: for Q1 and for growing until the origin is inside.
class OffsetKey final : public FacetKey {
 public:
  double operator()(const HullFacet& facet) const override { return facet.offset; }
  bool readsOutsideSet() const override { return false; }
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
  /// points, or by an exact support query in ImplicitHull): it is a facet of the full hull and `key` is the minimum of the key over the full
  /// hull (for keys monotone under hull inclusion). false: stopped because the smallest key
  /// exceeded `stop_above` (status kOk) or because of a failure (status != kOk).
  bool converged = false;
  FacetId facet = kNoFacet;  ///< the facet with the smallest key when the run stopped
  double key = 0.0;          ///< its key
};

/// The state and steps shared by the partial-hull engines (see the file comment). Not used on its
/// own: PartialHull and ImplicitHull derive from it.
template <class Derived>
class HullCore {
 public:
  const PartialHullOptions& options() const { return options_; }
  /// Takes effect at the next reset().
  void setOptions(const PartialHullOptions& options) { options_ = options; }

  /// Grows the hull until the origin is strictly inside: every facet offset > tolerance.
  /// Expands the facet with the smallest offset (a negative offset means the origin lies beyond
  /// that facet). If that facet has no point above it and offset <= tolerance, its plane
  /// supports the whole input, so the origin is not strictly inside the full hull:
  /// kOriginOutside (a result, not a failure: the engine stays usable). Leaves the key set to
  /// OffsetKey.
  PartialHullStatus containOrigin(double tolerance);

  /// Orders the facets by `key`: recomputes the key of every alive facet (unless both `key` and
  /// the key in use are OffsetKeys: the queue is in that order already) and forgets every
  /// facet's support bound (HullFacet::support_bound belongs to the key that computed it). The
  /// engine keeps a pointer to `key` for the facets that later expansions create, so `key` must
  /// outlive every expand() and resume() call until the next setKey(), minimize(),
  /// containOrigin(), growToCompletion() or reset().
  void setKey(const FacetKey& key);

  /// setKey(key), then resume(stop_above).
  MinimizeResult minimize(const FacetKey& key, double stop_above = std::numeric_limits<double>::infinity());
  /// With the current key: while the facet F with the smallest key has a point above it (and its
  /// key <= stop_above), expand F. See MinimizeResult.
  MinimizeResult resume(double stop_above = std::numeric_limits<double>::infinity());

  /// The facet with the smallest key under the current key, expanding nothing (converged is
  /// false; status kNumericalFailure if there is no facet or the engine has failed).
  MinimizeResult top();

  // --- inspection ----------------------------------------------------------------------------
  PartialHullStatus status() const { return status_; }
  const std::string& message() const { return message_; }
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
  /// Expansions (points added) since reset().
  std::size_t iterations() const { return iterations_; }
  /// New facets whose plane had to be recomputed from the vertices (see plane_tolerance).
  std::size_t planeRecomputations() const { return plane_recomputations_; }
  /// Expansion attempts made again with other visibility thresholds (addApex()) since this engine
  /// was constructed.
  std::size_t visibilityRetries() const { return visibility_retries_; }
  /// eps = distance_tolerance * scale, the absolute distance tolerance in use.
  double distanceTolerance() const { return eps_; }
  double scale() const { return scale_; }
  /// The centroid of the initial simplex: strictly inside every hull grown from it.
  const Wrench& interiorPoint() const { return interior_; }

  /// The most points a hull may have as vertices: sub-ridge keys pack 4 point indices in 16 bits.
  static constexpr std::size_t kMaxHullPoints = 65535;

 protected:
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
  /// A new facet left out of the queue (see queueDeferred()); `serial` tells whether its slot
  /// still holds it.
  struct Deferred {
    FacetId facet;
    std::uint64_t serial;
  };
  struct SubRidge {
    std::uint64_t key;  // the 4 point indices of R \ {vertex}, sorted and packed
    FacetId facet;      // the first new facet on it; kNoFacet once a second one matched it
    /// stamp * 8 + the first facet's vertex slot opposite the sub-ridge. The entry is empty
    /// unless stamp == ridge_stamp_: addApex() empties the table by a new stamp, not a fill.
    std::uint32_t tag;
  };

  explicit HullCore(const PartialHullOptions& options) : options_(options) {}
  ~HullCore() = default;
  HullCore(const HullCore&) = default;
  HullCore& operator=(const HullCore&) = default;

  Derived& derived() { return static_cast<Derived&>(*this); }
  const Derived& derived() const { return static_cast<const Derived&>(*this); }

  PartialHullStatus fail(PartialHullStatus status, std::string message);
  /// Past options_.deadline: fails the engine with kTimeLimit (unless it failed already), true.
  bool pastDeadline();
  /// Starts a new hull: no facets, counters at zero, the key OffsetKey, status kOk. The pool's
  /// arrays keep their size (slots past the ones in use are reused without construction) unless
  /// `drop_slots`; versions and visit marks stay valid, since the queue is emptied and epoch_
  /// only grows.
  void clearHull(bool drop_slots);
  /// Sets scale_, eps_ and consistency_eps_ from the scale of the input.
  void setScale(double scale);
  FacetId allocateFacet();
  /// Makes room for `more` slots past slots_ in every per-slot array, the engine's too (references
  /// into the pool stay valid until the next call).
  void reserveSlots(std::size_t more);
  void freeFacet(FacetId id);
  /// The 7 facets of the simplex of points_[simplex[k]], oriented away from its centroid (which
  /// becomes interior_). basis is the orthonormal basis of Gram-Schmidt on the edges
  /// x_{k+1} - x_0, k = 0..5, in order (edge k has no component along basis vectors past k).
  /// The facets' farthest points are left to the engine. False after fail() if the simplex is too
  /// flat for the distance tolerance.
  bool buildSimplex(const std::array<std::int32_t, 7>& simplex, const std::array<Wrench, 6>& basis);
  /// Normal and offset through the 6 vertices, oriented away from interior_. False if the
  /// vertices do not define a plane to within eps (degenerate facet).
  bool computePlane(HullFacet& facet) const;
  /// Normalizes `n` into the facet's normal, sets the offset to the mean of its vertices' products
  /// and orients it away from interior_; false if a vertex is more than eps off that plane.
  bool finishPlane(HullFacet& facet, Wrench n) const;
  /// The plane of `facet` = (ridge of `visible` opposite `slot`) + apex, by rotation about the
  /// ridge (see plane_tolerance), else computePlane().
  bool rotatePlane(HullFacet& facet, const HullFacet& visible, const HullFacet& kept, double visible_distance,
                   double kept_distance);
  /// One QuickHull step: adds points_[apex] (above `start` by more than eps) to the hull. The
  /// facets it sees are deleted, the horizon ridges coned to it, the new facets' points found by
  /// the engine (fillNewFacet) and queued.
  /// When the expansion finds a concave ridge or a horizon that is not a closed ridge cycle, it
  /// is undone and made again with other visibility thresholds for the neighbours of visible
  /// facets (0, -eps, 4 eps instead of eps); only when every one fails does the engine fail.
  PartialHullStatus addApex(FacetId start, std::int32_t apex);
  /// addApex() once: a facet next to a visible one is visible when the apex is more than
  /// `visible_above` above it (the start facet: more than eps).
  PartialHullStatus addApexWith(FacetId start, std::int32_t apex, double visible_above);
  /// Whether addApex() takes `kept`, a neighbour of the visible facet `visible` that the apex
  /// is above by kept_distance in (0, eps], as visible too: when the new facet on their ridge
  /// would leave kept's far vertex more than eps above it (nearly coplanar facets, where the
  /// quotient of two tiny numbers decides). The apex is above kept's plane, so taking it as
  /// visible is what exact arithmetic would do.
  bool coplanarSeesApex(FacetId visible, FacetId kept, double kept_distance) const;
  double distance(FacetId id, std::int32_t point) const {
    const HullFacet& f = facets_[static_cast<std::size_t>(id)];
    return f.normal.dot(points_[static_cast<std::size_t>(point)]) - f.offset;
  }
  void pushKey(FacetId id, int level = 0);
  HeapEntry keyEntry(FacetId id, int level);
  /// Pops stale entries; returns the facet with the smallest key or kNoFacet.
  FacetId heapTop();
  /// Under an OffsetKey, addApex() queues a new facet only if its offset is at most
  /// offset_bound_ + consistency_eps_; the others wait in deferred_ (about 4 in 5 of them, which
  /// are never expanded), their outside sets not computed until something reads them
  /// (Derived::deferNewFacet(), Derived::resolveFacet()). This queues every deferred facet that
  /// is still alive with an offset below `below` (the rest stay; dead ones are dropped) and
  /// returns whether there was one.
  /// resume() and top() call it before they report a facet as the smallest, so every answer is
  /// the one of a queue holding every facet, whatever offset_bound_ is (docs/design.md, "Facets
  /// left out of the queue").
  bool queueDeferred(double below);
  /// offset_bound_ lowered to o_F + max(d_F, 0) of a facet whose outside set is computed.
  void tightenOffsetBound(const HullFacet& f) {
    offset_bound_ = std::min(offset_bound_, f.offset + std::max(f.farthest_distance, 0.0));
  }
  /// validate()'s structural part: adjacency symmetric, each ridge shared by its two facets,
  /// normals unit, the interior point below every facet, every vertex on its facet's plane to
  /// `slack` * eps, the alive count; and the engine's validateFacetPoints for each facet.
  std::string validateHull(double slack) const;

  PartialHullOptions options_;
  PartialHullStatus status_ = PartialHullStatus::kRankDeficient;
  std::string message_;

  std::vector<Wrench> points_;  // the hull's points (for ImplicitHull: those materialised so far)
  double scale_ = 0.0;
  double eps_ = 0.0;
  double consistency_eps_ = 0.0;  // consistency_tolerance * scale
  Wrench interior_ = Wrench::Zero();
  std::size_t max_iterations_ = 0;

  std::vector<HullFacet> facets_;  // slots [0, slots_) in use; the rest kept from earlier hulls
  std::size_t slots_ = 0;
  std::vector<FacetId> free_slots_;
  std::size_t alive_count_ = 0;
  std::size_t facets_built_ = 0;
  std::size_t iterations_ = 0;
  std::size_t plane_recomputations_ = 0;

  const FacetKey* key_ = nullptr;
  int key_levels_ = 1;          // key_->levels(), read once per setKey()
  bool key_reads_outside_ = false;  // key_->readsOutsideSet(), read once per setKey()
  bool offset_keyed_ = false;   // key_ is an OffsetKey (final): keyEntry() reads the offset itself
  OffsetKey offset_key_;
  std::vector<HeapEntry> heap_;
  /// min over the facets F made since reset() of o_F + max(d_F, 0), d_F the distance of F's
  /// farthest point: h(n_F) <= that, so it bounds the smallest offset of the full hull from above
  /// (with outside sets as exact as their tolerance; queueDeferred() makes answers independent of it).
  double offset_bound_ = std::numeric_limits<double>::infinity();
  std::vector<Deferred> deferred_;
  double deferred_min_ = std::numeric_limits<double>::infinity();  // <= every deferred offset
  std::size_t key_refinements_ = 0;
  std::vector<std::uint32_t> key_version_;  // per slot; heap entries carry the version

  // scratch of addApex(), kept to avoid allocation
  std::vector<std::uint32_t> visit_mark_;  // per slot: epoch * 2 + visible
  std::vector<double> visit_distance_;     // per slot: the apex's distance, when marked
  std::uint32_t epoch_ = 1;  // only grows (across reset() too), so old marks never match
  std::vector<FacetId> stack_;
  std::vector<FacetId> visible_;
  std::vector<Horizon> horizon_;
  std::vector<FacetId> new_facets_;
  std::vector<SubRidge> sub_ridges_;  // open-addressing hash table, power-of-two size
  std::uint32_t ridge_stamp_ = 0;     // < 2^29; kept across reset() (stale tags never match)
  bool retryable_ = false;            // addApexWith() failed in a way exact visibility may avoid
  std::size_t visibility_retries_ = 0;  // expansions made again with other thresholds, since construction
};

template <class Derived>
std::vector<FacetId> HullCore<Derived>::aliveFacets() const {
  std::vector<FacetId> ids;
  ids.reserve(alive_count_);
  for (std::size_t slot = 0; slot < slots_; ++slot) {
    if (facets_[slot].alive) ids.push_back(static_cast<FacetId>(slot));
  }
  return ids;
}

}  // namespace graspq
