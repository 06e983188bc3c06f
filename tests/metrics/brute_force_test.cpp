#include "graspq/metrics/brute_force.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "support/evaluation.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

EvaluationOptions bothMetrics() { return EvaluationOptions{}; }

/// Relative difference, with an absolute floor for values that are 0.
using testing::relativeDifference;

/// Six contacts at the face centres of the cube [-1,1]^3, d = 4: with the tangent basis of
/// docs/design.md section 1 the cone edges are aligned with the axes (see the test below).
std::vector<Contact> cubeFaceCentres() {
  std::vector<Contact> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {1, -1}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = side;
      contacts.push_back({n, n});
    }
  }
  return contacts;
}

// Q1 by hand. For the six face-centre contacts of the cube [-1,1]^3 with d = 4, the tangent basis
// of docs/design.md section 1 puts every edge in a coordinate plane: contact n = +-e_k has edges
// (-n +- mu e_l)/s, l != k, s = sqrt(1 + mu^2). Torques are p x f / rho with p = n, rho = sqrt(3), so each edge's
// torque is +-r e_m with r = mu / (s sqrt 3): the torque parts of the 24 wrenches are the 6
// vertices of an octahedron of radius r, each taken by 4 edges whose forces sum to 0. The pure
// torque w = [0; (1,1,1)/sqrt 3] therefore has support h(w) = r / sqrt 3 = mu / (3 s), and for small
// mu this torque direction is the thinnest one (forces reach 1/s): Q1 = mu / (3 s).
TEST(BruteForce, Q1OfTheSymmetricCubeGraspByHand) {
  const GraspedObject cube(testing::box(1, 1, 1, 2));
  ASSERT_NEAR(cube.properties().rho, std::sqrt(3.0), 1e-15);
  for (double mu : {0.1, 0.2, 0.3}) {
    const GraspQuality q = cube.evaluate(cubeFaceCentres(), ::graspq::testing::withModel(bothMetrics(), FrictionModel{mu, 4}));
    ASSERT_EQ(q.status, QualityStatus::kOk) << q.message;
    EXPECT_NEAR(q.q1, mu / (3.0 * std::sqrt(1 + mu * mu)), 1e-12) << "mu " << mu;
  }
}

/// The 24 rotations of the cube: signed permutation matrices of determinant +1.
std::vector<Eigen::Matrix3d> cubeRotations() {
  std::vector<Eigen::Matrix3d> rotations;
  std::array<int, 3> perm{0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) r(i, perm[static_cast<std::size_t>(i)]) = (signs >> i & 1) ? -1.0 : 1.0;
      if (r.determinant() > 0) rotations.push_back(r);
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return rotations;
}

// The tangent basis of docs/design.md section 1 is tied to the coordinate axes, so the discretised
// cone turns with the frame only under the rotations of the cube (which map axes to axes); for those, and for every
// translation, both metrics are unchanged to rounding (d even: a sign flip of t1 maps the edge set
// onto itself).
TEST(BruteForce, InvariantUnderRigidMotionOfObjectAndContacts) {
  std::mt19937_64 random(11);
  const TriangleMesh mesh = testing::ellipsoid(2, 1.0, 0.6, 0.4);
  const GraspedObject object(mesh);
  const std::vector<Eigen::Matrix3d> rotations = cubeRotations();
  ASSERT_EQ(rotations.size(), 24u);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 8; ++trial) {
    const std::vector<Contact> contacts = testing::randomContacts(mesh, 4, random);
    const GraspQuality q = object.evaluate(contacts, ::graspq::testing::withModel(bothMetrics(), FrictionModel{0.5, 8}));
    if (!q.force_closure) continue;
    const Eigen::Matrix3d r = rotations[static_cast<std::size_t>(trial) % rotations.size()];
    const Eigen::Vector3d t(1.0, -3.0, 0.5);
    const GraspedObject moved(testing::transformed(mesh, r, t));
    std::vector<Contact> moved_contacts;
    for (const Contact& c : contacts) moved_contacts.push_back({r * c.position + t, r * c.normal});
    const GraspQuality m = moved.evaluate(moved_contacts, ::graspq::testing::withModel(bothMetrics(), FrictionModel{0.5, 8}));
    ASSERT_TRUE(m.force_closure);
    EXPECT_LT(relativeDifference(m.q1, q.q1), 1e-9);
    EXPECT_LT(relativeDifference(m.qows, q.qows), 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked, 8) << "not enough force-closure grasps sampled";
}

// Under a general rotation the discretised cones turn relative to the object, a discretisation
// effect that vanishes as d grows: the change at d = 16 is well below the change at d = 4.
TEST(BruteForce, GeneralRotationChangesOnlyTheConeDiscretisation) {
  std::mt19937_64 random(21);
  const TriangleMesh mesh = testing::ellipsoid(1, 1.0, 0.7, 0.5);
  const GraspedObject object(mesh);
  const Eigen::Matrix3d r = testing::randomRotation(random);
  const GraspedObject moved(testing::transformed(mesh, r, Eigen::Vector3d(0.2, 0.1, -0.4)));
  double change_coarse = 0.0, change_fine = 0.0;
  int checked = 0;
  for (int trial = 0; trial < 300 && checked < 5; ++trial) {
    const std::vector<Contact> contacts = testing::randomContacts(mesh, 4, random);
    std::vector<Contact> moved_contacts;
    for (const Contact& c : contacts) moved_contacts.push_back({r * c.position + Eigen::Vector3d(0.2, 0.1, -0.4), r * c.normal});
    EvaluationOptions q1_only;
    q1_only.metrics.qows = false;
    const GraspQuality a4 = object.evaluate(contacts, ::graspq::testing::withModel(q1_only, FrictionModel{0.5, 4})), b4 = moved.evaluate(moved_contacts, ::graspq::testing::withModel(q1_only, FrictionModel{0.5, 4}));
    const GraspQuality a64 = object.evaluate(contacts, ::graspq::testing::withModel(q1_only, FrictionModel{0.5, 16})), b64 = moved.evaluate(moved_contacts, ::graspq::testing::withModel(q1_only, FrictionModel{0.5, 16}));
    if (!a4.force_closure || !b4.force_closure) continue;
    change_coarse = std::max(change_coarse, relativeDifference(a4.q1, b4.q1));
    change_fine = std::max(change_fine, relativeDifference(a64.q1, b64.q1));
    ++checked;
  }
  ASSERT_EQ(checked, 5);
  EXPECT_GT(change_coarse, 1e-3);
  EXPECT_LT(change_fine, 0.2 * change_coarse);
}

TEST(BruteForce, QowsInvariantUnderUniformScalingAndTorqueScaling) {
  std::mt19937_64 random(12);
  const TriangleMesh mesh = testing::box(0.5, 0.3, 0.2, 3);
  const GraspedObject object(mesh);
  TriangleMesh big = mesh;
  big.vertices *= 7.5;
  const GraspedObject scaled(big);
  int checked = 0;
  for (int trial = 0; trial < 300 && checked < 8; ++trial) {
    const std::vector<Contact> contacts = testing::randomContacts(mesh, 4, random);
    const GraspQuality q = object.evaluate(contacts, ::graspq::testing::withModel(bothMetrics(), FrictionModel{0.5, 8}));
    if (!q.force_closure) continue;
    std::vector<Contact> scaled_contacts = contacts;
    for (Contact& c : scaled_contacts) c.position *= 7.5;
    const GraspQuality s = scaled.evaluate(scaled_contacts, ::graspq::testing::withModel(bothMetrics(), FrictionModel{0.5, 8}));
    EXPECT_LT(relativeDifference(s.qows, q.qows), 1e-9);
    EXPECT_LT(relativeDifference(s.q1, q.q1), 1e-9) << "torque/rho is scale free too";
    for (double torque_scale : {0.01, 1.0, 250.0}) {
      EvaluationOptions options;
      options.torque_scale = torque_scale;
      const GraspQuality t = object.evaluate(contacts, ::graspq::testing::withModel(options, FrictionModel{0.5, 8}));
      ASSERT_TRUE(t.force_closure);
      EXPECT_LT(relativeDifference(t.qows, q.qows), 1e-9) << "torque scale " << torque_scale;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

TEST(BruteForce, TorqueScaleChangesQ1) {
  const GraspedObject cube(testing::box(1, 1, 1, 2));
  EvaluationOptions options;
  const GraspQuality a = cube.evaluate(cubeFaceCentres(), ::graspq::testing::withModel(options, FrictionModel{0.2, 4}));
  options.torque_scale = 1.0;
  const GraspQuality b = cube.evaluate(cubeFaceCentres(), ::graspq::testing::withModel(options, FrictionModel{0.2, 4}));
  EXPECT_GT(std::abs(a.q1 - b.q1), 1e-3);
  EXPECT_LT(relativeDifference(a.qows, b.qows), 1e-12);
}

TEST(BruteForce, DegenerateGraspsAreNotForceClosure) {
  const GraspedObject sphere(testing::icosphere(2));
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const std::vector<std::pair<std::string, std::vector<Contact>>> cases = {
      {"one contact", {{x, x}}},
      {"two antipodal contacts", {{x, x}, {-x, -x}}},
      {"all contacts at one point", {{x, x}, {x, x}, {x, x}, {x, x}}},
      {"repeated pair", {{x, x}, {-x, -x}, {x, x}, {-x, -x}}},
      {"coplanar contacts, parallel normals", {{x, z}, {-x, z}, {y, z}, {-y, z}}},
      {"collinear contacts", {{x, x}, {-x, -x}, {x, (x + y).normalized()}, {-x, (z - x).normalized()}}},
  };
  for (const auto& [name, contacts] : cases) {
    SCOPED_TRACE(name);
    const GraspQuality q = sphere.evaluate(contacts, ::graspq::testing::withModel(bothMetrics(), FrictionModel{0.5, 8}));
    EXPECT_FALSE(q.force_closure);
    EXPECT_EQ(q.status, QualityStatus::kNotForceClosure) << q.message;
    EXPECT_EQ(q.q1, 0.0);
    EXPECT_EQ(q.qows, 0.0);
  }
}

TEST(BruteForce, QowsIsTheMinimumOverFacetsOfOffsetOverSupport) {
  // Eq. 3 directly on a tiny hand-made GWS: a scaled cross-polytope +-a e_i, and an OWS of two
  // points. Facets have normals (+-1,...,+-1)/sqrt(6) and offsets a/sqrt(6).
  WrenchPoints gws(12, 6);
  gws.setZero();
  for (int i = 0; i < 6; ++i) {
    gws(2 * i, i) = 2.0;
    gws(2 * i + 1, i) = -2.0;
  }
  WrenchPoints ows(2, 6);
  ows << 1, 1, 0, 0, 0, 0,  //
      0, 0, 0, 0, 0, 3;
  const GraspQuality q = bruteForceQuality(gws, ows, {}, {});
  ASSERT_EQ(q.status, QualityStatus::kOk);
  EXPECT_EQ(q.full_hull_facets, 64u);
  EXPECT_NEAR(q.q1, 2.0 / std::sqrt(6.0), 1e-14);
  // h(n) = max(2, 3)/sqrt(6) for the best-aligned facets: Q_OWS = (2/sqrt 6) / (3/sqrt 6) = 2/3.
  EXPECT_NEAR(q.qows, 2.0 / 3.0, 1e-14);
}

// The values of an independent implementation of the conventions of docs/design.md section 1
// (data/reference, data/README.md), to 1e-9 relative.
TEST(Reference, MatchesIndependentImplementation) {
  const std::filesystem::path reference = testing::dataDir() / "reference";
  int compared = 0, files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(reference)) {
    const std::string name = entry.path().filename().string();
    if (!name.ends_with(".grasps.jsonl")) continue;
    ++files;
    const std::string stem = name.substr(0, name.size() - std::string(".grasps.jsonl").size());
    const std::string mesh_name = stem.substr(0, stem.find('-')) + ".off";
    SCOPED_TRACE(name + " on " + mesh_name);
    const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / mesh_name).mesh);
    const std::vector<GraspLine> lines = readGraspFile(entry.path());
    std::ifstream expected_file(reference / (stem + ".expected.jsonl"));
    for (const GraspLine& line : lines) {
      std::string text;
      ASSERT_TRUE(std::getline(expected_file, text));
      const nlohmann::json expected = nlohmann::json::parse(text);
      ASSERT_TRUE(line.grasp) << line.error;
      ASSERT_EQ(expected["id"], line.id);
      FrictionModel model;
      if (line.grasp->friction) model.friction = *line.grasp->friction;
      if (line.grasp->cone_edges) model.cone_edges = *line.grasp->cone_edges;
      const GraspQuality q = object.evaluate(line.grasp->contacts, ::graspq::testing::withModel(bothMetrics(), model));
      EXPECT_EQ(q.force_closure, expected["force_closure"].get<bool>()) << line.id;
      EXPECT_LE(relativeDifference(q.q1, expected["q1"]), 1e-9) << line.id << " q1 " << q.q1;
      EXPECT_LE(relativeDifference(q.qows, expected["qows"]), 1e-9) << line.id << " qows " << q.qows;
      ++compared;
    }
  }
  EXPECT_GE(files, 3);
  EXPECT_GE(compared, 120);
}

}  // namespace
}  // namespace graspq
