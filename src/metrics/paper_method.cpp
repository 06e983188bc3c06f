#include "graspq/metrics/paper_method.h"

#include <limits>
#include <vector>

#include "graspq/hull/convex_hull.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/metrics/force_closure.h"
#include "../common.h"

namespace graspq {
namespace {

using detail::kInf;

/// The exit scale of the ray t v through the plane n . x = o, or +inf if the ray never meets it.
inline double exitScale(const HullFacet& facet, const Wrench& v) {
  const double along = facet.normal.dot(v);
  return along > 0.0 ? facet.offset / along : kInf;
}

/// The association of Algorithm 1: for every facet slot, the OWS vertices whose ray leaves the
/// partial hull through it, and their smallest exit scale r_min. A slot's entry belongs to the
/// facet whose creation serial it records (slots are reused after deletions).
class Association final : public FacetKey {
 public:
  explicit Association(const PartialHull& engine) : engine_(engine) {}

  double operator()(const HullFacet& facet) const override {
    const auto slot = static_cast<std::size_t>(engine_.idOf(facet));
    if (slot >= serial_.size() || serial_[slot] != facet.serial) return kInf;  // not associated yet
    return r_min_[slot];
  }
  bool readsOutsideSet() const override { return false; }  // the association only

  void reserve(std::size_t slots) {
    if (serial_.size() < slots) {
      serial_.resize(slots, 0);
      r_min_.resize(slots, kInf);
      vertices_.resize(slots);
    }
  }
  void clear(FacetId id) {
    reserve(static_cast<std::size_t>(id) + 1);
    const auto slot = static_cast<std::size_t>(id);
    serial_[slot] = engine_.facet(id).serial;
    r_min_[slot] = kInf;
    vertices_[slot].clear();
  }
  void add(FacetId id, int vertex, double r) {
    const auto slot = static_cast<std::size_t>(id);
    vertices_[slot].push_back(vertex);
    r_min_[slot] = std::min(r_min_[slot], r);
  }
  /// Moves the vertex lists of `slots` (deleted facets) into `out`.
  void take(const std::vector<FacetId>& slots, std::vector<int>& out) {
    for (FacetId id : slots) {
      const auto slot = static_cast<std::size_t>(id);
      if (slot >= vertices_.size()) continue;
      out.insert(out.end(), vertices_[slot].begin(), vertices_[slot].end());
      vertices_[slot].clear();
    }
  }

 private:
  const PartialHull& engine_;
  std::vector<std::uint64_t> serial_;
  std::vector<double> r_min_;
  std::vector<std::vector<int>> vertices_;
};

/// Associates each vertex with the facet among `candidates` of smallest positive exit scale.
void associate(const std::vector<int>& vertices, const std::vector<FacetId>& candidates, const PartialHull& engine,
               const Eigen::Ref<const WrenchPoints>& points, Association& association) {
  for (int v : vertices) {
    const Wrench w = points.row(v).transpose();
    double best = kInf;
    FacetId where = kNoFacet;
    for (FacetId id : candidates) {
      const double r = exitScale(engine.facet(id), w);
      if (r < best) {
        best = r;
        where = id;
      }
    }
    // A vertex whose ray meets no candidate plane (v . n <= 0 for all) leaves through none:
    // possible only for a vertex whose ray never leaves the hull, i.e. v = 0.
    if (where != kNoFacet) association.add(where, v, best);
  }
}

}  // namespace

GraspQuality paperQows(const Eigen::Ref<const WrenchPoints>& gws, const Eigen::Ref<const WrenchPoints>& ows_vertices,
                       const SupportMethodOptions& options) {
  GraspQuality result;
  result.method = Method::kPaper;
  if (ows_vertices.rows() == 0) {
    result.status = QualityStatus::kDegenerateInput;
    result.message = "the object wrench space is empty";
    return result;
  }
  thread_local PartialHull engine;
  engine.setOptions(options.hull);
  PartialHullStatus status = PartialHullStatus::kOk;
  auto fail = [&](const std::string& stage) {
    const QualityStatus why = qualityStatusOf(engine.status());
    if (isWorkLimit(why)) {  // a bound on the work, not a numerical failure: no fallback
      GraspQuality stopped;
      stopped.method = Method::kPaper;
      stopped.status = why;
      stopped.facets_built = engine.facetsBuilt();
      stopped.message = "partial hull " + std::string(toString(engine.status())) + " (" + stage + ": " +
                        engine.message() + ")";
      return stopped;
    }
    // Same fallback as the support method: the exact value from qhull's full hull, within the
    // same limits.
    BruteForceOptions limits;
    limits.hull.max_facets = options.hull.max_facets_built;
    limits.hull.deadline = options.hull.deadline;
    GraspQuality brute = bruteForceQuality(gws, ows_vertices, {.q1 = false, .qows = true}, limits);
    if (isWorkLimit(brute.status)) return brute;
    brute.method = Method::kPaper;
    brute.message = "partial hull " + std::string(toString(engine.status())) + " (" + stage + ": " +
                    engine.message() + "); values from qhull's full hull";
    if (!options.qhull_fallback) {
      brute = GraspQuality{};
      brute.method = Method::kPaper;
      brute.status = QualityStatus::kNumericalFailure;
      brute.message = "partial hull " + std::string(toString(engine.status())) + " (" + stage + ")";
    }
    return brute;
  };
  const ClosureVerdict closure =
      partialHullClosure(engine, gws, {options.force_closure_tolerance, options.rank_tolerance});
  result.facets_built = engine.facetsBuilt();
  if (closure.status == QualityStatus::kNumericalFailure) return fail(closure.message);
  if (!closure.forceClosure()) {
    result.status = closure.status;
    result.message = closure.message;
    return result;
  }
  result.force_closure = true;

  // Initial association of every vertex with the facets of P.
  Association association(engine);
  const std::vector<FacetId> alive = engine.aliveFacets();
  association.reserve(engine.facetSlots());
  for (FacetId id : alive) association.clear(id);
  std::vector<int> all(static_cast<std::size_t>(ows_vertices.rows()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  associate(all, alive, engine, ows_vertices, association);
  engine.setKey(association);

  std::vector<int> orphans;
  for (std::size_t iteration = 0;; ++iteration) {
    const MinimizeResult top = engine.top();
    if (top.facet == kNoFacet) return fail("empty queue");
    const HullFacet& facet = engine.facet(top.facet);
    if (!facet.hasOutside()) {
      if (!(top.key < kInf)) {
        result.status = QualityStatus::kDegenerateInput;
        result.message = "no OWS ray leaves the GWS";
        return result;
      }
      result.qows = top.key;
      result.facets_built = engine.facetsBuilt();
      return result;
    }
    if (options.hull.max_iterations > 0 && iteration >= options.hull.max_iterations) return fail("iteration limit");
    status = engine.expand(top.facet);
    if (status != PartialHullStatus::kOk) return fail("expansion");
    // Re-associate the vertices of every deleted facet with the new facets only.
    orphans.clear();
    association.take(engine.lastVisible(), orphans);
    const std::vector<FacetId>& created = engine.lastNewFacets();
    association.reserve(engine.facetSlots());
    for (FacetId id : created) association.clear(id);
    associate(orphans, created, engine, ows_vertices, association);
    for (FacetId id : created) engine.refreshKey(id);
  }
}

}  // namespace graspq
