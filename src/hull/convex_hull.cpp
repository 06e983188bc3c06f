#include "graspq/hull/convex_hull.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullHyperplane.h>
#include <libqhullcpp/QhullPoint.h>
#include <libqhullcpp/QhullVertex.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <Eigen/SVD>
#include <algorithm>
#include <sstream>

namespace graspq {

int numericalRank(const Eigen::Ref<const WrenchPoints>& points, double relative_tolerance) {
  if (points.rows() == 0) return 0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(points);
  const Eigen::VectorXd& sigma = svd.singularValues();
  if (sigma(0) == 0.0) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma(i) > relative_tolerance * sigma(0)) ++rank;
  }
  return rank;
}

ConvexHull convexHull6(const Eigen::Ref<const WrenchPoints>& points, const ConvexHullOptions& options) {
  ConvexHull hull;
  hull.options = options.qhull_options;
  hull.rank = points.rows() < 7 ? std::min<int>(numericalRank(points, options.rank_tolerance), static_cast<int>(points.rows()))
                                : numericalRank(points, options.rank_tolerance);
  if (points.rows() < 7 || hull.rank < 6) {
    hull.status = ConvexHullStatus::kRankDeficient;
    hull.message = "points span " + std::to_string(hull.rank) + " of 6 dimensions";
    return hull;
  }
  // qhull reads the coordinates in place; a contiguous row-major copy is made only if needed.
  const WrenchPoints contiguous = points;
  std::ostringstream qhull_messages;
  try {
    orgQhull::Qhull qhull;
    qhull.setOutputStream(&qhull_messages);
    qhull.setErrorStream(&qhull_messages);
    qhull.runQhull("graspq", 6, static_cast<int>(contiguous.rows()), contiguous.data(), options.qhull_options.c_str());
    const orgQhull::QhullFacetList facets = qhull.facetList();
    hull.normals.resize(static_cast<Eigen::Index>(facets.count()), 6);
    hull.offsets.resize(static_cast<Eigen::Index>(facets.count()));
    Eigen::Index row = 0;
    for (const orgQhull::QhullFacet& facet : facets) {
      const orgQhull::QhullHyperplane plane = facet.hyperplane();
      const double* normal = plane.coordinates();
      for (int k = 0; k < 6; ++k) hull.normals(row, k) = normal[k];
      hull.offsets(row) = -plane.offset();  // qhull: n . x + offset <= 0 inside
      ++row;
    }
    if (options.want_vertices) {
      for (const orgQhull::QhullVertex& vertex : qhull.vertexList()) hull.vertices.push_back(vertex.point().id());
      std::sort(hull.vertices.begin(), hull.vertices.end());
    }
  } catch (const orgQhull::QhullError& error) {
    hull.status = ConvexHullStatus::kQhullError;
    hull.message = error.what();
    hull.normals.resize(0, 6);
    hull.offsets.resize(0);
    hull.vertices.clear();
  }
  return hull;
}

}  // namespace graspq
