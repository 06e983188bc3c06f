// The partial QuickHull over an implicit Minkowski sum (see include/graspq/hull/implicit_hull.h).
// The facet records, plane rules and checks are PartialHull's (src/hull/partial_hull.cpp); what
// differs is that a facet's farthest point comes from a support query, not from an outside set.
#include "graspq/hull/implicit_hull.h"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <sstream>
#include <utility>

namespace graspq {
namespace {

constexpr int kDim = 6;

bool greaterKey(const auto& a, const auto& b) { return a.key > b.key; }

}  // namespace

ImplicitHull::ImplicitHull(const PartialHullOptions& options) : options_(options) {}

PartialHullStatus ImplicitHull::fail(PartialHullStatus status, std::string message) {
  status_ = status;
  message_ = std::move(message);
  return status;
}

bool ImplicitHull::pastDeadline() {
  if (options_.deadline == std::chrono::steady_clock::time_point::max() ||
      std::chrono::steady_clock::now() <= options_.deadline) {
    return false;
  }
  if (status_ == PartialHullStatus::kOk) fail(PartialHullStatus::kTimeLimit, "past the time limit");
  return true;
}

double ImplicitHull::implicitPointCount() const {
  double count = 1.0;
  for (std::size_t g = 0; g + 1 < group_begin_.size(); ++g) {
    count *= static_cast<double>(group_begin_[g + 1] - group_begin_[g] + 1);
  }
  return count;
}

std::span<const int> ImplicitHull::choiceOf(std::int32_t index) const {
  const std::size_t n = groupCount();
  return {choices_.data() + static_cast<std::size_t>(index) * n, n};
}

double ImplicitHull::support(const Wrench& direction, std::vector<int>* choice) const {
  ++support_queries_;
  const std::size_t groups = groupCount();
  if (choice != nullptr) choice->assign(groups, 0);
  double h = 0.0;
  for (std::size_t g = 0; g < groups; ++g) {
    double best = 0.0;  // the zero wrench
    int pick = 0;
    for (std::size_t k = group_begin_[g]; k < group_begin_[g + 1]; ++k) {
      const double d = direction.dot(wrenches_[k]);
      if (d > best) {
        best = d;
        pick = static_cast<int>(k - group_begin_[g]) + 1;
      }
    }
    h += best;
    if (choice != nullptr) (*choice)[g] = pick;
  }
  return h;
}

Wrench ImplicitHull::pointOf(std::span<const int> choice) const {
  Wrench p = Wrench::Zero();
  for (std::size_t g = 0; g < choice.size(); ++g) {
    if (choice[g] > 0) p += wrenches_[group_begin_[g] + static_cast<std::size_t>(choice[g] - 1)];
  }
  return p;
}

std::int32_t ImplicitHull::vertexFor(const std::vector<int>& choice, bool& is_new) {
  std::string key(reinterpret_cast<const char*>(choice.data()), choice.size() * sizeof(int));
  const auto found = index_of_.find(key);
  if (found != index_of_.end()) {
    is_new = false;
    return found->second;
  }
  is_new = true;
  if (points_.size() >= kMaxVertices) return -1;
  const auto index = static_cast<std::int32_t>(points_.size());
  points_.push_back(pointOf(choice));
  choices_.insert(choices_.end(), choice.begin(), choice.end());
  index_of_.emplace(std::move(key), index);
  return index;
}

void ImplicitHull::findFarthest(HullFacet& facet) {
  support(facet.normal, &choice_scratch_);
  // The distance of the materialised point, so that it agrees with the visibility tests.
  const double d = facet.normal.dot(pointOf(choice_scratch_)) - facet.offset;
  if (d > eps_) {
    facet.farthest_point = 0;  // "has an outside point"; the point itself is found again on expansion
    facet.farthest_distance = d;
    facet.outside_count = 1;   // unknown beyond "at least one"
  } else {
    facet.farthest_point = -1;
    facet.farthest_distance = 0.0;
    facet.outside_count = 0;
  }
}

FacetId ImplicitHull::allocateFacet() {
  FacetId id;
  if (!free_slots_.empty()) {
    id = free_slots_.back();
    free_slots_.pop_back();
  } else {
    id = static_cast<FacetId>(facets_.size());
    facets_.emplace_back();
    key_version_.push_back(0);
    visit_mark_.push_back(0);
    visit_distance_.push_back(0.0);
  }
  HullFacet& f = facets_[static_cast<std::size_t>(id)];
  f.alive = true;
  f.serial = ++facets_built_;
  f.farthest_point = -1;
  f.farthest_distance = 0.0;
  f.outside_count = 0;
  f.neighbors.fill(kNoFacet);
  ++key_version_[static_cast<std::size_t>(id)];
  ++alive_count_;
  return id;
}

void ImplicitHull::freeFacet(FacetId id) {
  HullFacet& f = facets_[static_cast<std::size_t>(id)];
  f.alive = false;
  ++key_version_[static_cast<std::size_t>(id)];
  --alive_count_;
  free_slots_.push_back(id);
}

bool ImplicitHull::computePlane(HullFacet& facet) const {
  // PartialHull::computePlane: the null space of the 5 x 6 edge matrix by elimination with
  // complete pivoting.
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
  const double norm = n.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return false;
  n /= norm;
  std::array<double, 6> dots{};
  double offset = 0.0;
  for (int k = 0; k < kDim; ++k) {
    dots[static_cast<std::size_t>(k)] = n.dot(points_[static_cast<std::size_t>(facet.vertices[static_cast<std::size_t>(k)])]);
    offset += dots[static_cast<std::size_t>(k)];
  }
  offset /= 6.0;
  double residual = 0.0;
  for (double d : dots) residual = std::max(residual, std::abs(d - offset));
  if (!(residual <= eps_)) return false;
  if (n.dot(interior_) - offset > 0.0) {
    n = -n;
    offset = -offset;
  }
  facet.normal = n;
  facet.offset = offset;
  return true;
}

bool ImplicitHull::rotatePlane(HullFacet& facet, const HullFacet& visible, const HullFacet& kept,
                               double visible_distance, double kept_distance) {
  // PartialHull::rotatePlane: the plane of the visible facet rotated about the ridge onto the apex.
  Wrench n = visible_distance * kept.normal - kept_distance * visible.normal;
  const double norm = n.norm();
  if (norm > 0.0 && std::isfinite(norm)) {
    n /= norm;
    std::array<double, 6> dots{};
    double offset = 0.0;
    for (int k = 0; k < kDim; ++k) {
      dots[static_cast<std::size_t>(k)] = n.dot(points_[static_cast<std::size_t>(facet.vertices[static_cast<std::size_t>(k)])]);
      offset += dots[static_cast<std::size_t>(k)];
    }
    offset /= 6.0;
    double residual = 0.0;
    for (double d : dots) residual = std::max(residual, std::abs(d - offset));
    if (residual <= options_.plane_tolerance * scale_ && n.dot(interior_) < offset) {
      facet.normal = n;
      facet.offset = offset;
      return true;
    }
  }
  ++plane_recomputations_;
  return computePlane(facet);
}

ImplicitHull::HeapEntry ImplicitHull::keyEntry(FacetId id, int level) {
  const auto slot = static_cast<std::size_t>(id);
  const HullFacet& facet = facets_[slot];
  level = std::min(level, key_->levels() - 1);
  double key = level == key_->levels() - 1 ? (*key_)(facet) : key_->bound(facet, level);
  if (std::isnan(key)) key = std::numeric_limits<double>::infinity();
  return {key, id, ++key_version_[slot], level};
}

void ImplicitHull::pushKey(FacetId id, int level) {
  heap_.push_back(keyEntry(id, level));
  std::push_heap(heap_.begin(), heap_.end(), greaterKey<HeapEntry, HeapEntry>);
}

FacetId ImplicitHull::heapTop() {
  while (!heap_.empty()) {
    const HeapEntry& top = heap_.front();
    const auto slot = static_cast<std::size_t>(top.facet);
    if (facets_[slot].alive && key_version_[slot] == top.version) return top.facet;
    std::pop_heap(heap_.begin(), heap_.end(), greaterKey<HeapEntry, HeapEntry>);
    heap_.pop_back();
  }
  return kNoFacet;
}

void ImplicitHull::setKey(const FacetKey& key) {
  key_ = &key;
  heap_.clear();
  for (std::size_t slot = 0; slot < facets_.size(); ++slot) {
    if ((slot & 255) == 255 && pastDeadline()) return;
    if (facets_[slot].alive) heap_.push_back(keyEntry(static_cast<FacetId>(slot), 0));
  }
  std::make_heap(heap_.begin(), heap_.end(), greaterKey<HeapEntry, HeapEntry>);
}

PartialHullStatus ImplicitHull::reset(const Eigen::Ref<const WrenchPoints>& wrenches, std::span<const int> group_sizes) {
  if (!wrenches.allFinite()) throw InputError("ImplicitHull: a wrench coordinate is not finite");
  std::size_t total = 0;
  for (int m : group_sizes) {
    if (m <= 0) throw InputError("ImplicitHull: every group needs at least one wrench");
    total += static_cast<std::size_t>(m);
  }
  if (total != static_cast<std::size_t>(wrenches.rows())) {
    throw InputError("ImplicitHull: the group sizes add up to " + std::to_string(total) + ", not to the " +
                     std::to_string(wrenches.rows()) + " wrenches");
  }
  status_ = PartialHullStatus::kOk;
  message_.clear();
  wrenches_.resize(total);
  group_begin_.assign(1, 0);
  scale_ = 0.0;
  std::size_t row = 0;
  for (int m : group_sizes) {
    double largest = 0.0;
    for (int k = 0; k < m; ++k, ++row) {
      wrenches_[row] = wrenches.row(static_cast<Eigen::Index>(row)).transpose();
      largest = std::max(largest, wrenches_[row].norm());
    }
    scale_ += largest;
    group_begin_.push_back(row);
  }
  points_.clear();
  choices_.clear();
  index_of_.clear();
  facets_.clear();
  free_slots_.clear();
  heap_.clear();
  key_version_.clear();
  visit_mark_.clear();
  visit_distance_.clear();
  alive_count_ = 0;
  facets_built_ = 0;
  iterations_ = 0;
  plane_recomputations_ = 0;
  support_queries_ = 0;
  epoch_ = 1;
  key_ = &offset_key_;
  max_iterations_ = options_.max_iterations != 0 ? options_.max_iterations : kMaxVertices;
  eps_ = options_.distance_tolerance * scale_;
  consistency_eps_ = std::max(options_.consistency_tolerance, options_.distance_tolerance) * scale_;
  if (group_sizes.empty() || !(scale_ > 0.0)) {
    return fail(PartialHullStatus::kRankDeficient, group_sizes.empty() ? "no groups" : "every wrench is zero");
  }

  // Initial simplex by support queries: the first vertex is the support point of the first
  // coordinate direction; each next one is, over an orthonormal basis q of the orthogonal
  // complement of the affine span so far and both signs, the support point of +-q farthest from
  // that span. A point of the set at distance r from the span is at least r / sqrt(6) from it
  // along some +-q (r^2 = sum (q . x)^2 over the 6 - k basis vectors), so no such point found
  // beyond rank_tolerance * s means the set is flat to within sqrt(6) times that.
  std::array<std::int32_t, 7> simplex{};
  std::vector<int> choice;
  bool is_new = false;
  support(Wrench::Unit(0), &choice);
  simplex[0] = vertexFor(choice, is_new);
  const Wrench origin = points_[static_cast<std::size_t>(simplex[0])];
  Eigen::Matrix<double, 6, Eigen::Dynamic> basis(6, 0);
  const double rank_tolerance = options_.rank_tolerance * scale_;
  for (int k = 0; k < kDim; ++k) {
    Eigen::Matrix<double, 6, 6> q = Eigen::Matrix<double, 6, 6>::Identity();
    if (k > 0) q = Eigen::HouseholderQR<Eigen::Matrix<double, 6, Eigen::Dynamic>>(basis).householderQ();
    double best = -1.0;
    std::vector<int> best_choice;
    Wrench best_point = Wrench::Zero();
    for (int c = k; c < kDim; ++c) {
      for (const double sign : {1.0, -1.0}) {
        const Wrench u = sign * q.col(c);
        support(u, &choice);
        const Wrench p = pointOf(choice);
        Wrench r = p - origin;
        for (int j = 0; j < k; ++j) r -= basis.col(j).dot(r) * basis.col(j);
        const double length = r.norm();
        if (length > best) {
          best = length;
          best_choice = choice;
          best_point = r;
        }
      }
    }
    if (!(best > rank_tolerance)) {
      std::ostringstream os;
      os << "the implicit point set spans an affine subspace of dimension " << k
         << " (no support point farther than the rank tolerance " << rank_tolerance << " from it)";
      return fail(PartialHullStatus::kRankDeficient, os.str());
    }
    Wrench b = best_point / best;
    for (int j = 0; j < k; ++j) b -= basis.col(j).dot(b) * basis.col(j);
    b.normalize();
    basis.conservativeResize(6, k + 1);
    basis.col(k) = b;
    simplex[static_cast<std::size_t>(k + 1)] = vertexFor(best_choice, is_new);
    if (!is_new) return fail(PartialHullStatus::kNumericalFailure, "the initial simplex repeats a point");
  }
  interior_ = Wrench::Zero();
  for (std::int32_t s : simplex) interior_ += points_[static_cast<std::size_t>(s)];
  interior_ /= 7.0;
  std::array<FacetId, 7> ids{};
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
    if (!computePlane(f) || !(f.offset - f.normal.dot(interior_) > eps_)) {
      return fail(PartialHullStatus::kNumericalFailure, "the initial simplex is too flat for the distance tolerance");
    }
  }
  for (FacetId id : ids) findFarthest(facets_[static_cast<std::size_t>(id)]);
  setKey(offset_key_);
  return status_;
}

PartialHullStatus ImplicitHull::expand(FacetId start) {
  if (status_ != PartialHullStatus::kOk) return status_;
  if (iterations_ >= max_iterations_) {
    return fail(PartialHullStatus::kIterationLimit, "reached max_iterations = " + std::to_string(max_iterations_));
  }
  HullFacet& sf = facets_[static_cast<std::size_t>(start)];
  if (!sf.hasOutside()) return fail(PartialHullStatus::kNumericalFailure, "expand(): no point above the facet");
  if (pastDeadline()) return status_;
  support(sf.normal, &choice_scratch_);
  bool is_new = false;
  const std::int32_t apex = vertexFor(choice_scratch_, is_new);
  if (apex < 0) {
    return fail(PartialHullStatus::kPointLimit,
                "the hull would have more than " + std::to_string(kMaxVertices) + " vertices");
  }
  if (!is_new) {
    // A hull vertex slightly above the facet: rounding of nearly coplanar facets (PartialHull's
    // certify() rule); the facet is final.
    const double d = distance(start, apex);
    if (d > consistency_eps_) {
      std::ostringstream os;
      os << "hull vertex " << apex << " lies " << d << " above facet " << start
         << " (the hull is not convex to the consistency tolerance " << consistency_eps_ << ")";
      return fail(PartialHullStatus::kNumericalFailure, os.str());
    }
    sf.farthest_point = -1;
    sf.farthest_distance = 0.0;
    sf.outside_count = 0;
    pushKey(start);
    return PartialHullStatus::kOk;
  }
  ++iterations_;
  const Wrench p = points_[static_cast<std::size_t>(apex)];

  // 1. Visible facets: search from `start` over the facets p sees by more than eps.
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
    return fail(PartialHullStatus::kNumericalFailure, "the support point does not see its facet");
  }
  visible_.push_back(start);
  stack_.push_back(start);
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
        if (d > eps_) {
          mark = mark_visible;
          visible_.push_back(g);
          stack_.push_back(g);
          continue;
        }
        mark = mark_hidden;
      }
      horizon_.push_back({v, k, g});
    }
  }
  if (horizon_.empty()) return fail(PartialHullStatus::kNumericalFailure, "every facet is visible from the new point");
  if (alive_count_ + horizon_.size() > options_.max_facets) {
    return fail(PartialHullStatus::kFacetLimit, "reached max_facets = " + std::to_string(options_.max_facets));
  }
  if (options_.max_facets_built != 0 && facets_built_ + horizon_.size() > options_.max_facets_built) {
    return fail(PartialHullStatus::kFacetLimit,
                "more than " + std::to_string(options_.max_facets_built) + " facets built");
  }

  // 2. New facets: each horizon ridge coned to the apex (PartialHull::expand, step 2).
  new_facets_.clear();
  if (facets_.capacity() < facets_.size() + horizon_.size()) {
    facets_.reserve(std::max(2 * facets_.capacity(), facets_.size() + horizon_.size()));
  }
  std::size_t table_size = 16;
  while (table_size < 10 * horizon_.size()) table_size *= 2;
  const int table_shift = 64 - std::countr_zero(table_size);
  sub_ridges_.assign(table_size, SubRidge{~std::uint64_t{0}, kNoFacet, 0, 0});
  std::size_t unmatched = 0;
  bool overmatched = false;
  const bool check_convexity = options_.check_convexity;
  auto concave = [this](double d) {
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
    int back = -1;
    for (int j = 0; j < kDim; ++j) {
      if (kf.neighbors[static_cast<std::size_t>(j)] == h.visible) back = j;
    }
    if (back < 0) return fail(PartialHullStatus::kNumericalFailure, "adjacency is not symmetric");
    kf.neighbors[static_cast<std::size_t>(back)] = id;
    new_facets_.push_back(id);
    if (!rotatePlane(nf, vf, kf, visit_distance_[static_cast<std::size_t>(h.visible)],
                     visit_distance_[static_cast<std::size_t>(h.kept)])) {
      return fail(PartialHullStatus::kNumericalFailure,
                  "a new facet is degenerate (its vertices do not fit a plane to the tolerance)");
    }
    if (!(nf.offset - nf.normal.dot(interior_) > eps_)) {
      return fail(PartialHullStatus::kNumericalFailure, "the interior point is not strictly below a new facet");
    }
    if (check_convexity) {
      const double d = distance(id, kf.vertices[static_cast<std::size_t>(back)]);
      if (d > consistency_eps_) return concave(d);
    }
    findFarthest(nf);  // the exact support query replaces the outside set

    std::array<std::uint64_t, 5> ridge{};
    std::array<std::int32_t, 5> ridge_slot{};
    int r = 0;
    for (int m = 0; m < kDim; ++m) {
      if (m == h.slot) continue;
      const auto value = static_cast<std::uint64_t>(nf.vertices[static_cast<std::size_t>(m)]);
      int at = r++;
      while (at > 0 && ridge[static_cast<std::size_t>(at - 1)] > value) {
        ridge[static_cast<std::size_t>(at)] = ridge[static_cast<std::size_t>(at - 1)];
        ridge_slot[static_cast<std::size_t>(at)] = ridge_slot[static_cast<std::size_t>(at - 1)];
        --at;
      }
      ridge[static_cast<std::size_t>(at)] = value;
      ridge_slot[static_cast<std::size_t>(at)] = m;
    }
    for (int omit = 0; omit < 5; ++omit) {
      std::uint64_t key = 0;
      for (int j = 0; j < 5; ++j) {
        if (j != omit) key = (key << 16) | ridge[static_cast<std::size_t>(j)];
      }
      const std::int32_t m = ridge_slot[static_cast<std::size_t>(omit)];
      std::size_t at = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> table_shift);
      for (;;) {
        SubRidge& e = sub_ridges_[at];
        if (e.count == 0) {
          e = {key, id, m, 1};
          ++unmatched;
          break;
        }
        if (e.key == key) {
          if (e.count == 1) {
            HullFacet& other = facets_[static_cast<std::size_t>(e.facet)];
            other.neighbors[static_cast<std::size_t>(e.slot)] = id;
            nf.neighbors[static_cast<std::size_t>(m)] = e.facet;
            e.count = 2;
            --unmatched;
            if (check_convexity) {
              const double d1 = distance(id, other.vertices[static_cast<std::size_t>(e.slot)]);
              const double d2 = distance(e.facet, nf.vertices[static_cast<std::size_t>(m)]);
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
    return fail(PartialHullStatus::kNumericalFailure, "the horizon is not a closed ridge cycle (inconsistent visibility)");
  }
  for (FacetId v : visible_) freeFacet(v);
  for (FacetId id : new_facets_) pushKey(id);
  return PartialHullStatus::kOk;
}

MinimizeResult ImplicitHull::minimize(const FacetKey& key, double stop_above) {
  if (status_ == PartialHullStatus::kOk) setKey(key);
  return resume(stop_above);
}

MinimizeResult ImplicitHull::resume(double stop_above) {
  MinimizeResult result;
  if (status_ != PartialHullStatus::kOk) {
    result.status = status_;
    return result;
  }
  for (std::size_t round = 1;; ++round) {
    if ((round & 63) == 0 && pastDeadline()) {
      result.status = status_;
      return result;
    }
    const FacetId top = heapTop();
    if (top == kNoFacet) {
      result.status = fail(PartialHullStatus::kNumericalFailure, "the hull has no facets");
      return result;
    }
    result.facet = top;
    result.key = heap_.front().key;
    if (result.key > stop_above) return result;
    if (heap_.front().level < key_->levels() - 1) {
      pushKey(top, heap_.front().level + 1);
      continue;
    }
    // No point of the implicit set above the facet: its support query (made when the facet was
    // created, and its plane never changes) is the certificate.
    if (!facets_[static_cast<std::size_t>(top)].hasOutside()) {
      result.converged = true;
      return result;
    }
    const PartialHullStatus s = expand(top);
    if (s != PartialHullStatus::kOk) {
      result.status = s;
      return result;
    }
  }
}

MinimizeResult ImplicitHull::top() {
  MinimizeResult result;
  if (status_ != PartialHullStatus::kOk) {
    result.status = status_;
    return result;
  }
  result.facet = heapTop();
  if (result.facet == kNoFacet) {
    result.status = fail(PartialHullStatus::kNumericalFailure, "the hull has no facets");
    return result;
  }
  result.key = heap_.front().key;
  return result;
}

PartialHullStatus ImplicitHull::containOrigin(double tolerance) {
  if (key_ != &offset_key_) setKey(offset_key_);
  const MinimizeResult r = resume(tolerance);
  if (r.status != PartialHullStatus::kOk) return r.status;
  return r.converged ? PartialHullStatus::kOriginOutside : PartialHullStatus::kOk;
}

std::vector<FacetId> ImplicitHull::aliveFacets() const {
  std::vector<FacetId> ids;
  ids.reserve(alive_count_);
  for (std::size_t slot = 0; slot < facets_.size(); ++slot) {
    if (facets_[slot].alive) ids.push_back(static_cast<FacetId>(slot));
  }
  return ids;
}

std::string ImplicitHull::validate(double slack) const {
  std::ostringstream os;
  const double tol = slack * eps_;
  std::size_t alive = 0;
  for (std::size_t slot = 0; slot < facets_.size(); ++slot) {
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
      if (g < 0 || static_cast<std::size_t>(g) >= facets_.size() || !facets_[static_cast<std::size_t>(g)].alive) {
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
    const double above = support(f.normal) - f.offset;
    if (f.hasOutside() ? std::abs(above - f.farthest_distance) > tol : above > tol) {
      os << "facet " << id << ": the support is " << above << " above it, its record says "
         << f.farthest_distance;
      return os.str();
    }
  }
  if (alive != alive_count_) {
    os << "alive count " << alive_count_ << " != " << alive;
    return os.str();
  }
  return {};
}

}  // namespace graspq
