#include "graspq/mesh/orientation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>

#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

std::filesystem::path meshPath(const std::string& name) { return testing::sourceDir() / "data" / "meshes" / name; }

// A copy of `mesh` with each triangle reversed with probability `p` (seeded); `count` reversed.
TriangleMesh mixedWinding(const TriangleMesh& mesh, double p, std::uint64_t seed, std::size_t* count = nullptr) {
  std::mt19937_64 random(seed);
  std::bernoulli_distribution flip(p);
  TriangleMesh out = mesh;
  std::size_t n = 0;
  for (Eigen::Index t = 0; t < out.triangles.rows(); ++t) {
    if (flip(random)) {
      std::swap(out.triangles(t, 1), out.triangles(t, 2));
      ++n;
    }
  }
  if (count) *count = n;
  return out;
}

TriangleMesh reversed(TriangleMesh mesh) {
  mesh.triangles.col(1).swap(mesh.triangles.col(2));
  return mesh;
}

// Concatenation of two meshes (the second's indices shifted).
TriangleMesh joined(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh out;
  out.vertices.resize(a.vertices.rows() + b.vertices.rows(), 3);
  out.vertices << a.vertices, b.vertices;
  out.triangles.resize(a.triangles.rows() + b.triangles.rows(), 3);
  out.triangles << a.triangles, (b.triangles.array() + static_cast<int>(a.vertices.rows())).matrix();
  return out;
}

TriangleMesh fromLists(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles) {
  TriangleMesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (std::size_t v = 0; v < vertices.size(); ++v) mesh.vertices.row(static_cast<Eigen::Index>(v)) = vertices[v].transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    mesh.triangles.row(static_cast<Eigen::Index>(t)) << triangles[t][0], triangles[t][1], triangles[t][2];
  }
  return mesh;
}

// A Moebius strip: n quads around a circle of radius 1, the band of half-width 0.3 turning half a
// turn, the last quad joining the first with its sides swapped.
TriangleMesh moebiusStrip(int n) {
  std::vector<Eigen::Vector3d> vertices;
  for (int i = 0; i < n; ++i) {
    const double theta = 2.0 * std::numbers::pi * i / n;
    const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0.0);
    const Eigen::Vector3d across = std::cos(theta / 2) * radial + std::sin(theta / 2) * Eigen::Vector3d::UnitZ();
    vertices.push_back(radial + 0.3 * across);  // 2 i: top
    vertices.push_back(radial - 0.3 * across);  // 2 i + 1: bottom
  }
  std::vector<std::array<int, 3>> triangles;
  for (int i = 0; i < n; ++i) {
    const int top = 2 * i, bottom = 2 * i + 1;
    const bool last = i == n - 1;
    const int next_top = last ? 1 : 2 * i + 2, next_bottom = last ? 0 : 2 * i + 3;  // the half turn
    triangles.push_back({top, bottom, next_bottom});
    triangles.push_back({top, next_bottom, next_top});
  }
  return fromLists(vertices, triangles);
}

bool hasWarning(const OrientationReport& report, const std::string& text) {
  return std::any_of(report.warnings.begin(), report.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

// The properties every metric depends on agree (relative 1e-9), and the outward triangles are the same.
void expectSameProperties(const GraspedObject& repaired, const GraspedObject& original) {
  const MeshProperties& p = repaired.properties();
  const MeshProperties& q = original.properties();
  const double length = q.rho;
  EXPECT_EQ(p.closed, q.closed);
  EXPECT_NEAR(p.volume, q.volume, 1e-9 * std::max(q.volume, std::pow(length, 3)));
  EXPECT_NEAR(p.area, q.area, 1e-9 * q.area);
  EXPECT_LT((p.center_of_mass - q.center_of_mass).norm(), 1e-9 * length);
  EXPECT_NEAR(p.rho, q.rho, 1e-9 * length);
  EXPECT_TRUE(p.oriented_triangles == q.oriented_triangles) << "the same outward winding, triangle by triangle";
  ASSERT_EQ(p.normal_vertices, q.normal_vertices);
  EXPECT_LT((p.vertex_normals - q.vertex_normals).cwiseAbs().maxCoeff(), 1e-9);
}

// Q1 and Q_OWS of seeded grasps agree (1e-9), by the default method and by brute force: random
// grasps are drawn until `grasps` of them are force closure (the others are compared too). A
// surface that admits almost none (a shallow open patch) passes `require_closure = false`.
void expectSameMetrics(const GraspedObject& repaired, const GraspedObject& original, int grasps, std::uint64_t seed,
                       bool require_closure = true) {
  std::mt19937_64 random(seed);
  const FrictionModel model{0.5, 8};
  int closure = 0;
  const int attempts = require_closure ? 40 * grasps : 5 * grasps;
  for (int attempt = 0; attempt < attempts && closure < grasps; ++attempt) {
    const std::vector<Contact> contacts = testing::randomContacts(original.mesh(), 5, random);
    for (Method method : {Method::kSupport, Method::kBrute}) {
      EvaluationOptions options;
      options.method = method;
      options.friction = model;
      options.metrics = {.q1 = true, .qows = true};
      const GraspQuality a = repaired.evaluate(contacts, options);
      const GraspQuality b = original.evaluate(contacts, options);
      ASSERT_EQ(a.status, b.status) << toString(method) << " attempt " << attempt;
      EXPECT_EQ(a.force_closure, b.force_closure);
      EXPECT_NEAR(a.q1, b.q1, 1e-9 * std::max(1.0, b.q1)) << toString(method) << " attempt " << attempt;
      EXPECT_NEAR(a.qows, b.qows, 1e-9 * std::max(1.0, b.qows)) << toString(method) << " attempt " << attempt;
      if (method == Method::kBrute) closure += b.force_closure ? 1 : 0;
    }
  }
  if (require_closure) {
    EXPECT_EQ(closure, grasps) << "too few force-closure grasps: the comparison would be thin";
  }
}

// The example of the report that asked for this: a 60 x 40 x 30 mm box, every third triangle reversed.
TEST(Orientation, BoxWithEveryThirdTriangleReversed) {
  const TriangleMesh consistent = testing::box(30.0, 20.0, 15.0, 1);
  TriangleMesh mixed = consistent;
  for (Eigen::Index t = 0; t < mixed.triangles.rows(); t += 3) std::swap(mixed.triangles(t, 1), mixed.triangles(t, 2));
  const GraspedObject object(mixed);
  const MeshProperties& p = object.properties();
  EXPECT_NEAR(p.volume, 72000.0, 1e-9);
  EXPECT_LT(p.center_of_mass.norm(), 1e-12);
  EXPECT_NEAR(p.rho, std::sqrt(30.0 * 30.0 + 20.0 * 20.0 + 15.0 * 15.0), 1e-12);
  EXPECT_NEAR(p.rho, 39.05, 0.005);
  EXPECT_FALSE(p.orientation_flipped);
  const OrientationReport& o = object.orientation();
  EXPECT_EQ(o.reoriented_triangles, 4u);
  EXPECT_FALSE(o.inward);
  EXPECT_TRUE(o.closed);
  EXPECT_TRUE(o.orientable);
  EXPECT_EQ(o.components, 1u);
  EXPECT_EQ(o.closed_components, 1u);
  ASSERT_EQ(o.warnings.size(), 1u);
  EXPECT_EQ(o.warnings[0], "4 of 12 triangles were reoriented to agree with their neighbours (mixed winding)");
  // Every face normal outward.
  for (Eigen::Index t = 0; t < p.oriented_triangles.rows(); ++t) {
    const Eigen::Vector3d a = object.mesh().vertices.row(p.oriented_triangles(t, 0)),
                          b = object.mesh().vertices.row(p.oriented_triangles(t, 1)),
                          c = object.mesh().vertices.row(p.oriented_triangles(t, 2));
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0), 0.0) << "triangle " << t;
  }
  const GraspedObject reference(consistent);
  expectSameProperties(object, reference);
  expectSameMetrics(object, reference, 10, 11);
}

// Without the repair the same box gives a third of the volume: the test above can fail.
TEST(Orientation, MixedBoxIsWrongWithoutTheRepair) {
  TriangleMesh mixed = testing::box(30.0, 20.0, 15.0, 1);
  for (Eigen::Index t = 0; t < mixed.triangles.rows(); t += 3) std::swap(mixed.triangles(t, 1), mixed.triangles(t, 2));
  EXPECT_NEAR(computeMeshProperties(mixed).volume, 24000.0, 1e-9);
  EXPECT_NEAR(computeMeshProperties(orientMesh(mixed).mesh).volume, 72000.0, 1e-9);
}

TEST(Orientation, ConsistentMeshIsUntouched) {
  const TriangleMesh mesh = testing::ellipsoid(3, 1.0, 0.6, 0.4);
  const OrientedMesh oriented = orientMesh(mesh);
  EXPECT_TRUE(oriented.mesh.triangles == mesh.triangles);
  EXPECT_TRUE(oriented.mesh.vertices == mesh.vertices);
  EXPECT_EQ(oriented.report.reoriented_triangles, 0u);
  EXPECT_FALSE(oriented.report.inward);
  EXPECT_TRUE(oriented.report.warnings.empty());
  EXPECT_FALSE(oriented.report.self_intersections_checked) << "off by default";
  EXPECT_FALSE(orientMesh(mesh, {.check_self_intersections = true}).report.self_intersecting);
}

// A mesh wound inward throughout keeps today's behaviour: flipped as a whole, no warning.
TEST(Orientation, InwardMeshIsFlippedAsAWhole) {
  const TriangleMesh outward = testing::icosphere(2, 2.0);
  const GraspedObject inward(reversed(outward));
  EXPECT_TRUE(inward.orientation().inward);
  EXPECT_EQ(inward.orientation().reoriented_triangles, 0u);
  EXPECT_TRUE(inward.orientation().warnings.empty());
  EXPECT_TRUE(inward.properties().orientation_flipped);
  EXPECT_TRUE(inward.mesh().triangles == reversed(outward).triangles) << "mesh() keeps the file's winding";
  const GraspedObject reference(outward);
  EXPECT_FALSE(reference.properties().orientation_flipped);
  expectSameProperties(inward, reference);
}

// Mostly inward with a few outward triangles: those few are reoriented, then the whole is flipped.
TEST(Orientation, MostlyInwardMixedMesh) {
  const TriangleMesh outward = testing::icosphere(2, 1.0);
  std::size_t kept = 0;
  const TriangleMesh mixed = mixedWinding(outward, 0.8, 3, &kept);  // 80% reversed
  const GraspedObject object(mixed);
  EXPECT_TRUE(object.orientation().inward);
  EXPECT_TRUE(object.properties().orientation_flipped);
  EXPECT_EQ(object.orientation().reoriented_triangles, static_cast<std::size_t>(outward.triangles.rows()) - kept);
  expectSameProperties(object, GraspedObject(outward));
}

// Mixed-winding copies of real meshes: the same properties and metrics as the originals.
TEST(Orientation, MixedWindingCopiesOfRealMeshes) {
  std::uint64_t seed = 100;
  for (const char* name : {"elephant.off", "bunny.off", "knot1.off", "gearwheel.stl"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = loadMesh(meshPath(name)).mesh;
    const GraspedObject original(mesh);
    ASSERT_EQ(original.orientation().reoriented_triangles, 0u) << "the originals are consistently wound";
    ASSERT_TRUE(original.properties().closed);
    for (const double p : {0.1, 0.5, 0.9}) {
      SCOPED_TRACE(p);
      std::size_t count = 0;
      const TriangleMesh mixed = mixedWinding(mesh, p, ++seed, &count);
      const GraspedObject object(mixed);
      const OrientationReport& o = object.orientation();
      EXPECT_EQ(o.reoriented_triangles, o.inward ? mesh.triangles.rows() - static_cast<Eigen::Index>(count) : static_cast<Eigen::Index>(count));
      EXPECT_EQ(o.inward, 2 * count > static_cast<std::size_t>(mesh.triangles.rows()));
      EXPECT_EQ(o.warnings.size(), 1u);
      expectSameProperties(object, original);
      expectSameMetrics(object, original, 2, seed);
    }
  }
}

// Open meshes: oriented consistently, outward by the sign of the signed volume; said in a warning.
TEST(Orientation, OpenMeshes) {
  for (const char* name : {"mesh_with_border.off", "mushroom.off"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = loadMesh(meshPath(name)).mesh;
    const GraspedObject original(mesh);
    const OrientationReport& o = original.orientation();
    EXPECT_FALSE(o.closed);
    EXPECT_EQ(o.closed, original.properties().closed);
    EXPECT_EQ(o.boundary_edges, original.properties().boundary_edges);
    EXPECT_EQ(o.nonmanifold_edges, original.properties().nonmanifold_edges);
    EXPECT_GT(o.boundary_edges, 0u);
    EXPECT_LT(o.closed_components, o.components);
    EXPECT_TRUE(hasWarning(o, "open component"));
    EXPECT_TRUE(o.orientable);
    EXPECT_EQ(o.reoriented_triangles, 0u);
    const GraspedObject object(mixedWinding(mesh, 0.3, 7));
    EXPECT_GT(object.orientation().reoriented_triangles, 0u);
    expectSameProperties(object, original);
    expectSameMetrics(object, original, 3, 8, /*require_closure=*/std::string_view(name) == "mushroom.off");
  }
}

// An open box (no top) wound inward is flipped outward like a closed one: positive signed volume.
TEST(Orientation, OpenBoxFacesOutward) {
  const TriangleMesh open = testing::openBox();
  const GraspedObject object(mixedWinding(reversed(open), 0.2, 5));
  const TriangleMesh& m = object.mesh();
  const Triangles& f = object.properties().oriented_triangles;
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const Eigen::Vector3d a = m.vertices.row(f(t, 0)), b = m.vertices.row(f(t, 1)), c = m.vertices.row(f(t, 2));
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0), 0.0) << "triangle " << t;
  }
}

TEST(Orientation, MoebiusStripIsNotOrientable) {
  const TriangleMesh strip = moebiusStrip(24);
  const OrientedMesh oriented = orientMesh(mixedWinding(strip, 0.5, 9));
  const OrientationReport& o = oriented.report;
  EXPECT_FALSE(o.orientable);
  EXPECT_GE(o.incompatible_edges, 1u);
  EXPECT_FALSE(o.closed);
  EXPECT_EQ(o.boundary_edges, 48u);  // one boundary loop, twice around
  EXPECT_EQ(o.nonmanifold_edges, 0u);
  EXPECT_TRUE(hasWarning(o, "not orientable"));
  EXPECT_TRUE(hasWarning(o, std::to_string(o.incompatible_edges) + (o.incompatible_edges == 1 ? " edge joins" : " edges join")));
  // Everything else agrees: exactly incompatible_edges edges join triangles of the same direction.
  std::map<std::pair<int, int>, int> direction;
  for (Eigen::Index t = 0; t < oriented.mesh.triangles.rows(); ++t) {
    for (int k = 0; k < 3; ++k) ++direction[{oriented.mesh.triangles(t, k), oriented.mesh.triangles(t, (k + 1) % 3)}];
  }
  std::size_t same = 0;
  for (const auto& [edge, uses] : direction) same += uses > 1 ? 1 : 0;
  EXPECT_EQ(same, o.incompatible_edges);
  // An object can still be built and evaluated on it.
  const GraspedObject object(strip);
  EXPECT_FALSE(object.orientation().orientable);
  EXPECT_TRUE(object.properties().center_of_mass.allFinite());
}

// The cylinder band without the half turn is orientable: the strip test above can fail.
TEST(Orientation, BandIsOrientable) {
  TriangleMesh band = moebiusStrip(24);
  const int n = 24;
  band.triangles.row(2 * n - 2) << 2 * n - 2, 2 * n - 1, 1;
  band.triangles.row(2 * n - 1) << 2 * n - 2, 1, 0;
  // Untwist the vertices too so that the band is embedded (not needed for the topology).
  const OrientedMesh oriented = orientMesh(mixedWinding(band, 0.5, 10));
  EXPECT_TRUE(oriented.report.orientable);
  EXPECT_EQ(oriented.report.incompatible_edges, 0u);
}

TEST(Orientation, ThreeTrianglesOnAnEdge) {
  // Three pages of a book on the spine (0, 1), one wound the other way.
  const TriangleMesh book = fromLists({{0, 0, 0}, {0, 0, 1}, {1, 0, 0.5}, {-0.5, 0.8, 0.5}, {-0.5, -0.8, 0.5}},
                                      {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const OrientedMesh oriented = orientMesh(book);
  const OrientationReport& o = oriented.report;
  EXPECT_EQ(o.nonmanifold_edges, 1u);
  EXPECT_EQ(o.nonmanifold_vertices, 2u);  // the spine's ends
  EXPECT_EQ(o.boundary_edges, 6u);
  EXPECT_EQ(o.components, 3u);
  EXPECT_FALSE(o.closed);
  EXPECT_TRUE(hasWarning(o, "1 non-manifold edge "));
  EXPECT_TRUE(hasWarning(o, "2 non-manifold vertices"));
  EXPECT_EQ(computeMeshProperties(oriented.mesh).nonmanifold_edges, 1u);
}

// A fin on an edge of a box: the box still comes out outward, and the edge is reported.
TEST(Orientation, BoxWithAFin) {
  const TriangleMesh box = testing::box(1, 1, 1, 1);
  // The edge x = 1, y = 1 from z = -1 to z = 1, with a fin sticking out diagonally.
  int v0 = -1, v1 = -1;
  for (Eigen::Index v = 0; v < box.vertices.rows(); ++v) {
    if (box.vertices.row(v) == Eigen::RowVector3d(1, 1, -1)) v0 = static_cast<int>(v);
    if (box.vertices.row(v) == Eigen::RowVector3d(1, 1, 1)) v1 = static_cast<int>(v);
  }
  ASSERT_GE(v0, 0);
  ASSERT_GE(v1, 0);
  TriangleMesh fin = box;
  fin.vertices.conservativeResize(box.vertices.rows() + 1, 3);
  fin.vertices.row(box.vertices.rows()) << 2, 2, 0;
  fin.triangles.conservativeResize(box.triangles.rows() + 1, 3);
  fin.triangles.row(box.triangles.rows()) << v0, v1, static_cast<int>(box.vertices.rows());
  const GraspedObject object(mixedWinding(fin, 0.3, 12));
  const OrientationReport& o = object.orientation();
  EXPECT_EQ(o.nonmanifold_edges, 1u);
  EXPECT_EQ(o.nonmanifold_vertices, 2u);
  EXPECT_TRUE(hasWarning(o, "non-manifold edge"));
  for (Eigen::Index t = 0; t < box.triangles.rows(); ++t) {
    EXPECT_TRUE(object.properties().oriented_triangles.row(t) == box.triangles.row(t)) << "box triangle " << t;
  }
}

// Two tetrahedra touching at one vertex: closed, two closed components, one non-manifold vertex.
TEST(Orientation, TetrahedraTouchingAtAVertex) {
  const TriangleMesh mesh = fromLists({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
                                      {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                                       {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}});
  const GraspedObject object(mixedWinding(mesh, 0.5, 13));
  const OrientationReport& o = object.orientation();
  EXPECT_TRUE(o.closed);
  EXPECT_EQ(o.components, 2u);
  EXPECT_EQ(o.closed_components, 2u);
  EXPECT_EQ(o.nonmanifold_vertices, 1u);
  EXPECT_EQ(o.nonmanifold_edges, 0u);
  EXPECT_TRUE(hasWarning(o, "1 non-manifold vertex "));
  EXPECT_NEAR(object.properties().volume, 2.0 / 6.0, 1e-15);
}

// Two boxes apart, one wound inward: each outward (a whole-mesh sign cannot do this).
TEST(Orientation, ComponentsAreOrientedSeparately) {
  const TriangleMesh a = testing::transformed(testing::box(1, 1, 1, 1), Eigen::Matrix3d::Identity(), {-5, 0, 0});
  const TriangleMesh b = testing::transformed(testing::box(1, 2, 1, 1), Eigen::Matrix3d::Identity(), {5, 0, 0});
  const TriangleMesh mesh = joined(a, reversed(b));
  EXPECT_NEAR(computeMeshProperties(mesh).volume, 8.0, 1e-12) << "the whole-mesh rule alone: 16 - 8";
  const GraspedObject object(mesh);
  EXPECT_NEAR(object.properties().volume, 24.0, 1e-12);
  EXPECT_EQ(object.orientation().components, 2u);
  EXPECT_EQ(object.orientation().reoriented_triangles, 12u);
  EXPECT_FALSE(object.orientation().inward);
}

// A shell inside another bounds a hollow solid: the inner one faces inward (CGAL's nesting).
TEST(Orientation, NestedShellsBoundAHollowSolid) {
  const TriangleMesh outer = testing::box(2, 2, 2, 2), inner = testing::box(1, 1, 1, 1);
  const GraspedObject object(joined(outer, inner));  // both wound outward in the file: wrong for a shell
  EXPECT_NEAR(object.properties().volume, 64.0 - 8.0, 1e-12);
  EXPECT_EQ(object.orientation().reoriented_triangles, static_cast<std::size_t>(inner.triangles.rows()));
  EXPECT_EQ(object.orientation().closed_components, 2u);
  const GraspedObject right(joined(outer, reversed(inner)));
  EXPECT_EQ(right.orientation().reoriented_triangles, 0u);
  EXPECT_NEAR(right.properties().volume, 56.0, 1e-12);
}

TEST(Orientation, SelfIntersectionsAreReported) {
  const OrientationOptions check{.check_self_intersections = true};
  const TriangleMesh a = testing::box(1, 1, 1, 1);
  const TriangleMesh b = testing::transformed(a, Eigen::Matrix3d::Identity(), {0.5, 0.5, 0.5});
  const OrientedMesh overlapping = orientMesh(joined(a, b), check);
  EXPECT_TRUE(overlapping.report.self_intersections_checked);
  EXPECT_TRUE(overlapping.report.self_intersecting);
  const OrientedMesh apart = orientMesh(joined(a, testing::transformed(a, Eigen::Matrix3d::Identity(), {3, 0, 0})), check);
  EXPECT_TRUE(apart.report.self_intersections_checked);
  EXPECT_FALSE(apart.report.self_intersecting);
  // Mixed winding and a zero-area triangle change nothing (CGAL would report the latter).
  TriangleMesh degenerate = mixedWinding(joined(a, testing::transformed(a, Eigen::Matrix3d::Identity(), {3, 0, 0})), 0.4, 4);
  degenerate.vertices.conservativeResize(degenerate.vertices.rows() + 1, 3);
  degenerate.vertices.row(degenerate.vertices.rows() - 1) << 0.5 * (a.vertices.row(0) + a.vertices.row(1));
  degenerate.triangles.conservativeResize(degenerate.triangles.rows() + 1, 3);
  degenerate.triangles.row(degenerate.triangles.rows() - 1) << 0, 1, static_cast<int>(degenerate.vertices.rows() - 1);
  EXPECT_FALSE(orientMesh(degenerate, check).report.self_intersecting);
  const OrientedMesh unchecked = orientMesh(joined(a, b));
  EXPECT_FALSE(unchecked.report.self_intersections_checked);
  EXPECT_FALSE(unchecked.report.self_intersecting);
}

// Triangles with a repeated corner have no winding: kept as they are, and nothing breaks.
TEST(Orientation, RepeatedCornersAreLeftAlone) {
  TriangleMesh mesh = testing::box(1, 1, 1, 1);
  mesh.triangles.conservativeResize(mesh.triangles.rows() + 1, 3);
  mesh.triangles.row(mesh.triangles.rows() - 1) << 0, 0, 1;
  const OrientedMesh oriented = orientMesh(mesh);
  EXPECT_TRUE(oriented.mesh.triangles.row(mesh.triangles.rows() - 1) == Eigen::RowVector3i(0, 0, 1));
  EXPECT_EQ(oriented.report.reoriented_triangles, 0u);
}

// The report's topology is the one computeMeshProperties sees, on every mesh of data/meshes.
TEST(Orientation, ReportAgreesWithMeshProperties) {
  for (const auto& entry : std::filesystem::directory_iterator(testing::sourceDir() / "data" / "meshes")) {
    SCOPED_TRACE(entry.path().filename().string());
    const GraspedObject object(loadMesh(entry.path()).mesh);
    const OrientationReport& o = object.orientation();
    EXPECT_EQ(o.closed, object.properties().closed);
    EXPECT_EQ(o.boundary_edges, object.properties().boundary_edges);
    EXPECT_EQ(o.nonmanifold_edges, object.properties().nonmanifold_edges);
    EXPECT_EQ(o.triangles, static_cast<std::size_t>(object.mesh().triangles.rows()));
  }
}

}  // namespace
}  // namespace graspq
