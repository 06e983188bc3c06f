/// @file
/// @brief The object wrench space of an object under one friction model, with the structures the
/// methods build on it, each built on first use and then shared read-only (thread-safe).
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "graspq/hull/convex_hull.h"
#include "graspq/hull/support_index.h"
#include "graspq/hull/surface_support_index.h"
#include "graspq/wrench/enclosing_ellipsoid.h"
#include "graspq/types.h"

namespace graspq {

/// V(CH(OWS)), the vertices of the OWS points' convex hull, or why qhull could not compute it.
struct OwsHullVertices {
  /// kOk, or kQhullError / kRankDeficient with qhull's message: a numerical outcome, reported by
  /// the method that needs the vertices as its status.
  ConvexHullStatus status = ConvexHullStatus::kOk;
  std::string message;
  std::vector<int> indices;  ///< point indices, sorted
  WrenchPoints points;       ///< those points
  bool ok() const { return status == ConvexHullStatus::kOk; }
};

/// What building CH(OWS) would cost, estimated before trying (the paper's `hull` vertex set).
struct OwsHullEstimate {
  std::size_t points = 0;
  std::size_t facets = 0;   ///< estimated facets of CH(OWS)
  std::size_t bytes = 0;    ///< estimated peak memory of qhull
};

/// The OWS points (m*d rows, torques divided by the torque scale) and, built lazily:
/// - an index for exact support queries (method `support`): a SurfaceSupportIndex when the
///   points' vertex arms are known (every OWS graspq builds from a mesh), else a SupportIndex;
/// - its minimum-volume enclosing origin-centred ellipsoid (methods `ellipsoid-*`);
/// - V(CH(OWS)), the indices of the points that are vertices of their convex hull (method
///   `paper` with --ows-vertices hull), by qhull, refused beyond a memory budget.
class ObjectWrenchSpace {
 public:
  /// Any point set (no structure assumed).
  explicit ObjectWrenchSpace(WrenchPoints points) : points_(std::move(points)) {}
  /// The OWS of a mesh: `cone_edges` rows per vertex, with `arms` (one row per vertex: position
  /// minus centre of mass, over the torque scale) such that each point is (f, arm x f).
  ObjectWrenchSpace(WrenchPoints points, int cone_edges, Points3 arms)
      : points_(std::move(points)), cone_edges_(cone_edges), arms_(std::move(arms)) {}
  ObjectWrenchSpace(const ObjectWrenchSpace&) = delete;
  ObjectWrenchSpace& operator=(const ObjectWrenchSpace&) = delete;

  const WrenchPoints& points() const { return points_; }
  bool empty() const { return points_.rows() == 0; }

  /// The support index, built on first call (O(m d log m)).
  const SupportQueries& supportIndex() const;

  /// The minimum-volume origin-centred ellipsoid enclosing the OWS (Borst et al.), built on first
  /// call by Khachiyan/Wolfe-Atwood.
  const OriginEllipsoid& enclosingEllipsoid() const;

  /// qhull's memory for CH(OWS), estimated from measurements (docs/design.md section 2: 2.8
  /// million facets for 22,200 points of elephant.off, 4.4 million for 18,696 of mushroom.off, up
  /// to ~250 facets a point in 6-D) at ~600 bytes a facet (qhull's facet, its vertex and
  /// neighbour sets, ridges).
  static OwsHullEstimate estimateHull(std::size_t points);

  /// V(CH(OWS)), built on first call by qhull (a qhull failure is kept and returned as such).
  /// @throws InputError when estimateHull() exceeds `memory_budget_bytes`: the request is
  /// refused before qhull runs, and the message prints the estimate.
  const OwsHullVertices& hullVertices(std::size_t memory_budget_bytes) const;

 private:
  WrenchPoints points_;
  int cone_edges_ = 0;
  Points3 arms_;
  mutable std::once_flag index_once_;
  mutable std::unique_ptr<SupportQueries> index_;
  mutable std::once_flag ellipsoid_once_;
  mutable std::unique_ptr<OriginEllipsoid> ellipsoid_;
  mutable std::mutex hull_mutex_;
  mutable std::unique_ptr<OwsHullVertices> hull_vertices_;
};

}  // namespace graspq
