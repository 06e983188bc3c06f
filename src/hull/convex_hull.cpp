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

namespace {
/// The first `count` non-empty lines of qhull's report, joined with "; ".
std::string firstLines(const std::string& text, int count) {
  std::istringstream in(text);
  std::string line, out;
  while (count > 0 && std::getline(in, line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    out += (out.empty() ? "" : "; ") + line.substr(line.find_first_not_of(" \t"));
    --count;
  }
  return out;
}
}  // namespace

int numericalRank(const Eigen::Ref<const WrenchPoints>& points, double relative_tolerance) {
  if (points.rows() == 0) return 0;
  // Affine rank: the spread of the points about their mean (a set on a hyperplane that misses the
  // origin has full linear rank but is flat).
  const Eigen::MatrixXd centred = points.rowwise() - points.colwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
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
  hull.rank = numericalRank(points, options.rank_tolerance);
  if (hull.rank < 6) {  // also every set of fewer than 7 points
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
    // qhull writes its explanation to the error stream; what() holds only the code.
    const std::string detail = qhull_messages.str();
    hull.message = detail.empty() ? std::string(error.what()) : firstLines(detail, 3);
    hull.normals.resize(0, 6);
    hull.offsets.resize(0);
    hull.vertices.clear();
  }
  return hull;
}

}  // namespace graspq
