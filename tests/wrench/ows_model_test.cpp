// The OWS models: names, the face model's points, its exactness under the support index, its
// invariance under subdivision of flat faces, and an independent implementation of its definition.
#include "graspq/wrench/ows_model.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "graspq/grasp/grasped_object.h"
#include "graspq/hull/convex_hull.h"
#include "graspq/hull/surface_support_index.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/metrics/ows_support.h"
#include "graspq/metrics/support_method.h"
#include "graspq/wrench/wrench_space.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

std::filesystem::path meshPath(const std::string& name) { return testing::sourceDir() / "data" / "meshes" / name; }

// A box [-a,a] x [-b,b] x [-c,c], each face split into n x n squares, each square cut along a
// diagonal chosen at random (seeded): the same surface as testing::box, triangulated otherwise.
TriangleMesh boxWithRandomDiagonals(double a, double b, double c, int n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  return testing::box(a, b, c, n, &random);
}

struct Evaluated {
  GraspQuality brute;
  GraspQuality support;
};

// Q1 and Q_OWS of `contacts` on `object` with the OWS of `ows_model`, by brute force over the
// points and by the support method with a SurfaceSupportIndex over the same points.
Evaluated evaluateModel(const GraspedObject& object, const std::vector<Contact>& contacts, const FrictionModel& model,
                        OwsModel ows_model, bool with_brute = true) {
  const double s = object.properties().rho;
  const WrenchPoints ows = objectWrenchPoints(object.mesh(), object.properties(), model, s, ows_model);
  const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s, ows_model);
  const WrenchPoints gws = graspWrenchPoints(contacts, object.properties().center_of_mass, model, s);
  const MetricSelection both{.q1 = true, .qows = true};
  Evaluated result;
  if (with_brute) result.brute = bruteForceQuality(gws, ows, both);
  const SurfaceSupportIndex index(ows, model.cone_edges, arms);
  const IndexedPointSupport support(index);
  result.support = supportMethodQuality(gws, &support, both);
  return result;
}

// The face model from its definition, written out without the library's enumeration: for every
// triangle of non-zero area (outward), its three corners, each with the d cone edges of the
// triangle's unit normal, no merging. Then Q_OWS = min over GWS facets j of o_j / max_v v . n_j.
double qowsFromDefinition(const GraspedObject& object, const std::vector<Contact>& contacts, const FrictionModel& model) {
  const TriangleMesh& mesh = object.mesh();
  const MeshProperties& p = object.properties();
  const double s = p.rho;
  std::vector<Wrench> points;
  for (Eigen::Index t = 0; t < p.oriented_triangles.rows(); ++t) {
    const Eigen::Vector3d corners[3] = {mesh.vertices.row(p.oriented_triangles(t, 0)), mesh.vertices.row(p.oriented_triangles(t, 1)),
                                        mesh.vertices.row(p.oriented_triangles(t, 2))};
    const Eigen::Vector3d normal = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
    if (normal.norm() == 0.0) continue;
    const Points3 edges = frictionConeEdges(normal.normalized(), model);
    for (const Eigen::Vector3d& x : corners) {
      for (Eigen::Index j = 0; j < edges.rows(); ++j) {
        const Eigen::Vector3d f = edges.row(j).transpose();
        Wrench w;
        w << f, (x - p.center_of_mass).cross(f) / s;
        points.push_back(w);
      }
    }
  }
  const WrenchPoints gws = graspWrenchPoints(contacts, p.center_of_mass, model, s);
  const ConvexHull hull = convexHull6(gws);
  if (hull.status != ConvexHullStatus::kOk || hull.offsets.minCoeff() <= 1e-10) return 0.0;  // not force closure
  double q = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < hull.normals.rows(); ++j) {
    const Wrench n = hull.normals.row(j).transpose();
    double h = -std::numeric_limits<double>::infinity();
    for (const Wrench& v : points) h = std::max(h, v.dot(n));
    if (h > 0.0) q = std::min(q, hull.offsets(j) / h);
  }
  return q;
}

TEST(OwsModel, Names) {
  EXPECT_EQ(toString(OwsModel::kVertex), "vertex");
  EXPECT_EQ(toString(OwsModel::kFace), "face");
  for (const NamedValue<OwsModel>& row : owsModelNames()) EXPECT_EQ(parseOwsModel(row.name), row.value);
  try {
    parseOwsModel("faces");
    FAIL() << "an unknown name must throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown OWS model 'faces' (available: vertex, face)");
  }
}

// The vertex model is docs/design.md's OWS, unchanged: the default, and the vertex normals' cones.
TEST(OwsModel, VertexModelIsTheDefault) {
  const GraspedObject object(testing::ellipsoid(2, 1.0, 0.6, 0.4));
  const MeshProperties& p = object.properties();
  const FrictionModel model{0.4, 6};
  const WrenchPoints points = objectWrenchPoints(object.mesh(), p, model, 2.0);
  EXPECT_TRUE(points == objectWrenchPoints(object.mesh(), p, model, 2.0, OwsModel::kVertex));
  ASSERT_EQ(points.rows(), static_cast<Eigen::Index>(p.normal_vertices.size()) * 6);
  for (std::size_t k = 0; k < p.normal_vertices.size(); ++k) {
    const int v = p.normal_vertices[k];
    const Points3 edges = frictionConeEdges(p.vertex_normals.row(v).transpose(), model);
    for (int j = 0; j < 6; ++j) {
      const Wrench expected = wrenchOf(edges.row(j).transpose(), object.mesh().vertices.row(v).transpose(), p.center_of_mass, 2.0);
      EXPECT_LT((points.row(static_cast<Eigen::Index>(k) * 6 + j).transpose() - expected).norm(), 1e-15);
    }
  }
  EXPECT_TRUE(objectWrenchArms(object.mesh(), p, 2.0) == objectWrenchArms(object.mesh(), p, 2.0, OwsModel::kVertex));
}

// A box of 12 triangles: 36 corners, of which coplanar neighbours share 2 per face: 24 groups,
// the 8 corners each with the 3 normals of its faces.
TEST(OwsModel, FaceSamplesOfABox) {
  const GraspedObject object(testing::box(3.0, 2.0, 1.0, 1));
  const OwsSamples samples = objectWrenchSamples(object.mesh(), object.properties(), OwsModel::kFace);
  ASSERT_EQ(samples.vertices.size(), 24u);
  std::set<std::pair<int, std::array<double, 3>>> groups;
  for (std::size_t k = 0; k < samples.vertices.size(); ++k) {
    const Eigen::Vector3d n = samples.normals.row(static_cast<Eigen::Index>(k)).transpose();
    const Eigen::Vector3d x = object.mesh().vertices.row(samples.vertices[k]).transpose();
    // Axis-aligned outward unit normal of a face through x.
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_EQ(n.cwiseAbs().maxCoeff(), 1.0);
    EXPECT_GT(n.dot(x), 0.0);
    groups.insert({samples.vertices[k], {n.x(), n.y(), n.z()}});
  }
  EXPECT_EQ(groups.size(), 24u) << "no group twice";
  const FrictionModel model{0.5, 8};
  EXPECT_EQ(objectWrenchPoints(object.mesh(), object.properties(), model, 1.0, OwsModel::kFace).rows(), 24 * 8);
  EXPECT_EQ(objectWrenchArms(object.mesh(), object.properties(), 1.0, OwsModel::kFace).rows(), 24);
  // The vertex model: 8 corners with their area-weighted normals.
  EXPECT_EQ(objectWrenchSamples(object.mesh(), object.properties(), OwsModel::kVertex).vertices.size(), 8u);
}

// Zero-area triangles have no normal and add nothing; a tilted flat face subdivided merges its
// groups up to rounding of the normals.
TEST(OwsModel, FaceSamplesSkipZeroAreaTriangles) {
  TriangleMesh mesh = testing::box(1.0, 1.0, 1.0, 1);
  const GraspedObject plain(mesh);
  mesh.triangles.conservativeResize(mesh.triangles.rows() + 1, 3);
  mesh.triangles.row(mesh.triangles.rows() - 1) << mesh.triangles(0, 0), mesh.triangles(0, 1), mesh.triangles(0, 1);
  const GraspedObject with_degenerate(mesh);
  const FrictionModel model{0.5, 4};
  const WrenchPoints a = objectWrenchPoints(plain.mesh(), plain.properties(), model, 1.0, OwsModel::kFace);
  const WrenchPoints b = objectWrenchPoints(with_degenerate.mesh(), with_degenerate.properties(), model, 1.0, OwsModel::kFace);
  ASSERT_EQ(a.rows(), b.rows());
  // (The degenerate triangle makes an edge non-manifold: c is then the area centroid, equal up to rounding.)
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-14);
  // Rotated off the axes, a 10 x 10 box still has one group per vertex inside a face.
  std::mt19937_64 random(3);
  const Eigen::Matrix3d r = testing::randomRotation(random);
  const GraspedObject rotated(testing::transformed(testing::box(1.0, 1.0, 1.0, 10), r, Eigen::Vector3d(0.1, 0.2, 0.3)));
  const std::size_t vertices = static_cast<std::size_t>(rotated.mesh().vertices.rows());
  // 8 corners with 3 normals, 12 x 9 edge vertices with 2, the rest with 1.
  const std::size_t expected = vertices + 8 * 2 + 12 * 9;
  const std::size_t groups = objectWrenchSamples(rotated.mesh(), rotated.properties(), OwsModel::kFace).vertices.size();
  EXPECT_LE(groups, expected + expected / 20) << "coplanar neighbours merged (up to a few rounding stragglers)";
  EXPECT_GE(groups, expected);
}

// The support index answers exactly on face-model points, whose arms repeat (one group per
// incident face normal): queries against a scan.
TEST(OwsModel, SurfaceSupportIndexIsExactOnFacePoints) {
  std::mt19937_64 random(21);
  std::normal_distribution<double> normal;
  for (const char* name : {"elephant.off", "gearwheel.stl", "mesh_with_border.off"}) {
    SCOPED_TRACE(name);
    const GraspedObject object(loadMesh(meshPath(name)).mesh);
    const FrictionModel model{0.5, 8};
    const double s = object.properties().rho;
    const WrenchPoints ows = objectWrenchPoints(object.mesh(), object.properties(), model, s, OwsModel::kFace);
    const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s, OwsModel::kFace);
    WrenchPoints directions(200, 6);
    for (Eigen::Index j = 0; j < directions.rows(); ++j) {
      Wrench n;
      for (int k = 0; k < 6; ++k) n[k] = normal(random);
      if (j % 3 == 1) n.tail<3>() *= 1e-3;
      if (j % 3 == 2) n.head<3>() *= 1e-3;
      directions.row(j) = n.normalized().transpose();
    }
    const Eigen::VectorXd scan = supportFunction(ows, directions);
    const double tolerance = 1e-13 * (1.0 + ows.cwiseAbs().maxCoeff());
    for (int leaf : {1, 8}) {
      const SurfaceSupportIndex index(ows, model.cone_edges, arms, {.leaf_vertices = leaf});
      for (Eigen::Index j = 0; j < directions.rows(); ++j) {
        const SupportBound exact = index.query(directions.row(j).transpose());
        ASSERT_TRUE(exact.exact());
        EXPECT_NEAR(exact.upper, scan(j), tolerance) << "leaf " << leaf << " direction " << j;
        const SupportBound partial = index.query(directions.row(j).transpose(), 3);
        EXPECT_GE(partial.upper, scan(j) - tolerance);
      }
    }
  }
}

// Face-model Q_OWS: brute force over the points equals the support method, on many seeded grasps
// (drawn until 5 a mesh are force closure; the others are compared too).
TEST(OwsModel, FaceModelSupportMethodEqualsBruteForce) {
  std::uint64_t seed = 40;
  for (const char* name : {"elephant.off", "bunny.off", "knot1.off", "gearwheel.stl", "mushroom.off"}) {
    SCOPED_TRACE(name);
    const GraspedObject object(loadMesh(meshPath(name)).mesh);
    std::mt19937_64 random(++seed);
    int closure = 0;
    for (int g = 0; g < 60 && closure < 5; ++g) {
      const int contacts = 4 + g % 2;
      const FrictionModel model{g % 3 ? 0.8 : 0.4, g % 4 ? 8 : 5};
      const Evaluated e = evaluateModel(object, testing::randomContacts(object.mesh(), contacts, random), model, OwsModel::kFace);
      ASSERT_EQ(e.brute.status, e.support.status) << "grasp " << g;
      EXPECT_EQ(e.brute.force_closure, e.support.force_closure);
      EXPECT_NEAR(e.support.q1, e.brute.q1, 1e-9 * std::max(1.0, e.brute.q1)) << "grasp " << g;
      EXPECT_NEAR(e.support.qows, e.brute.qows, 1e-9 * std::max(1.0, e.brute.qows)) << "grasp " << g;
      closure += e.brute.force_closure ? 1 : 0;
    }
    EXPECT_EQ(closure, 5) << "too few force-closure grasps to compare";
  }
}

// The library's face model against the definition written out above.
TEST(OwsModel, FaceModelMatchesItsDefinition) {
  std::mt19937_64 random(50);
  const std::vector<std::pair<std::string, TriangleMesh>> meshes = {
      {"box", testing::box(0.03, 0.02, 0.015, 3)},
      {"ellipsoid", testing::ellipsoid(2, 1.0, 0.6, 0.4)},
      {"elephant", loadMesh(meshPath("elephant.off")).mesh},
      {"mushroom", loadMesh(meshPath("mushroom.off")).mesh}};
  for (const auto& [name, mesh] : meshes) {
    SCOPED_TRACE(name);
    const GraspedObject object(mesh);
    int closure = 0;
    for (int g = 0; g < 40 && closure < 3; ++g) {
      const FrictionModel model{0.7, 6};
      const std::vector<Contact> contacts = testing::randomContacts(object.mesh(), 5, random);
      const double expected = qowsFromDefinition(object, contacts, model);
      const Evaluated e = evaluateModel(object, contacts, model, OwsModel::kFace, /*with_brute=*/false);
      EXPECT_NEAR(e.support.qows, expected, 1e-9 * std::max(1.0, expected)) << "grasp " << g;
      closure += expected > 0.0 ? 1 : 0;
    }
    EXPECT_EQ(closure, 3);
  }
}

// Subdividing the faces of a box leaves the face-model OWS hull, hence Q_OWS, unchanged; the
// vertex model's value moves (new vertices, corner normals turned by the area weights).
TEST(OwsModel, BoxSubdivisionsKeepFaceModelQows) {
  const TriangleMesh coarse = testing::box(0.03, 0.02, 0.015, 1);
  const GraspedObject reference(coarse);
  std::mt19937_64 random(60);
  std::vector<std::vector<Contact>> grasps = {
      {{{0.03, 0.005, 0.003}, {1, 0, 0}}, {{-0.03, -0.004, 0.002}, {-1, 0, 0}}, {{0.0, 0.02, -0.005}, {0, 1, 0}},
       {{0.003, -0.02, 0.006}, {0, -1, 0}}}};
  while (grasps.size() < 4) {
    std::vector<Contact> contacts = testing::randomContacts(coarse, 4, random);
    if (evaluateModel(reference, contacts, {0.5, 8}, OwsModel::kFace).brute.force_closure) grasps.push_back(contacts);
  }
  const FrictionModel model{0.5, 8};
  std::vector<Evaluated> expected;
  std::vector<double> vertex_model;
  for (const auto& contacts : grasps) {
    expected.push_back(evaluateModel(reference, contacts, model, OwsModel::kFace));
    ASSERT_TRUE(expected.back().brute.force_closure);
    EXPECT_NEAR(expected.back().support.qows, expected.back().brute.qows, 1e-12);
    vertex_model.push_back(evaluateModel(reference, contacts, model, OwsModel::kVertex).brute.qows);
  }
  struct Variant {
    std::string name;
    TriangleMesh mesh;
  };
  std::vector<Variant> variants = {{"other diagonals", boxWithRandomDiagonals(0.03, 0.02, 0.015, 1, 1)},
                                   {"random diagonals 10", boxWithRandomDiagonals(0.03, 0.02, 0.015, 10, 2)}};
  for (int n : {10, 30, 60, 120}) variants.push_back({"subdivided " + std::to_string(n), testing::box(0.03, 0.02, 0.015, n)});
  for (const Variant& variant : variants) {
    SCOPED_TRACE(variant.name);
    const GraspedObject object(variant.mesh);
    ASSERT_NEAR(object.properties().rho, reference.properties().rho, 1e-15);
    double vertex_change = 0.0;
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      // Brute force on the smaller sets; the support method (exact, tested above) on all.
      const bool brute = variant.mesh.triangles.rows() <= 12 * 30 * 30;
      const Evaluated e = evaluateModel(object, grasps[g], model, OwsModel::kFace, brute);
      EXPECT_NEAR(e.support.qows, expected[g].brute.qows, 1e-9 * expected[g].brute.qows) << "grasp " << g;
      EXPECT_NEAR(e.support.q1, expected[g].brute.q1, 1e-12) << "grasp " << g;
      if (brute) {
        EXPECT_NEAR(e.brute.qows, expected[g].brute.qows, 1e-9 * expected[g].brute.qows) << "grasp " << g;
      }
      const double v = evaluateModel(object, grasps[g], model, OwsModel::kVertex, false).support.qows;
      vertex_change = std::max(vertex_change, std::abs(v - vertex_model[g]) / vertex_model[g]);
    }
    EXPECT_GT(vertex_change, 1e-3) << "the vertex model depends on the tessellation";
  }
}

// The face model of a mesh wound inward or mixed is that of the outward mesh (orientation first).
TEST(OwsModel, FaceModelAfterOrientation) {
  const TriangleMesh mesh = testing::ellipsoid(2, 1.0, 0.6, 0.4);
  TriangleMesh mixed = mesh;
  for (Eigen::Index t = 0; t < mixed.triangles.rows(); t += 2) std::swap(mixed.triangles(t, 1), mixed.triangles(t, 2));
  const GraspedObject a(mesh), b(mixed);
  const FrictionModel model{0.5, 8};
  const WrenchPoints pa = objectWrenchPoints(a.mesh(), a.properties(), model, 1.0, OwsModel::kFace);
  const WrenchPoints pb = objectWrenchPoints(b.mesh(), b.properties(), model, 1.0, OwsModel::kFace);
  ASSERT_EQ(pa.rows(), pb.rows());
  EXPECT_LT((pa - pb).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace graspq
