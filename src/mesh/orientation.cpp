// CGAL Polygon Mesh Processing stays inside this file (as the AABB tree stays in closest_point.cpp).
#include "graspq/mesh/orientation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace graspq {
namespace {

namespace pmp = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<CgalPoint>;
using Face = SurfaceMesh::Face_index;
using Polygon = std::vector<std::size_t>;

// Records which polygons orient_polygon_soup reversed. CGAL copies the visitor: state lives outside.
struct ReversalVisitor : pmp::Default_orientation_visitor {
  std::vector<char>* reversed = nullptr;
  void polygon_orientation_reversed(std::size_t polygon) { (*reversed)[polygon] ^= 1; }
};

// Disjoint sets with path halving.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void join(int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); }
};

std::uint64_t edgeKey(int u, int v) {
  const auto a = static_cast<std::uint32_t>(std::min(u, v)), b = static_cast<std::uint32_t>(std::max(u, v));
  return (std::uint64_t{a} << 32) | b;
}

// The triangle reversed (b and c swapped) when `reverse`.
Eigen::RowVector3i wound(const Triangles& triangles, Eigen::Index t, bool reverse) {
  Eigen::RowVector3i row = triangles.row(t);
  if (reverse) std::swap(row(1), row(2));
  return row;
}

// The area centroid g of computeMeshProperties (orientation-independent).
Eigen::Vector3d areaCentroid(const TriangleMesh& mesh, double& area) {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  area = 0.0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
                          c = mesh.vertices.row(mesh.triangles(t, 2));
    const double triangle_area = 0.5 * (b - a).cross(c - a).norm();
    area += triangle_area;
    weighted += triangle_area * (a + b + c) / 3.0;
  }
  return weighted / area;
}

// det(a-g, b-g, c-g) / 6 of triangle t wound as `row`.
double signedVolume(const TriangleMesh& mesh, const Eigen::RowVector3i& row, const Eigen::Vector3d& g) {
  const Eigen::Vector3d a = mesh.vertices.row(row(0)).transpose() - g, b = mesh.vertices.row(row(1)).transpose() - g,
                        c = mesh.vertices.row(row(2)).transpose() - g;
  return a.dot(b.cross(c)) / 6.0;
}

double triangleArea(const TriangleMesh& mesh, Eigen::Index t) {
  const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
                        c = mesh.vertices.row(mesh.triangles(t, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

// Whether face f of `sm` runs through the polygon's corners in the opposite cyclic order.
bool faceReversed(const SurfaceMesh& sm, Face f, const Polygon& polygon) {
  const auto h = sm.halfedge(f);
  const std::size_t first = sm.target(h);
  const std::size_t second = sm.target(sm.next(h));
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    if (polygon[k] == first) return polygon[(k + 1) % polygon.size()] != second;
  }
  return false;
}

// Edge uses as computeMeshProperties counts them (every triangle's three edges), the manifold
// edges whose two triangles run the same way, and the vertices whose corners, joined through
// manifold edges at the vertex, form more than one fan.
struct Topology {
  std::size_t boundary_edges = 0, nonmanifold_edges = 0, incompatible_edges = 0, nonmanifold_vertices = 0;
};

Topology analyse(const Triangles& result, Eigen::Index vertex_count) {
  Topology topology;
  const Eigen::Index triangles = result.rows();
  struct EdgeUse {
    int uses = 0;
    int direction = 0;            // sum of +1 (from the smaller index to the larger) and -1
    int first = -1, second = -1;  // the first two triangles
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(static_cast<std::size_t>(3 * triangles));
  for (Eigen::Index t = 0; t < triangles; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int u = result(t, k), v = result(t, (k + 1) % 3);
      EdgeUse& e = edges[edgeKey(u, v)];
      ++e.uses;
      e.direction += u < v ? 1 : -1;
      if (e.first < 0) {
        e.first = static_cast<int>(t);
      } else if (e.second < 0) {
        e.second = static_cast<int>(t);
      }
    }
  }
  DisjointSets corners(static_cast<std::size_t>(3 * triangles));
  auto corner = [&](int t, int vertex) {
    for (int k = 0; k < 3; ++k) {
      if (result(t, k) == vertex) return 3 * t + k;
    }
    return -1;
  };
  for (const auto& [key, e] : edges) {
    if (e.uses == 1) ++topology.boundary_edges;
    if (e.uses > 2) ++topology.nonmanifold_edges;
    if (e.uses != 2 || e.first == e.second) continue;
    if (e.direction != 0) ++topology.incompatible_edges;
    for (const int vertex : {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu)}) {
      corners.join(corner(e.first, vertex), corner(e.second, vertex));
    }
  }
  std::vector<int> fan(static_cast<std::size_t>(vertex_count), -1);
  std::vector<char> counted(fan.size(), 0);
  for (Eigen::Index t = 0; t < triangles; ++t) {
    const int a = result(t, 0), b = result(t, 1), c = result(t, 2);
    if (a == b || b == c || c == a) continue;
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(result(t, k));
      const int root = corners.find(static_cast<int>(3 * t + k));
      if (fan[v] < 0) {
        fan[v] = root;
      } else if (fan[v] != root && !counted[v]) {
        counted[v] = 1;
        ++topology.nonmanifold_vertices;
      }
    }
  }
  return topology;
}

std::string count(std::size_t n, const char* singular, const char* plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

}  // namespace

OrientedMesh orientMesh(const TriangleMesh& mesh, const OrientationOptions& options) {
  OrientedMesh out;
  OrientationReport& report = out.report;
  const Eigen::Index triangles = mesh.triangles.rows();
  report.triangles = static_cast<std::size_t>(triangles);

  // The soup CGAL orients: every triangle with three distinct corners (polygon i = triangle soup_triangle[i]).
  std::vector<CgalPoint> points;
  points.reserve(static_cast<std::size_t>(mesh.vertices.rows()));
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) points.emplace_back(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2));
  std::vector<Polygon> polygons;
  std::vector<Eigen::Index> soup_triangle;
  for (Eigen::Index t = 0; t < triangles; ++t) {
    const int a = mesh.triangles(t, 0), b = mesh.triangles(t, 1), c = mesh.triangles(t, 2);
    if (a == b || b == c || c == a) continue;  // no winding
    polygons.push_back({static_cast<std::size_t>(a), static_cast<std::size_t>(b), static_cast<std::size_t>(c)});
    soup_triangle.push_back(t);
  }
  const std::size_t soup_size = polygons.size();
  std::vector<char> reversed(soup_size, 0);  // polygon i reversed relative to the input

  // 1. Consistency across manifold edges (CGAL duplicates points where the surface is cut). A
  // consistently wound manifold soup is a polygon mesh already: CGAL would change nothing.
  const Topology input = analyse(mesh.triangles, mesh.vertices.rows());
  const bool clean = soup_size == static_cast<std::size_t>(triangles) && input.incompatible_edges == 0 &&
                     input.nonmanifold_edges == 0 && input.nonmanifold_vertices == 0;
  bool is_mesh = true;
  if (!clean) {
    ReversalVisitor visitor;
    visitor.reversed = &reversed;
    pmp::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(visitor));
    is_mesh = pmp::is_polygon_soup_a_polygon_mesh(polygons);
  }

  // 2. Outward, component by component, on the surface the oriented soup now is.
  SurfaceMesh sm;
  if (is_mesh) pmp::polygon_soup_to_polygon_mesh(points, polygons, sm);
  double area = 0.0;
  const Eigen::Vector3d g = areaCentroid(mesh, area);
  const double volume_scale = std::pow(area, 1.5);
  auto polygonVolume = [&](std::size_t i) {
    return signedVolume(mesh, wound(mesh.triangles, soup_triangle[i], reversed[i] != 0), g);
  };
  if (is_mesh && sm.number_of_faces() == soup_size && soup_size > 0) {
    auto component = sm.add_property_map<Face, std::size_t>("f:component", 0).first;
    report.components = pmp::connected_components(sm, component);
    std::vector<char> open(report.components, 0);
    for (auto h : sm.halfedges()) {
      if (sm.is_border(h)) open[component[sm.face(sm.opposite(h))]] = 1;
    }
    // Closed components together (nesting decides which way each shell faces).
    std::vector<std::size_t> closed_polygons;
    for (std::size_t i = 0; i < soup_size; ++i) {
      if (!open[component[Face(static_cast<SurfaceMesh::size_type>(i))]]) closed_polygons.push_back(i);
    }
    for (char o : open) report.closed_components += o ? 0 : 1;
    if (!closed_polygons.empty()) {
      std::vector<std::size_t> new_index(points.size(), SIZE_MAX);
      std::vector<CgalPoint> closed_points;
      std::vector<Polygon> closed_soup;
      for (std::size_t i : closed_polygons) {
        Polygon p = polygons[i];
        for (std::size_t& v : p) {
          if (new_index[v] == SIZE_MAX) {
            new_index[v] = closed_points.size();
            closed_points.push_back(points[v]);
          }
          v = new_index[v];
        }
        closed_soup.push_back(std::move(p));
      }
      SurfaceMesh closed;
      pmp::polygon_soup_to_polygon_mesh(closed_points, closed_soup, closed);
      pmp::orient_to_bound_a_volume(closed);
      for (std::size_t k = 0; k < closed_polygons.size(); ++k) {
        if (faceReversed(closed, Face(static_cast<SurfaceMesh::size_type>(k)), closed_soup[k])) {
          reversed[closed_polygons[k]] ^= 1;
        }
      }
    }
    // Open components: positive signed volume from g, or the winding of most triangles if ~0.
    std::vector<double> volume(report.components, 0.0), component_area(report.components, 0.0);
    std::vector<std::size_t> size(report.components, 0), against_input(report.components, 0);
    for (std::size_t i = 0; i < soup_size; ++i) {
      const std::size_t c = component[Face(static_cast<SurfaceMesh::size_type>(i))];
      if (!open[c]) continue;
      volume[c] += polygonVolume(i);
      component_area[c] += triangleArea(mesh, soup_triangle[i]);
      ++size[c];
      against_input[c] += reversed[i] ? 1 : 0;
    }
    std::vector<char> flip(report.components, 0);
    for (std::size_t c = 0; c < report.components; ++c) {
      if (!open[c]) continue;
      if (std::abs(volume[c]) > 1e-12 * std::pow(component_area[c], 1.5)) {
        flip[c] = volume[c] < 0.0;
      } else {
        flip[c] = 2 * against_input[c] > size[c];
      }
    }
    for (std::size_t i = 0; i < soup_size; ++i) {
      if (flip[component[Face(static_cast<SurfaceMesh::size_type>(i))]]) reversed[i] ^= 1;
    }
    if (options.check_self_intersections) {
      std::vector<Face> faces;
      for (Face f : sm.faces()) {
        if (!pmp::is_degenerate_triangle_face(f, sm)) faces.push_back(f);
      }
      report.self_intersecting = pmp::does_self_intersect<CGAL::Parallel_if_available_tag>(faces, sm);
      report.self_intersections_checked = true;
    }
  } else {
    // Not expected after orient_polygon_soup; then docs/design.md's rule for the whole mesh decides.
    report.components = soup_size > 0 ? 1 : 0;
    report.warnings.push_back("the oriented triangles do not form a polygon mesh: outward side taken from the signed volume only");
  }

  // 3. The consistent mesh nearest to the input: O, or O reversed when most triangles wind inward.
  std::size_t against = 0;
  for (char r : reversed) against += r ? 1 : 0;
  double total_volume = 0.0;
  for (std::size_t i = 0; i < soup_size; ++i) total_volume += polygonVolume(i);
  report.inward = 2 * against > soup_size && total_volume > 1e-9 * volume_scale;
  if (report.inward) {
    for (char& r : reversed) r ^= 1;
    against = soup_size - against;
  }
  report.reoriented_triangles = against;
  out.mesh.vertices = mesh.vertices;
  out.mesh.triangles = mesh.triangles;
  if (report.inward) out.mesh.triangles.col(1).swap(out.mesh.triangles.col(2));  // repeated-corner ones too
  for (std::size_t i = 0; i < soup_size; ++i) {
    out.mesh.triangles.row(soup_triangle[i]) = wound(mesh.triangles, soup_triangle[i], reversed[i] != 0);
  }

  const Topology topology = clean ? input : analyse(out.mesh.triangles, mesh.vertices.rows());
  report.boundary_edges = topology.boundary_edges;
  report.nonmanifold_edges = topology.nonmanifold_edges;
  report.nonmanifold_vertices = topology.nonmanifold_vertices;
  report.incompatible_edges = topology.incompatible_edges;
  report.closed = report.boundary_edges == 0 && report.nonmanifold_edges == 0;
  report.orientable = report.incompatible_edges == 0;

  // Warnings, most important first.
  const std::string of_triangles = " of " + std::to_string(report.triangles) + " triangles";
  if (report.reoriented_triangles > 0) {
    report.warnings.push_back(std::to_string(report.reoriented_triangles) + of_triangles +
                              (report.reoriented_triangles == 1 ? " was" : " were") +
                              " reoriented to agree with their neighbours (mixed winding)");
  }
  if (!report.orientable) {
    report.warnings.push_back("the surface is not orientable (a Moebius strip, for example): " +
                              count(report.incompatible_edges, "edge joins", "edges join") +
                              " triangles of opposite winding, and normals on one side of them point inward");
  }
  if (report.nonmanifold_edges > 0) {
    report.warnings.push_back(count(report.nonmanifold_edges, "non-manifold edge", "non-manifold edges") +
                              " (three or more triangles on an edge): the triangles around them are oriented separately");
  }
  if (report.nonmanifold_vertices > 0) {
    report.warnings.push_back(count(report.nonmanifold_vertices, "non-manifold vertex", "non-manifold vertices") +
                              " (the triangles around a vertex form more than one fan)");
  }
  if (report.components > report.closed_components) {
    report.warnings.push_back(count(report.components - report.closed_components, "open component", "open components") +
                              " (with boundary edges): outward taken as the side of positive signed volume from the "
                              "area centroid, a guess");
  }
  return out;
}

}  // namespace graspq
