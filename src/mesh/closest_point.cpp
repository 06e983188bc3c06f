// The one file that includes CGAL (its AABB tree is header-only and slow to compile).
#include "graspq/mesh/closest_point.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace graspq {
namespace {

// Exact predicates (the ray-box and ray-triangle tests never miss a crossing through rounding),
// double-precision constructions (the closest point itself).
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = Kernel::Point_3;
using CgalTriangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<CgalTriangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

CgalPoint toCgal(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

bool isFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

struct SurfaceLocator::Tree {
  std::vector<CgalTriangle> triangles;   // the tree's primitives point into this: never resized after
  std::vector<int> mesh_triangle;        // index in the mesh of triangles[i]
  std::vector<Eigen::Vector3d> corners;  // 3 per triangle, oriented (outward normal by the right hand)
  std::vector<Eigen::Vector3d> normals;  // outward unit normal of triangles[i]
  AabbTree tree;

  std::size_t local(TriangleIterator id) const { return static_cast<std::size_t>(id - triangles.cbegin()); }
  SurfacePoint surfacePoint(std::size_t i, const Eigen::Vector3d& position) const {
    return {position, normals[i], mesh_triangle[i]};
  }
};

SurfaceLocator::SurfaceLocator(const TriangleMesh& mesh, const MeshProperties& properties) {
  auto tree = std::make_unique<Tree>();
  const Triangles& oriented = properties.oriented_triangles;
  tree->triangles.reserve(static_cast<std::size_t>(oriented.rows()));
  for (Eigen::Index t = 0; t < oriented.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(oriented(t, 0));
    const Eigen::Vector3d b = mesh.vertices.row(oriented(t, 1));
    const Eigen::Vector3d c = mesh.vertices.row(oriented(t, 2));
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    CgalTriangle triangle(toCgal(a), toCgal(b), toCgal(c));
    // Zero area in double (the MeshProperties rule), or exactly collinear corners whose rounded
    // cross product is not zero: CGAL cannot project onto either, and neither has a normal.
    if (cross.norm() == 0.0 || triangle.is_degenerate()) continue;
    tree->triangles.push_back(triangle);
    tree->mesh_triangle.push_back(static_cast<int>(t));
    tree->corners.insert(tree->corners.end(), {a, b, c});
    tree->normals.push_back(cross.normalized());
  }
  if (tree->triangles.empty()) throw InputError("surface locator: the mesh has no triangle of non-zero area");
  tree->tree.insert(tree->triangles.cbegin(), tree->triangles.cend());
  tree->tree.build();
  // Build the k-d tree of distance hints now: built lazily, it would be built by the first query,
  // which may run on any thread.
  tree->tree.accelerate_distance_queries();
  tree_ = std::move(tree);
}

SurfaceLocator::~SurfaceLocator() = default;

std::size_t SurfaceLocator::triangleCount() const { return tree_->triangles.size(); }

ClosestPoint SurfaceLocator::closest(const Eigen::Vector3d& query) const {
  if (!isFinite(query)) throw InputError("surface locator: the query point is not finite");
  const auto [point, id] = tree_->tree.closest_point_and_primitive(toCgal(query));
  const Eigen::Vector3d position(point.x(), point.y(), point.z());
  return {tree_->surfacePoint(tree_->local(id), position), (query - position).norm()};
}

std::vector<SurfacePoint> SurfaceLocator::trianglesNear(const Eigen::Vector3d& point, double radius) const {
  if (!isFinite(point)) throw InputError("surface locator: the query point is not finite");
  if (!(radius >= 0.0) || !std::isfinite(radius)) throw InputError("surface locator: the radius must be finite and >= 0");
  const CGAL::Bbox_3 box(point.x() - radius, point.y() - radius, point.z() - radius, point.x() + radius,
                         point.y() + radius, point.z() + radius);
  std::vector<TriangleIterator> near;
  tree_->tree.all_intersected_primitives(box, std::back_inserter(near));
  std::vector<SurfacePoint> out;
  const CgalPoint p = toCgal(point);
  for (TriangleIterator id : near) {
    const std::size_t i = tree_->local(id);
    if (CGAL::squared_distance(p, *id) > radius * radius) continue;
    const CgalPoint q = id->supporting_plane().projection(p);
    out.push_back(tree_->surfacePoint(i, Eigen::Vector3d(q.x(), q.y(), q.z())));
  }
  std::sort(out.begin(), out.end(), [](const SurfacePoint& a, const SurfacePoint& b) { return a.triangle < b.triangle; });
  return out;
}

std::vector<RayHit> SurfaceLocator::rayHits(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                            double min_distance) const {
  if (!isFinite(origin) || !isFinite(direction)) throw InputError("surface locator: the ray is not finite");
  const double length = direction.norm();
  if (!(length > 0.0)) throw InputError("surface locator: the ray direction is zero");
  const Eigen::Vector3d unit = direction / length;
  const Kernel::Ray_3 ray(toCgal(origin), Kernel::Vector_3(unit.x(), unit.y(), unit.z()));
  std::vector<TriangleIterator> crossed;
  tree_->tree.all_intersected_primitives(ray, std::back_inserter(crossed));
  std::vector<RayHit> hits;
  hits.reserve(crossed.size());
  for (TriangleIterator id : crossed) {
    const std::size_t i = tree_->local(id);
    const Eigen::Vector3d& a = tree_->corners[3 * i];
    const Eigen::Vector3d& normal = tree_->normals[i];
    // The ray meets the triangle's plane at t = n.(a - o) / n.u; a ray in the plane (n.u = 0 up
    // to rounding) only grazes the triangle and has no crossing point of its own.
    const double slope = normal.dot(unit);
    if (std::abs(slope) <= 1e-12) continue;
    const double t = normal.dot(a - origin) / slope;
    if (!(t > min_distance)) continue;
    hits.push_back({tree_->surfacePoint(i, origin + t * unit), t});
  }
  std::sort(hits.begin(), hits.end(), [](const RayHit& x, const RayHit& y) {
    return x.distance != y.distance ? x.distance < y.distance : x.point.triangle < y.point.triangle;
  });
  return hits;
}

}  // namespace graspq
