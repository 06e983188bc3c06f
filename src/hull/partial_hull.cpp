// The 6-D partial QuickHull engine (see include/graspq/hull/partial_hull.h for the math).
#include "graspq/hull/partial_hull.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <sstream>
#include <utility>

#include "graspq/names.h"
#include "hull_core_impl.h"

namespace graspq {
namespace {

using detail::kDim;

constexpr std::array<NamedValue<PartialHullStatus>, 8> kStatusNames{{
    {PartialHullStatus::kOk, "ok"},
    {PartialHullStatus::kRankDeficient, "rank deficient"},
    {PartialHullStatus::kOriginOutside, "origin outside"},
    {PartialHullStatus::kIterationLimit, "iteration limit"},
    {PartialHullStatus::kFacetLimit, "facet limit"},
    {PartialHullStatus::kNumericalFailure, "numerical failure"},
    {PartialHullStatus::kPointLimit, "point limit"},
    {PartialHullStatus::kTimeLimit, "time limit"},
}};

}  // namespace

std::string_view toString(PartialHullStatus status) { return nameOf<PartialHullStatus>(kStatusNames, status); }

void PartialHull::fillOutside(FacetId id, const std::uint64_t* candidates) {
  HullFacet& f = facets_[static_cast<std::size_t>(id)];
  std::uint64_t* bits = outsideBits(id);
  // Branch free in the points (whether a point is outside is data, not a pattern a predictor
  // learns): the farthest point starts at eps, so only an outside point can replace it.
  std::int32_t best = -1;
  double best_distance = eps_;
  for (std::size_t w = 0; w < words_; ++w) {
    std::uint64_t word = candidates[w];
    std::uint64_t out = 0;
    while (word != 0) {
      const int b = std::countr_zero(word);
      word &= word - 1;
      const auto i = static_cast<std::int32_t>(w * 64 + static_cast<std::size_t>(b));
      const double d = f.normal.dot(points_[static_cast<std::size_t>(i)]) - f.offset;
      out |= static_cast<std::uint64_t>(d > eps_) << b;
      const bool farther = d > best_distance;
      best = farther ? i : best;
      best_distance = farther ? d : best_distance;
    }
    bits[w] = out;
  }
  f.farthest_point = best;
  f.farthest_distance = best >= 0 ? best_distance : 0.0;
}

PartialHullStatus PartialHull::reset(const Eigen::Ref<const WrenchPoints>& points) {
  const auto n = static_cast<std::size_t>(points.rows());
  if (!points.allFinite()) throw InputError("PartialHull: a point coordinate is not finite");

  // Kept slots are sized for one outside-set width: for another, start the pool anew rather than
  // size every slot of an earlier, possibly much larger, hull to the new width.
  words_ = n <= kMaxPoints ? (n + 63) / 64 : 0;
  const bool new_width = words_ != slot_words_;
  clearHull(new_width);
  if (new_width) {
    outside_bits_.clear();
    slot_words_ = words_;
  }
  outside_repairs_ = 0;
  max_iterations_ = options_.max_iterations != 0 ? options_.max_iterations : n + 16;
  if (n > kMaxPoints) {
    points_.clear();
    return fail(PartialHullStatus::kPointLimit, std::to_string(n) + " points, the partial hull takes at most " +
                                                    std::to_string(kMaxPoints));
  }

  points_.resize(n);
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    points_[i] = points.row(static_cast<Eigen::Index>(i)).transpose();
    scale = std::max(scale, points_[i].norm());
  }
  setScale(scale);
  used_bits_.assign(words_, 0);
  candidate_bits_.assign(words_, 0);

  if (n < 7 || !(scale_ > 0.0)) {
    return fail(PartialHullStatus::kRankDeficient,
                n < 7 ? "fewer than 7 points" : "every point is at the origin");
  }

  // Initial simplex: greedy pivoted Gram-Schmidt (approximately the largest-volume simplex).
  // The first vertex is the point farthest from the centroid; each next vertex is the point
  // farthest from the affine span of those picked so far.
  Wrench centroid = Wrench::Zero();
  for (const Wrench& p : points_) centroid += p;
  centroid /= static_cast<double>(n);
  std::array<std::int32_t, 7> simplex{};
  {
    std::size_t first = 0;
    double best = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = (points_[i] - centroid).squaredNorm();
      if (d > best) {
        best = d;
        first = i;
      }
    }
    simplex[0] = static_cast<std::int32_t>(first);
  }
  // residuals of x_i - x_first against the orthonormal basis picked so far
  std::vector<Wrench>& residual = residual_scratch_;
  residual.resize(n);
  for (std::size_t i = 0; i < n; ++i) residual[i] = points_[i] - points_[static_cast<std::size_t>(simplex[0])];
  std::array<Wrench, 6> basis;
  const double rank_tolerance = options_.rank_tolerance * scale_;
  for (int k = 0; k < kDim; ++k) {
    std::size_t pick = 0;
    double best = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = residual[i].squaredNorm();
      if (d > best) {
        best = d;
        pick = i;
      }
    }
    const double length = std::sqrt(best);
    if (!(length > rank_tolerance)) {
      std::ostringstream os;
      os << "the points span an affine subspace of dimension " << k
         << " (distance of the farthest point from it " << length << " <= rank tolerance "
         << rank_tolerance << ")";
      return fail(PartialHullStatus::kRankDeficient, os.str());
    }
    Wrench q = residual[pick] / length;
    for (int j = 0; j < k; ++j) q -= basis[static_cast<std::size_t>(j)].dot(q) * basis[static_cast<std::size_t>(j)];  // re-orthogonalize
    q.normalize();
    basis[static_cast<std::size_t>(k)] = q;
    simplex[static_cast<std::size_t>(k + 1)] = static_cast<std::int32_t>(pick);
    if (k + 1 < kDim) {  // the last pick needs no residuals
      for (std::size_t i = 0; i < n; ++i) residual[i] -= residual[i].dot(q) * q;
    }
  }

  for (std::int32_t s : simplex) used_bits_[static_cast<std::size_t>(s) / 64] |= std::uint64_t{1} << (s % 64);
  if (!buildSimplex(simplex, basis)) return status_;
  for (std::size_t w = 0; w < words_; ++w) {
    std::uint64_t all = ~std::uint64_t{0};
    if (w + 1 == words_ && n % 64 != 0) all = (std::uint64_t{1} << (n % 64)) - 1;
    candidate_bits_[w] = all & ~used_bits_[w];
  }
  // buildSimplex() allocated the 7 facets in slots 0 to 6 of the emptied pool
  for (FacetId id = 0; id < 7; ++id) fillOutside(id, candidate_bits_.data());
  setKey(offset_key_);
  return status_;
}

bool PartialHull::certify(FacetId id, bool& found_outside) {
  found_outside = false;
  resolveFacet(id);
  HullFacet& f = facets_[static_cast<std::size_t>(id)];
  std::uint64_t* bits = outsideBits(id);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double d = f.normal.dot(points_[i]) - f.offset;
    if (!(d > eps_)) continue;
    const bool used = (used_bits_[i / 64] >> (i % 64)) & 1U;
    if (used && d <= consistency_eps_) continue;  // rounding of nearly coplanar facets
    if ((bits[i / 64] >> (i % 64)) & 1U) continue;  // already in the outside set
    if (used) {
      std::ostringstream os;
      os << "hull vertex " << i << " lies " << d << " above facet " << id
         << " (the hull is not convex to the consistency tolerance " << consistency_eps_ << ")";
      fail(PartialHullStatus::kNumericalFailure, os.str());
      return false;
    }
    bits[i / 64] |= std::uint64_t{1} << (i % 64);
    found_outside = true;
    if (d > f.farthest_distance || f.farthest_point < 0) {
      f.farthest_distance = d;
      f.farthest_point = static_cast<std::int32_t>(i);
    }
  }
  return true;
}

PartialHullStatus PartialHull::expand(FacetId start) {
  if (status_ != PartialHullStatus::kOk) return status_;
  if (iterations_ >= max_iterations_) {
    return fail(PartialHullStatus::kIterationLimit,
                "reached max_iterations = " + std::to_string(max_iterations_));
  }
  ++iterations_;
  resolveFacet(start);
  const std::int32_t apex = facets_[static_cast<std::size_t>(start)].farthest_point;
  if (apex < 0) return fail(PartialHullStatus::kNumericalFailure, "expand(): empty outside set");
  used_bits_[static_cast<std::size_t>(apex) / 64] |= std::uint64_t{1} << (apex % 64);
  return addApex(start, apex);
}

bool PartialHull::admitHorizon(std::size_t ridges) {
  if (free_slots_.size() < ridges && (slots_ + ridges - free_slots_.size()) * words_ * 8 > options_.max_outside_bytes) {
    fail(PartialHullStatus::kFacetLimit,
         "the outside sets would take more than " + std::to_string(options_.max_outside_bytes >> 20) + " MiB");
    return false;
  }
  return true;
}

void PartialHull::fillNewFacet(FacetId id, FacetId visible, FacetId kept) {
  // Outside set: conflict(R + p) is inside conflict(visible) + conflict(kept). A parent whose
  // set is not computed passes on its candidates, a superset of its set: scanning more points
  // finds the same set (or points within the tolerance that the parents' sets missed).
  const std::uint64_t* a = outsideBits(visible);
  const std::uint64_t* b = outsideBits(kept);
  for (std::size_t w = 0; w < words_; ++w) candidate_bits_[w] = (a[w] | b[w]) & ~used_bits_[w];
  fillOutside(id, candidate_bits_.data());
}

void PartialHull::deferNewFacet(FacetId id, FacetId visible, FacetId kept) {
  // the candidates of fillNewFacet(), kept in the facet's own bits instead of scanned
  const std::uint64_t* a = outsideBits(visible);
  const std::uint64_t* b = outsideBits(kept);
  std::uint64_t* bits = outsideBits(id);
  for (std::size_t w = 0; w < words_; ++w) bits[w] = (a[w] | b[w]) & ~used_bits_[w];
  HullFacet& f = facets_[static_cast<std::size_t>(id)];
  f.farthest_point = kUnresolvedPoint;
  f.farthest_distance = 0.0;
}

void PartialHull::resolveOutside(FacetId id) {
  // The kept candidates, without the points that became vertices since (an alive facet has none
  // of them above it: it would have been visible from them); the scan overwrites them in place,
  // each word after it is read.
  std::uint64_t* bits = outsideBits(id);
  for (std::size_t w = 0; w < words_; ++w) bits[w] &= ~used_bits_[w];
  fillOutside(id, bits);
}

bool PartialHull::finalizeTop(FacetId id, bool& final) {
  bool found = false;
  if (!certify(id, found)) return false;
  final = !found;
  if (found) ++outside_repairs_;
  return true;
}

PartialHullStatus PartialHull::growToCompletion() {
  for (std::size_t round = 0;; ++round) {
    if (round > max_iterations_) {
      return fail(PartialHullStatus::kIterationLimit, "growToCompletion(): certification does not settle");
    }
    if (key_ != &farthest_key_) setKey(farthest_key_);
    const MinimizeResult r = resume();
    if (r.status != PartialHullStatus::kOk) return r.status;
    // Every facet has an empty outside set; certify each against every point.
    bool repaired = false;
    for (std::size_t slot = 0; slot < slots_; ++slot) {
      if (!facets_[slot].alive) continue;
      bool found = false;
      if (!certify(static_cast<FacetId>(slot), found)) return status_;
      if (found) {
        ++outside_repairs_;
        pushKey(static_cast<FacetId>(slot));
        repaired = true;
      }
    }
    if (!repaired) return PartialHullStatus::kOk;
  }
}

std::vector<std::int32_t> PartialHull::vertexIndices() const {
  std::vector<std::int32_t> v;
  for (std::size_t slot = 0; slot < slots_; ++slot) {
    const HullFacet& f = facets_[slot];
    if (f.alive) v.insert(v.end(), f.vertices.begin(), f.vertices.end());
  }
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::string PartialHull::validateFacetPoints(FacetId id, double slack) const {
  std::ostringstream os;
  const double tol = slack * eps_;
  const HullFacet& f = facets_[static_cast<std::size_t>(id)];
  const std::uint64_t* bits = outsideBits(id);
  if (f.farthest_point == kUnresolvedPoint) {
    // the bits are candidates: every point above the facet that is not a vertex must be one
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const bool used = (used_bits_[i / 64] >> (i % 64)) & 1U;
      const bool candidate = (bits[i / 64] >> (i % 64)) & 1U;
      if (!used && !candidate && f.normal.dot(points_[i]) - f.offset > tol) {
        os << "facet " << id << " (outside set not computed): point " << i << " is above it but not a candidate";
        return os.str();
      }
    }
    return {};
  }
  std::int32_t count = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double d = f.normal.dot(points_[i]) - f.offset;
    const bool in_set = (bits[i / 64] >> (i % 64)) & 1U;
    if (in_set) {
      ++count;
      if (!(d > eps_)) {
        os << "facet " << id << ": point " << i << " in its outside set is not outside";
        return os.str();
      }
    } else if (!f.hasOutside() && d > tol) {
      // only facets reported final (empty outside set) promise that nothing is above them
      // beyond the slack; others may miss points within the tolerance effects
      os << "facet " << id << " has an empty outside set but point " << i << " is " << d << " above it";
      return os.str();
    }
  }
  if ((count > 0) != f.hasOutside()) {
    os << "facet " << id << ": " << count << " points in its outside set, but its farthest point is "
       << f.farthest_point;
    return os.str();
  }
  return {};
}

template class HullCore<PartialHull>;

}  // namespace graspq
