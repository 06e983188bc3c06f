/// @file
/// @brief Full convex hulls of 6-D point sets by qhull (reentrant libqhull_r through libqhullcpp).
/// The only part of graspq that includes qhull headers is its .cpp.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "graspq/types.h"

namespace graspq {

/// Options of the qhull run, recorded in every result.
struct ConvexHullOptions {
  /// qhull options. "Qt": triangulated output, so facet counts are counts of simplicial facets
  /// comparable with the partial hull's. qhull adds its defaults for 5-D and up: "Qx" (exact
  /// pre-merges, which handles the coplanar cone edges of each contact) and "C-0".
  std::string qhull_options = "Qt";
  /// The input is declared rank deficient (flat) when the smallest singular value of the points
  /// about their mean (the affine rank) is at most this times the largest; qhull is not run.
  double rank_tolerance = 1e-10;
  /// Also return the indices of the hull's vertices (V(CH(P))).
  bool want_vertices = false;
  /// Stop qhull once it has created more facets than this (0: no limit): kFacetLimit.
  std::size_t max_facets = 0;
  /// Stop qhull once the steady clock is past this (max(): never): kTimeLimit.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

enum class ConvexHullStatus {
  kOk,
  kRankDeficient,  ///< the points span fewer than 6 dimensions
  kQhullError,     ///< qhull raised an error; message holds its text
  /// qhull was stopped: it created more than max_facets facets (no facets are returned). Both
  /// limits are checked each time qhull has created about 1,000 more facets, between two points
  /// added (qhull reports its progress then, option TFn), so qhull stops soon after either.
  kFacetLimit,
  kTimeLimit,  ///< qhull was stopped at the deadline (checked as for kFacetLimit)
};

/// The facets of a full hull: n_j . x <= o_j inside, |n_j| = 1.
struct ConvexHull {
  ConvexHullStatus status = ConvexHullStatus::kOk;
  std::string message;  ///< why, when status != kOk
  std::string options;  ///< the qhull options actually used
  int rank = 6;         ///< numerical rank of the input
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> normals;  ///< one row per facet
  Eigen::VectorXd offsets;                                            ///< o_j
  std::vector<int> vertices;  ///< point indices of the hull vertices, if asked for (sorted)
  std::size_t facetCount() const { return static_cast<std::size_t>(offsets.size()); }
};

/// The convex hull of `points` (N x 6). Never throws on numerical trouble: a flat input or a
/// QhullError becomes a status with qhull's message.
ConvexHull convexHull6(const Eigen::Ref<const WrenchPoints>& points,
                       const ConvexHullOptions& options = {});

/// The numerical affine rank of a point set (rows): singular values of the points about their mean
/// above relative_tolerance * the largest.
int numericalRank(const Eigen::Ref<const WrenchPoints>& points, double relative_tolerance);

}  // namespace graspq
