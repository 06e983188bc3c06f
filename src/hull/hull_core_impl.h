// The definitions of HullCore (include/graspq/hull/hull_core.h), for the engines' own sources:
// src/hull/partial_hull.cpp and src/hull/implicit_hull.cpp include this and instantiate the core
// for their engine.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <sstream>
#include <utility>

#include "graspq/hull/hull_core.h"
#include "../common.h"

namespace graspq {
template <class Derived>
PartialHullStatus HullCore<Derived>::fail(PartialHullStatus status, std::string message) {
  status_ = status;
  message_ = std::move(message);
  return status;
}

template <class Derived>
bool HullCore<Derived>::pastDeadline() {
  if (options_.deadline == std::chrono::steady_clock::time_point::max() ||
      std::chrono::steady_clock::now() <= options_.deadline) {
    return false;
  }
  if (status_ == PartialHullStatus::kOk) fail(PartialHullStatus::kTimeLimit, "past the time limit");
  return true;
}

template <class Derived>
void HullCore<Derived>::clearHull(bool drop_slots) {
  status_ = PartialHullStatus::kOk;
  message_.clear();
  slots_ = 0;
  free_slots_.clear();
  heap_.clear();
  deferred_.clear();
  deferred_min_ = std::numeric_limits<double>::infinity();
  offset_bound_ = std::numeric_limits<double>::infinity();
  key_refinements_ = 0;
  alive_count_ = 0;
  facets_built_ = 0;
  iterations_ = 0;
  plane_recomputations_ = 0;
  key_ = &offset_key_;
  key_levels_ = 1;
  offset_keyed_ = false;  // the queue is empty: the engine's setKey() at the end of reset() fills it
  if (drop_slots) {
    facets_.clear();
    key_version_.clear();
    visit_mark_.clear();
    visit_distance_.clear();
  }
}

template <class Derived>
void HullCore<Derived>::setScale(double scale) {
  scale_ = scale;
  eps_ = options_.distance_tolerance * scale_;
  consistency_eps_ = std::max(options_.consistency_tolerance, options_.distance_tolerance) * scale_;
}

template <class Derived>
FacetId HullCore<Derived>::allocateFacet() {
  FacetId id;
  if (!free_slots_.empty()) {
    id = free_slots_.back();
    free_slots_.pop_back();
  } else {
    // slots past slots_ are kept from earlier hulls (reserveSlots() made room): no construction
    id = static_cast<FacetId>(slots_++);
  }
  HullFacet& f = facets_[static_cast<std::size_t>(id)];
  f.alive = true;
  f.serial = ++facets_built_;
  f.farthest_point = -1;
  f.farthest_distance = 0.0;
  f.support_bound = std::numeric_limits<double>::infinity();  // a reused slot's bound was another plane's
  f.neighbors.fill(kNoFacet);
  ++key_version_[static_cast<std::size_t>(id)];
  ++alive_count_;
  return id;
}

template <class Derived>
void HullCore<Derived>::freeFacet(FacetId id) {
  HullFacet& f = facets_[static_cast<std::size_t>(id)];
  f.alive = false;
  ++key_version_[static_cast<std::size_t>(id)];
  --alive_count_;
  free_slots_.push_back(id);
}

template <class Derived>
void HullCore<Derived>::reserveSlots(std::size_t more) {
  const std::size_t need = slots_ + more;
  if (need <= facets_.size()) return;
  const std::size_t size = std::max(need, 2 * facets_.size());
  facets_.resize(size);
  key_version_.resize(size, 0);
  visit_mark_.resize(size, 0);
  visit_distance_.resize(size, 0.0);
  derived().resizeSlotData(size);
}

template <class Derived>
bool HullCore<Derived>::computePlane(HullFacet& facet) const {
  // The normal spans the null space of the 5 x 6 matrix of edge vectors v_k - v_0: Gaussian
  // elimination with complete pivoting, then back substitution with the free variable = 1.
  const Wrench& v0 = points_[static_cast<std::size_t>(facet.vertices[0])];
  Eigen::Matrix<double, 5, 6> e;
  for (int k = 0; k < 5; ++k) {
    e.row(k) = (points_[static_cast<std::size_t>(facet.vertices[static_cast<std::size_t>(k + 1)])] - v0).transpose();
  }
  std::array<int, 6> perm{0, 1, 2, 3, 4, 5};
  for (int k = 0; k < 5; ++k) {
    int pr = k, pc = k;
    double best = -1.0;
    for (int r = k; r < 5; ++r) {
      for (int c = k; c < 6; ++c) {
        const double a = std::abs(e(r, c));
        if (a > best) {
          best = a;
          pr = r;
          pc = c;
        }
      }
    }
    if (!(best > 0.0)) return false;
    if (pr != k) e.row(pr).swap(e.row(k));
    if (pc != k) {
      e.col(pc).swap(e.col(k));
      std::swap(perm[static_cast<std::size_t>(pc)], perm[static_cast<std::size_t>(k)]);
    }
    const double inv = 1.0 / e(k, k);
    for (int r = k + 1; r < 5; ++r) {
      const double factor = e(r, k) * inv;
      if (factor != 0.0) {
        for (int c = k + 1; c < 6; ++c) e(r, c) -= factor * e(k, c);
      }
      e(r, k) = 0.0;
    }
  }
  std::array<double, 6> y{};
  y[5] = 1.0;
  for (int k = 4; k >= 0; --k) {
    double s = 0.0;
    for (int c = k + 1; c < 6; ++c) s += e(k, c) * y[static_cast<std::size_t>(c)];
    y[static_cast<std::size_t>(k)] = -s / e(k, k);
  }
  Wrench n;
  for (int c = 0; c < 6; ++c) n[perm[static_cast<std::size_t>(c)]] = y[static_cast<std::size_t>(c)];
  return finishPlane(facet, n);
}

template <class Derived>
bool HullCore<Derived>::finishPlane(HullFacet& facet, Wrench n) const {
  const double norm = n.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return false;
  n /= norm;
  double offset = 0.0;
  std::array<double, 6> dots{};
  for (int k = 0; k < 6; ++k) {
    dots[static_cast<std::size_t>(k)] = n.dot(points_[static_cast<std::size_t>(facet.vertices[static_cast<std::size_t>(k)])]);
    offset += dots[static_cast<std::size_t>(k)];
  }
  offset /= 6.0;
  double residual = 0.0;
  for (double d : dots) residual = std::max(residual, std::abs(d - offset));
  if (!(residual <= eps_)) return false;
  // Orient away from the interior point.
  const double side = n.dot(interior_) - offset;
  if (side > 0.0) {
    n = -n;
    offset = -offset;
  }
  facet.normal = n;
  facet.offset = offset;
  return true;
}

template <class Derived>
bool HullCore<Derived>::rotatePlane(HullFacet& facet, const HullFacet& visible, const HullFacet& kept,
                                    double visible_distance, double kept_distance) {
  // Both planes contain the ridge R, so n_V and n_N span the normals of the 4-flat of R; the
  // combination orthogonal to (apex - r0) is n = d_V n_N - d_N n_V, with d_V = n_V.p - o_V > eps
  // and d_N = n_N.p - o_N <= eps. It points outward: both coefficients weigh outward normals,
  // and the interior point is below both planes.
  Wrench n = visible_distance * kept.normal - kept_distance * visible.normal;
  const double norm = n.norm();
  if (norm > 0.0 && std::isfinite(norm)) {
    n /= norm;
    std::array<double, 6> dots{};
    double offset = 0.0;
    for (int k = 0; k < detail::kDim; ++k) {
      dots[static_cast<std::size_t>(k)] = n.dot(points_[static_cast<std::size_t>(facet.vertices[static_cast<std::size_t>(k)])]);
      offset += dots[static_cast<std::size_t>(k)];
    }
    offset /= 6.0;
    double residual = 0.0;
    for (double d : dots) residual = std::max(residual, std::abs(d - offset));
    // the interior point below by more than eps, as addApex() requires of every new facet
    if (residual <= options_.plane_tolerance * scale_ && offset - n.dot(interior_) > eps_) {
      facet.normal = n;
      facet.offset = offset;
      // Sublinearity of support functions (HullFacet::support_bound): kept only for weights
      // x + y <= 2, so that the rounding of n stays below what the key's slack covers.
      const double x = visible_distance / norm, y = -kept_distance / norm;
      if (y >= 0.0 && x + y <= 2.0 && kept.support_bound < std::numeric_limits<double>::infinity() &&
          visible.support_bound < std::numeric_limits<double>::infinity()) {
        facet.support_bound = x * kept.support_bound + y * visible.support_bound;
      }
      return true;
    }
  }
  ++plane_recomputations_;
  return computePlane(facet);
}

template <class Derived>
bool HullCore<Derived>::buildSimplex(const std::array<std::int32_t, 7>& simplex, const std::array<Wrench, 6>& basis) {
  constexpr int kDim = detail::kDim;
  // The simplex's edge vectors x_{k+1} - x_0 in the orthonormal basis: lower triangular (x_{k+1}
  // has no component along later basis vectors), with the Gram-Schmidt lengths on the diagonal.
  Eigen::Matrix<double, 6, 6> edge_coordinates = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < kDim; ++k) {
    const Wrench e = points_[static_cast<std::size_t>(simplex[static_cast<std::size_t>(k + 1)])] -
                     points_[static_cast<std::size_t>(simplex[0])];
    for (int j = 0; j <= k; ++j) edge_coordinates(k, j) = basis[static_cast<std::size_t>(j)].dot(e);
  }
  interior_ = Wrench::Zero();
  for (std::int32_t s : simplex) interior_ += points_[static_cast<std::size_t>(s)];
  interior_ /= 7.0;

  // Facet i omits simplex vertex i; across its vertex slot holding simplex vertex j lies facet j.
  std::array<FacetId, 7> ids{};
  reserveSlots(7);
  for (int i = 0; i < 7; ++i) ids[static_cast<std::size_t>(i)] = allocateFacet();
  for (int i = 0; i < 7; ++i) {
    HullFacet& f = facets_[static_cast<std::size_t>(ids[static_cast<std::size_t>(i)])];
    int slot = 0;
    for (int j = 0; j < 7; ++j) {
      if (j == i) continue;
      f.vertices[static_cast<std::size_t>(slot)] = simplex[static_cast<std::size_t>(j)];
      f.neighbors[static_cast<std::size_t>(slot)] = ids[static_cast<std::size_t>(j)];
      ++slot;
    }
    // Facet i's normal in the basis: orthogonal to the edges to the vertices it keeps, so
    // c y = e_{i-1} for i >= 1 (only the edge to vertex i is off the plane) and c y = (1, ..., 1)
    // for i = 0 (every edge from vertex 0 rises equally). Forward substitution, c lower triangular.
    std::array<double, 6> y{};
    for (int k = 0; k < kDim; ++k) {
      double rhs = i == 0 ? 1.0 : (k == i - 1 ? 1.0 : 0.0);
      for (int j = 0; j < k; ++j) rhs -= edge_coordinates(k, j) * y[static_cast<std::size_t>(j)];
      y[static_cast<std::size_t>(k)] = rhs / edge_coordinates(k, k);
    }
    Wrench normal = Wrench::Zero();
    for (int k = 0; k < kDim; ++k) normal += y[static_cast<std::size_t>(k)] * basis[static_cast<std::size_t>(k)];
    const bool planed = finishPlane(f, normal) || computePlane(f);  // elimination if it does not fit
    if (!planed || !(f.offset - f.normal.dot(interior_) > eps_)) {
      fail(PartialHullStatus::kNumericalFailure, "the initial simplex is too flat for the distance tolerance");
      return false;
    }
  }
  return true;
}

template <class Derived>
typename HullCore<Derived>::HeapEntry HullCore<Derived>::keyEntry(FacetId id, int level) {
  const auto slot = static_cast<std::size_t>(id);
  const HullFacet& facet = facets_[slot];
  if (offset_keyed_) return {facet.offset, id, ++key_version_[slot], 0};  // no virtual call (a finite plane)
  if (key_reads_outside_) derived().resolveFacet(id);
  level = std::min(level, key_levels_ - 1);
  double key = level == key_levels_ - 1 ? (*key_)(facet) : key_->bound(facet, level);
  if (std::isnan(key)) key = std::numeric_limits<double>::infinity();
  return {key, id, ++key_version_[slot], level};
}

template <class Derived>
void HullCore<Derived>::pushKey(FacetId id, int level) {
  heap_.push_back(keyEntry(id, level));
  std::push_heap(heap_.begin(), heap_.end(), [](const HeapEntry& a, const HeapEntry& b) { return a.key > b.key; });
}

template <class Derived>
FacetId HullCore<Derived>::heapTop() {
  const auto greater = [](const HeapEntry& a, const HeapEntry& b) { return a.key > b.key; };
  while (!heap_.empty()) {
    const HeapEntry& top = heap_.front();
    const auto slot = static_cast<std::size_t>(top.facet);
    if (facets_[slot].alive && key_version_[slot] == top.version) return top.facet;
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    heap_.pop_back();
  }
  return kNoFacet;
}

template <class Derived>
void HullCore<Derived>::setKey(const FacetKey& key) {
  const bool offset = dynamic_cast<const OffsetKey*>(&key) != nullptr;
  key_ = &key;
  if (offset && offset_keyed_) return;  // the queue is in offset order already (Q1 after containOrigin())
  key_levels_ = key.levels();
  key_reads_outside_ = key.readsOutsideSet();
  offset_keyed_ = offset;
  heap_.clear();
  deferred_.clear();  // every alive facet is queued below
  deferred_min_ = std::numeric_limits<double>::infinity();
  // a support bound belongs to the key that computed it
  for (std::size_t slot = 0; slot < slots_; ++slot) {
    facets_[slot].support_bound = std::numeric_limits<double>::infinity();
  }
  for (std::size_t slot = 0; slot < slots_; ++slot) {
    // keys may be costly (support queries): the time limit is checked every 256 facets
    if ((slot & 255) == 255 && pastDeadline()) return;
    const HullFacet& f = facets_[slot];
    if (!f.alive) continue;
    heap_.push_back(keyEntry(static_cast<FacetId>(slot), 0));
    if (offset && f.farthest_point != kUnresolvedPoint) {
      tightenOffsetBound(f);
    }
  }
  std::make_heap(heap_.begin(), heap_.end(), [](const HeapEntry& a, const HeapEntry& b) { return a.key > b.key; });
}

template <class Derived>
bool HullCore<Derived>::coplanarSeesApex(FacetId visible, FacetId kept, double kept_distance) const {
  // The new facet on the ridge of V = `visible` and N = `kept` has the normal
  // m = d_V n_N - d_N n_V (rotatePlane) and passes through the ridge and the apex; the vertex x
  // of N across the ridge then lies d_N |dist_V(x)| / |m| above it. Both d_N and |m| are tiny
  // when V and N are nearly coplanar and the apex is barely above both: the quotient can pass
  // the consistency tolerance although d_N is within eps (docs/design.md, "Nearly coplanar
  // neighbours").
  const HullFacet& vf = facets_[static_cast<std::size_t>(visible)];
  const HullFacet& nf = facets_[static_cast<std::size_t>(kept)];
  int back = -1;
  for (int j = 0; j < detail::kDim; ++j) {
    if (nf.neighbors[static_cast<std::size_t>(j)] == visible) back = j;
  }
  if (back < 0) return false;  // (addApex reports the broken adjacency)
  const Wrench& x = points_[static_cast<std::size_t>(nf.vertices[static_cast<std::size_t>(back)])];
  const double below_v = vf.offset - vf.normal.dot(x);  // >= 0 up to rounding: V is a hull facet
  const double d_v = visit_distance_[static_cast<std::size_t>(visible)];
  const double length = (d_v * nf.normal - kept_distance * vf.normal).norm();
  return kept_distance * std::abs(below_v) > eps_ * length;
}

template <class Derived>
PartialHullStatus HullCore<Derived>::addApex(FacetId start, std::int32_t apex) {
  retryable_ = false;
  const PartialHullStatus first = addApexWith(start, apex, eps_);
  if (first != PartialHullStatus::kNumericalFailure || !retryable_) return first;
  // The tolerance's decisions on nearly coplanar facets made a horizon that is not convex or not
  // closed. Undo the new facets (the visible ones are still there) and decide again with other
  // thresholds for the neighbours of visible facets: every one the apex is above at all (as exact
  // arithmetic would), then every one it is within eps of, then only those it is clearly above
  // (docs/design.md, "Nearly coplanar neighbours").
  std::string message = std::move(message_);
  PartialHullStatus again = first;
  for (const double threshold : {0.0, -eps_, 4.0 * eps_}) {
    for (std::size_t i = 0; i < new_facets_.size(); ++i) {
      const FacetId id = new_facets_[i];
      HullFacet& kf = facets_[static_cast<std::size_t>(horizon_[i].kept)];
      for (FacetId& n : kf.neighbors) {
        if (n == id) n = horizon_[i].visible;
      }
      freeFacet(id);
    }
    new_facets_.clear();
    status_ = PartialHullStatus::kOk;
    message_.clear();
    ++visibility_retries_;
    retryable_ = false;
    again = addApexWith(start, apex, threshold);
    if (again != PartialHullStatus::kNumericalFailure || !retryable_) break;
  }
  if (again == PartialHullStatus::kNumericalFailure) {
    message_ = message + "; again with other visibility thresholds: " + message_;
  }
  return again;
}

template <class Derived>
PartialHullStatus HullCore<Derived>::addApexWith(FacetId start, std::int32_t apex, double visible_above) {
  constexpr int kDim = detail::kDim;
  const Wrench& p = points_[static_cast<std::size_t>(apex)];

  // 1. Visible facets: search from `start` over facets that p sees by more than eps.
  if (epoch_ >= (std::uint32_t{1} << 30)) {
    std::fill(visit_mark_.begin(), visit_mark_.end(), 0U);
    epoch_ = 1;
  }
  ++epoch_;
  const std::uint32_t mark_visible = epoch_ * 2 + 1;
  const std::uint32_t mark_hidden = epoch_ * 2;
  visible_.clear();
  horizon_.clear();
  stack_.clear();
  visit_mark_[static_cast<std::size_t>(start)] = mark_visible;
  visit_distance_[static_cast<std::size_t>(start)] = distance(start, apex);
  if (!(visit_distance_[static_cast<std::size_t>(start)] > eps_)) {
    return fail(PartialHullStatus::kNumericalFailure, "the new point does not see the facet it was found for");
  }
  visible_.push_back(start);
  stack_.push_back(start);
  bool reclassified = false;  // a hidden facet became visible: its earlier horizon ridges go
  while (!stack_.empty()) {
    const FacetId v = stack_.back();
    stack_.pop_back();
    for (int k = 0; k < kDim; ++k) {
      const FacetId g = facets_[static_cast<std::size_t>(v)].neighbors[static_cast<std::size_t>(k)];
      std::uint32_t& mark = visit_mark_[static_cast<std::size_t>(g)];
      if (mark == mark_visible) continue;
      if (mark != mark_hidden) {
        const HullFacet& gf = facets_[static_cast<std::size_t>(g)];
        const double d = gf.normal.dot(p) - gf.offset;
        visit_distance_[static_cast<std::size_t>(g)] = d;
        if (d > visible_above) {
          mark = mark_visible;
          visible_.push_back(g);
          stack_.push_back(g);
          continue;
        }
        mark = mark_hidden;
      }
      // (every ridge of a hidden facet with a visible one: which visible facet decides)
      const double d = visit_distance_[static_cast<std::size_t>(g)];
      if (d > 0.0 && coplanarSeesApex(v, g, d)) {
        mark = mark_visible;
        visible_.push_back(g);
        stack_.push_back(g);
        reclassified = true;
        continue;
      }
      horizon_.push_back({v, k, g});
    }
  }
  if (reclassified) {
    std::erase_if(horizon_, [&](const Horizon& h) { return visit_mark_[static_cast<std::size_t>(h.kept)] == mark_visible; });
  }
  if (horizon_.empty()) {
    return fail(PartialHullStatus::kNumericalFailure, "every facet is visible from the new point");
  }
  if (alive_count_ + horizon_.size() > options_.max_facets) {
    return fail(PartialHullStatus::kFacetLimit, "reached max_facets = " + std::to_string(options_.max_facets));
  }
  if (options_.max_facets_built != 0 && facets_built_ + horizon_.size() > options_.max_facets_built) {
    return fail(PartialHullStatus::kFacetLimit,
                "more than " + std::to_string(options_.max_facets_built) + " facets built");
  }
  if (!derived().admitHorizon(horizon_.size())) return status_;
  if (pastDeadline()) return status_;

  // 2. New facets: each horizon ridge coned to the apex, which takes the slot of the vertex of
  // the visible facet that the ridge omits, so the kept facet is across that slot.
  new_facets_.clear();
  // no reallocation while references into the pool are held below (grows geometrically)
  reserveSlots(horizon_.size());
  // hash table of sub-ridges: 5 per new facet, load factor <= 1/2
  std::size_t table_size = 16;
  while (table_size < 10 * horizon_.size()) table_size *= 2;
  const int table_shift = 64 - std::countr_zero(table_size);
  // emptied by a new stamp (the table keeps the size of the largest horizon seen)
  if (sub_ridges_.size() < table_size || ridge_stamp_ + 1 >= (std::uint32_t{1} << 29)) {
    sub_ridges_.assign(std::max(table_size, sub_ridges_.size()), SubRidge{0, kNoFacet, 0});
    ridge_stamp_ = 0;
  }
  const std::uint32_t stamp = ++ridge_stamp_;
  const double queue_at_most = offset_bound_ + consistency_eps_;  // for offset_keyed_ (queueDeferred())
  std::size_t unmatched = 0;
  bool overmatched = false;
  const bool check_convexity = options_.check_convexity;
  auto concave = [this](double d) {
    retryable_ = true;
    std::ostringstream os;
    os << "concave ridge: a neighbour's vertex lies " << d << " above a new facet (tolerance " << consistency_eps_
       << ")";
    return fail(PartialHullStatus::kNumericalFailure, os.str());
  };
  for (const Horizon& h : horizon_) {
    const FacetId id = allocateFacet();
    HullFacet& nf = facets_[static_cast<std::size_t>(id)];
    const HullFacet& vf = facets_[static_cast<std::size_t>(h.visible)];
    nf.vertices = vf.vertices;
    nf.vertices[static_cast<std::size_t>(h.slot)] = apex;
    nf.neighbors[static_cast<std::size_t>(h.slot)] = h.kept;
    HullFacet& kf = facets_[static_cast<std::size_t>(h.kept)];
    // the kept facet's slot across the ridge (branch free: which slot it is is data)
    int back = -1;
    for (int j = kDim - 1; j >= 0; --j) back = kf.neighbors[static_cast<std::size_t>(j)] == h.visible ? j : back;
    if (back < 0) return fail(PartialHullStatus::kNumericalFailure, "adjacency is not symmetric");
    kf.neighbors[static_cast<std::size_t>(back)] = id;
    new_facets_.push_back(id);
    const std::size_t recomputations = plane_recomputations_;
    if (!rotatePlane(nf, vf, kf, visit_distance_[static_cast<std::size_t>(h.visible)],
                     visit_distance_[static_cast<std::size_t>(h.kept)])) {
      return fail(PartialHullStatus::kNumericalFailure,
                  "a new facet is degenerate (its vertices do not fit a plane to the tolerance)");
    }
    // a rotated plane was accepted only with the interior point below it by more than eps
    if (plane_recomputations_ != recomputations && !(nf.offset - nf.normal.dot(interior_) > eps_)) {
      return fail(PartialHullStatus::kNumericalFailure, "the interior point is not strictly below a new facet");
    }
    // Convexity across the horizon ridge: the kept facet's opposite vertex is not above the new
    // facet (the apex is not above the kept facet by construction).
    if (check_convexity) {
      const double d = distance(id, kf.vertices[static_cast<std::size_t>(back)]);
      if (d > consistency_eps_) return concave(d);
    }
    // A facet that will wait outside the queue, or that a key which reads no outside sets
    // queues, gets its outside set only when something reads it.
    if (offset_keyed_ ? nf.offset > queue_at_most : !key_reads_outside_) {
      derived().deferNewFacet(id, h.visible, h.kept);
    } else {
      derived().fillNewFacet(id, h.visible, h.kept);
    }

    // Adjacency among the new facets: the ridge of a new facet opposite a non-apex vertex is
    // the apex plus a 4-face (sub-ridge) of the horizon ridge, which must belong to exactly two
    // horizon ridges when the horizon is a closed ridge cycle. Keys: the ridge's 5 point
    // indices sorted once (a 9-comparator network on index * 8 + slot, branch free), each
    // sub-ridge omitting one of them.
    std::array<std::uint64_t, 5> ridge{};
    {
      // the 5 slots other than h.slot: slot r + (r >= h.slot), branch free
      for (int r = 0; r < 5; ++r) {
        const int m = r + static_cast<int>(r >= h.slot);
        ridge[static_cast<std::size_t>(r)] =
            (static_cast<std::uint64_t>(nf.vertices[static_cast<std::size_t>(m)]) << 3) | static_cast<std::uint64_t>(m);
      }
      const auto exchange = [&ridge](std::size_t a, std::size_t b) {
        // min and max by a mask: the comparison's outcome is data, never a branch
        const std::uint64_t x = ridge[a], y = ridge[b];
        const std::uint64_t swap = (x ^ y) & (std::uint64_t{0} - static_cast<std::uint64_t>(y < x));
        const std::uint64_t lo = x ^ swap, hi = y ^ swap;
        ridge[a] = lo;
        ridge[b] = hi;
      };
      exchange(0, 1);
      exchange(3, 4);
      exchange(2, 4);
      exchange(2, 3);
      exchange(1, 4);
      exchange(0, 3);
      exchange(0, 2);
      exchange(1, 3);
      exchange(1, 2);
    }
    std::array<std::uint64_t, 5> value{};
    for (std::size_t k = 0; k < 5; ++k) value[k] = ridge[k] >> 3;
    // keys[omit]: the 4 sorted indices without value[omit], 16 bits each
    const std::uint64_t low3 = (value[2] << 32) | (value[3] << 16) | value[4];  // without 0 and 1
    const std::array<std::uint64_t, 5> keys{
        (value[1] << 48) | low3,
        (value[0] << 48) | low3,
        (value[0] << 48) | (value[1] << 32) | (value[3] << 16) | value[4],
        (value[0] << 48) | (value[1] << 32) | (value[2] << 16) | value[4],
        (value[0] << 48) | (value[1] << 32) | (value[2] << 16) | value[3],
    };
    // Unrolled: with the probe loop inside, the loop's own branch was mispredicted (callgrind,
    // pqh on elephant: 8.6% fewer mispredictions and 2.2% fewer instructions unrolled).
#pragma GCC unroll 5
    for (std::size_t omit = 0; omit < 5; ++omit) {
      const std::uint64_t key = keys[omit];
      const auto m = static_cast<std::int32_t>(ridge[omit] & 7U);
      std::size_t at = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> table_shift);
      for (;;) {
        SubRidge& e = sub_ridges_[at];
        if ((e.tag >> 3) != stamp) {
          e = {key, id, (stamp << 3) | static_cast<std::uint32_t>(m)};
          ++unmatched;
          break;
        }
        if (e.key == key) {
          if (e.facet != kNoFacet) {
            const auto other_slot = static_cast<std::size_t>(e.tag & 7U);
            const FacetId other_id = e.facet;
            HullFacet& other = facets_[static_cast<std::size_t>(other_id)];
            other.neighbors[other_slot] = id;
            nf.neighbors[static_cast<std::size_t>(m)] = other_id;
            e.facet = kNoFacet;
            --unmatched;
            if (check_convexity) {
              const double d1 = distance(id, other.vertices[other_slot]);
              const double d2 = distance(other_id, nf.vertices[static_cast<std::size_t>(m)]);
              if (d1 > consistency_eps_) return concave(d1);
              if (d2 > consistency_eps_) return concave(d2);
            }
          } else {
            overmatched = true;
          }
          break;
        }
        at = (at + 1) & (table_size - 1);
      }
    }
  }
  if (unmatched != 0 || overmatched) {
    retryable_ = true;
    return fail(PartialHullStatus::kNumericalFailure, "the horizon is not a closed ridge cycle (inconsistent visibility)");
  }

  // 3. Delete the visible facets, then order the new ones.
  for (FacetId v : visible_) freeFacet(v);
  if (offset_keyed_) {
    for (FacetId id : new_facets_) {
      const HullFacet& f = facets_[static_cast<std::size_t>(id)];
      if (f.farthest_point == kUnresolvedPoint) {
        deferred_.push_back({id, f.serial});
        deferred_min_ = std::min(deferred_min_, f.offset);
      } else {
        tightenOffsetBound(f);
        pushKey(id);
      }
    }
  } else {
    for (FacetId id : new_facets_) pushKey(id);
  }
  return PartialHullStatus::kOk;
}

template <class Derived>
bool HullCore<Derived>::queueDeferred(double below) {
  if (!(below > deferred_min_)) return false;  // the common case: no scan
  bool queued = false;
  std::size_t kept = 0;
  deferred_min_ = std::numeric_limits<double>::infinity();
  for (const Deferred& d : deferred_) {
    const HullFacet& f = facets_[static_cast<std::size_t>(d.facet)];
    if (!f.alive || f.serial != d.serial) continue;
    if (f.offset < below) {
      pushKey(d.facet);
      queued = true;
    } else {
      deferred_[kept++] = d;
      deferred_min_ = std::min(deferred_min_, f.offset);
    }
  }
  deferred_.resize(kept);
  return queued;
}

template <class Derived>
MinimizeResult HullCore<Derived>::minimize(const FacetKey& key, double stop_above) {
  if (status_ == PartialHullStatus::kOk) setKey(key);
  return resume(stop_above);
}

template <class Derived>
MinimizeResult HullCore<Derived>::resume(double stop_above) {
  MinimizeResult result;
  if (status_ != PartialHullStatus::kOk) {
    result.status = status_;
    return result;
  }
  for (std::size_t round = 1;; ++round) {
    // key refinements and certifications between expansions: the time limit every 64 rounds
    if ((round & 63) == 0 && pastDeadline()) {
      result.status = status_;
      return result;
    }
    const FacetId top = heapTop();
    if (top == kNoFacet) {
      if (queueDeferred(std::numeric_limits<double>::infinity())) continue;
      result.status = fail(PartialHullStatus::kNumericalFailure, "the hull has no facets");
      return result;
    }
    result.facet = top;
    result.key = heap_.front().key;
    if (result.key > stop_above) {
      if (queueDeferred(result.key)) continue;  // a facet left out is below the queue's smallest
      return result;
    }
    if (heap_.front().level < key_levels_ - 1) {  // a bound: tighten it, re-queue
      ++key_refinements_;
      pushKey(top, heap_.front().level + 1);
      continue;
    }
    derived().resolveFacet(top);
    if (!facets_[static_cast<std::size_t>(top)].hasOutside()) {
      if (queueDeferred(result.key)) continue;
      bool final = false;
      if (!derived().finalizeTop(top, final)) {
        result.status = status_;
        return result;
      }
      if (final) {
        result.converged = true;
        return result;
      }
      pushKey(top);  // the key may depend on the outside set; the old entry becomes stale
      continue;
    }
    const PartialHullStatus s = derived().expand(top);
    if (s != PartialHullStatus::kOk) {
      result.status = s;
      return result;
    }
  }
}

template <class Derived>
MinimizeResult HullCore<Derived>::top() {
  MinimizeResult result;
  if (status_ != PartialHullStatus::kOk) {
    result.status = status_;
    return result;
  }
  result.facet = heapTop();
  if (queueDeferred(result.facet == kNoFacet ? std::numeric_limits<double>::infinity() : heap_.front().key)) {
    result.facet = heapTop();
  }
  if (result.facet == kNoFacet) {
    result.status = fail(PartialHullStatus::kNumericalFailure, "the hull has no facets");
    return result;
  }
  derived().resolveFacet(result.facet);  // callers read its outside set
  result.key = heap_.front().key;
  return result;
}

template <class Derived>
PartialHullStatus HullCore<Derived>::containOrigin(double tolerance) {
  if (key_ != &offset_key_) setKey(offset_key_);
  const MinimizeResult r = resume(tolerance);
  if (r.status != PartialHullStatus::kOk) return r.status;
  return r.converged ? PartialHullStatus::kOriginOutside : PartialHullStatus::kOk;
}

template <class Derived>
std::string HullCore<Derived>::validateHull(double slack) const {
  constexpr int kDim = detail::kDim;
  std::ostringstream os;
  const double tol = slack * eps_;
  std::size_t alive = 0;
  for (std::size_t slot = 0; slot < slots_; ++slot) {
    const HullFacet& f = facets_[slot];
    if (!f.alive) continue;
    ++alive;
    const auto id = static_cast<FacetId>(slot);
    if (std::abs(f.normal.norm() - 1.0) > 1e-12) {
      os << "facet " << id << ": normal not unit";
      return os.str();
    }
    if (!(f.offset - f.normal.dot(interior_) > 0.0)) {
      os << "facet " << id << ": interior point not below";
      return os.str();
    }
    for (int i = 0; i < kDim; ++i) {
      const double d = distance(id, f.vertices[static_cast<std::size_t>(i)]);
      if (std::abs(d) > tol) {
        os << "facet " << id << ": vertex " << i << " is " << d << " off the plane";
        return os.str();
      }
      const FacetId g = f.neighbors[static_cast<std::size_t>(i)];
      if (g < 0 || static_cast<std::size_t>(g) >= slots_ || !facets_[static_cast<std::size_t>(g)].alive) {
        os << "facet " << id << ": neighbour " << i << " is not an alive facet";
        return os.str();
      }
      const HullFacet& gf = facets_[static_cast<std::size_t>(g)];
      int back = -1, count = 0;
      for (int j = 0; j < kDim; ++j) {
        if (gf.neighbors[static_cast<std::size_t>(j)] == id) {
          back = j;
          ++count;
        }
      }
      if (count != 1) {
        os << "facet " << id << ": neighbour " << g << " lists it " << count << " times";
        return os.str();
      }
      // the shared ridge: f without vertex i equals g without vertex back
      std::array<std::int32_t, 5> a{}, b{};
      int na = 0, nb = 0;
      for (int j = 0; j < kDim; ++j) {
        if (j != i) a[static_cast<std::size_t>(na++)] = f.vertices[static_cast<std::size_t>(j)];
        if (j != back) b[static_cast<std::size_t>(nb++)] = gf.vertices[static_cast<std::size_t>(j)];
      }
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      if (a != b) {
        os << "facet " << id << ": ridge with neighbour " << g << " does not match";
        return os.str();
      }
    }
    std::string points = derived().validateFacetPoints(id, slack);
    if (!points.empty()) return points;
  }
  if (alive != alive_count_) {
    os << "alive count " << alive_count_ << " != " << alive;
    return os.str();
  }
  return {};
}

}  // namespace graspq
