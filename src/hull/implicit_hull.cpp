// The partial QuickHull over an implicit Minkowski sum (see include/graspq/hull/implicit_hull.h).
// The facet records, plane rules, expansion and checks are the core PartialHull uses
// (src/hull/hull_core_impl.h); what differs is that a facet's farthest point comes from a support
// query, not from an outside set, and that the initial simplex is found by support queries.
#include "graspq/hull/implicit_hull.h"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <utility>

#include "hull_core_impl.h"

namespace graspq {
namespace {

using detail::kDim;

}  // namespace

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
  if (choice != nullptr) choice->resize(groups);
  double h = 0.0;
  for (std::size_t g = 0; g < groups; ++g) {
    // Branch free in the wrenches (which one wins is data, not a pattern a predictor learns); the
    // strict comparison keeps the ties with the zero wrench, then with the first wrench.
    const Wrench* row = rows_.data() + group_begin_[g] + g;  // row[0] is the zero wrench
    const int m = static_cast<int>(group_begin_[g + 1] - group_begin_[g]);
    double best = 0.0;
    int pick = 0;
    for (int k = 1; k <= m; ++k) {
      const double d = direction.dot(row[k]);
      const bool better = d > best;
      best = better ? d : best;
      pick = better ? k : pick;
    }
    h += best;
    if (choice != nullptr) (*choice)[g] = pick;
  }
  return h;
}

Wrench ImplicitHull::pointOf(std::span<const int> choice) const {
  // Without a branch on the choice: group g's row 0 in rows_ is the zero wrench. Adding it changes
  // no bit (p starts at +0 and a sum is -0 only if both terms are).
  Wrench p = Wrench::Zero();
  for (std::size_t g = 0; g < choice.size(); ++g) {
    p += rows_[group_begin_[g] + g + static_cast<std::size_t>(choice[g])];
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

void ImplicitHull::findFarthest(FacetId id) {
  HullFacet& facet = facets_[static_cast<std::size_t>(id)];
  support(facet.normal, &choice_scratch_);
  // The distance of the materialised point, so that it agrees with the visibility tests.
  const double d = facet.normal.dot(pointOf(choice_scratch_)) - facet.offset;
  if (d > eps_) {
    facet.farthest_point = 0;  // "has an outside point"; the point itself is found again on expansion
    facet.farthest_distance = d;
  } else {
    facet.farthest_point = -1;
    facet.farthest_distance = 0.0;
  }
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
  clearHull(false);
  rows_.clear();
  group_begin_.assign(1, 0);
  double scale = 0.0;
  std::size_t row = 0;
  for (int m : group_sizes) {
    double largest = 0.0;
    rows_.push_back(Wrench::Zero());
    for (int k = 0; k < m; ++k, ++row) {
      rows_.push_back(wrenches.row(static_cast<Eigen::Index>(row)).transpose());
      largest = std::max(largest, rows_.back().norm());
    }
    scale += largest;
    group_begin_.push_back(row);
  }
  points_.clear();
  choices_.clear();
  index_of_.clear();
  support_queries_ = 0;
  max_iterations_ = options_.max_iterations != 0 ? options_.max_iterations : kMaxVertices;
  setScale(scale);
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
  std::array<Wrench, 6> edge_basis;
  for (int k = 0; k < kDim; ++k) edge_basis[static_cast<std::size_t>(k)] = basis.col(k);
  if (!buildSimplex(simplex, edge_basis)) return status_;
  // buildSimplex() allocated the 7 facets in slots 0 to 6 of the emptied pool
  for (FacetId id = 0; id < 7; ++id) findFarthest(id);
  setKey(offset_key_);
  return status_;
}

PartialHullStatus ImplicitHull::expand(FacetId start) {
  if (status_ != PartialHullStatus::kOk) return status_;
  if (iterations_ >= max_iterations_) {
    return fail(PartialHullStatus::kIterationLimit, "reached max_iterations = " + std::to_string(max_iterations_));
  }
  resolveFacet(start);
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
    pushKey(start);
    return PartialHullStatus::kOk;
  }
  ++iterations_;
  return addApex(start, apex);
}

std::string ImplicitHull::validateFacetPoints(FacetId id, double slack) const {
  const HullFacet& f = facets_[static_cast<std::size_t>(id)];
  const double tol = slack * eps_;
  if (f.farthest_point == kUnresolvedPoint) return {};  // nothing recorded yet
  const double above = support(f.normal) - f.offset;
  if (f.hasOutside() ? std::abs(above - f.farthest_distance) > tol : above > tol) {
    std::ostringstream os;
    os << "facet " << id << ": the support is " << above << " above it, its record says " << f.farthest_distance;
    return os.str();
  }
  return {};
}

template class HullCore<ImplicitHull>;

}  // namespace graspq
