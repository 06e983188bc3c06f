// The check of user-given contacts against the surface (ContactCheckOptions): a normal into the
// object is an error record and nothing else of the batch is lost; a normal far from the surface
// normal, a contact far from the surface and a far snapped contact are warnings; the triangles
// meeting at a point against a scan of every triangle; unknown keys of grasp lines.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <regex>

#include "graspq/grasp/evaluation.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/mesh/closest_point.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using testing::box;

constexpr double kPi = 3.14159265358979323846;

/// The 6 x 4 x 3 cm box, each face split into 2 x 2 squares (so that there are interior edges and
/// vertices of a flat face as well as the box's own edges and corners).
const GraspedObject& boxObject() {
  static const GraspedObject object(box(0.03, 0.02, 0.015, 2));
  return object;
}

/// Four contacts in force closure on the box, all with their face normals.
GraspSpec goodGrasp(const std::string& id) {
  GraspSpec g;
  g.id = id;
  g.contacts = {{{0.03, 0.004, 0.001}, {1, 0, 0}},
                {{-0.03, -0.003, 0.002}, {-1, 0, 0}},
                {{0.005, 0.02, -0.004}, {0, 1, 0}},
                {{-0.002, -0.02, 0.006}, {0, -1, 0}}};
  return g;
}

Eigen::Vector3d rotatedAboutZ(const Eigen::Vector3d& v, double degrees) {
  return Eigen::AngleAxisd(degrees * kPi / 180.0, Eigen::Vector3d::UnitZ()) * v;
}

/// The distance from p to triangle abc by Ericson's closest-point regions (Real-Time Collision
/// Detection, 2005, section 5.1.5): the reference for SurfaceLocator::trianglesNear.
double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denominator = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denominator) + ac * (vc * denominator))).norm();
}

ContactCheckOptions normalTolerance(double degrees) {
  ContactCheckOptions o;
  o.normal_tolerance_deg = degrees;
  return o;
}

ContactCheckOptions distanceTolerance(double distance) {
  ContactCheckOptions o;
  o.distance_tolerance = distance;
  return o;
}

bool anyContains(const std::vector<std::string>& texts, const std::string& part) {
  return std::any_of(texts.begin(), texts.end(), [&](const std::string& t) { return t.find(part) != std::string::npos; });
}

TEST(ContactCheck, InwardNormalIsAnErrorRecordAndTheBatchGoesOn) {
  const GraspedObject& object = boxObject();
  std::vector<GraspSpec> grasps = {goodGrasp("a"), goodGrasp("inward"), goodGrasp("b"), goodGrasp("past90")};
  grasps[1].contacts[0].normal = {-1, 0, 0};                                   // 180 degrees
  grasps[3].contacts[2].normal = rotatedAboutZ({0, 1, 0}, 100.0);              // 100 degrees
  const EvaluationOptions options = defaultEvaluationOptions();
  const std::vector<GraspEvaluation> results = evaluateGrasps(object, grasps, options, 2);
  ASSERT_EQ(results.size(), 4u);
  EXPECT_FALSE(results[1].ok());
  EXPECT_NE(results[1].error.find("grasp inward: contact 0: "), std::string::npos) << results[1].error;
  EXPECT_NE(results[1].error.find("180.0 degrees"), std::string::npos) << results[1].error;
  EXPECT_FALSE(results[3].ok());
  EXPECT_NE(results[3].error.find("contact 2: "), std::string::npos) << results[3].error;
  EXPECT_NE(results[3].error.find("100.0 degrees"), std::string::npos) << results[3].error;
  for (std::size_t i : {0u, 2u}) {
    ASSERT_TRUE(results[i].ok()) << results[i].error;
    EXPECT_TRUE(results[i].warnings.empty());
    const GraspQuality alone = object.evaluate(grasps[i].contacts, options);
    EXPECT_EQ(results[i].quality.q1, alone.q1);
    EXPECT_EQ(results[i].quality.qows, alone.qows);
    EXPECT_TRUE(results[i].quality.force_closure);
  }
  const nlohmann::ordered_json record = evaluationRecord(results[1], options.metrics);
  EXPECT_EQ(record["status"], "error");
  EXPECT_NE(record["message"].get<std::string>().find("180.0 degrees"), std::string::npos);
  // Without the check (contacts on the surface by construction) the same grasp is evaluated.
  ContactCheckOptions off;
  off.enabled = false;
  EXPECT_NO_THROW(evaluateGrasp(object, grasps[1], options, off));
}

TEST(ContactCheck, TiltedNormalAndFarContactAreWarnings) {
  const GraspedObject& object = boxObject();
  const double diagonal = 2.0 * Eigen::Vector3d(0.03, 0.02, 0.015).norm();
  EXPECT_NEAR(defaultDistanceTolerance(object), 0.01 * diagonal, 1e-15);
  GraspSpec tilted = goodGrasp("tilted");
  tilted.contacts[0].normal = rotatedAboutZ({1, 0, 0}, 45.0);
  GraspSpec far = goodGrasp("far");
  far.contacts[1].position.x() -= 0.1 * diagonal;  // 10% of the diagonal outside the face x = -0.03
  const EvaluationOptions options = defaultEvaluationOptions();

  const GraspEvaluation t = evaluateGrasp(object, tilted, options);
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_NE(t.warnings[0].find("grasp tilted: contact 0: normal is 45.0 degrees"), std::string::npos) << t.warnings[0];
  const GraspEvaluation f = evaluateGrasp(object, far, options);
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("grasp far: contact 1: position is"), std::string::npos) << f.warnings[0];
  // The metrics are still those of the contacts as given.
  EXPECT_EQ(f.quality.qows, object.evaluate(far.contacts, options).qows);
  const nlohmann::ordered_json record = evaluationRecord(f, options.metrics);
  ASSERT_TRUE(record.contains("warnings"));
  EXPECT_EQ(record["warnings"].size(), 1u);

  // Wider tolerances: no warning; a tighter normal tolerance catches a 20-degree normal.
  EXPECT_TRUE(evaluateGrasp(object, tilted, options, normalTolerance(50.0)).warnings.empty());
  EXPECT_TRUE(evaluateGrasp(object, far, options, distanceTolerance(0.2 * diagonal)).warnings.empty());
  GraspSpec slight = goodGrasp("slight");
  slight.contacts[3].normal = rotatedAboutZ({0, -1, 0}, 20.0);
  EXPECT_TRUE(evaluateGrasp(object, slight, options).warnings.empty());
  EXPECT_EQ(evaluateGrasp(object, slight, options, normalTolerance(10.0)).warnings.size(), 1u);
}

TEST(ContactCheck, FarSnappedContactIsWarned) {
  const GraspedObject& object = boxObject();
  GraspSpec grasp = goodGrasp("snap");
  grasp.contacts[2] = {{0.005, 0.5, -0.004}, Eigen::Vector3d::Zero()};  // 0.48 above the face y = 0.02
  grasp.contacts_without_normal = {2};
  GraspSpec near = goodGrasp("near");
  near.contacts[2] = {{0.005, 0.0201, -0.004}, Eigen::Vector3d::Zero()};  // 0.1 mm: within 1% of 78 mm
  near.contacts_without_normal = {2};
  const EvaluationOptions options = defaultEvaluationOptions();
  const GraspEvaluation e = evaluateGrasp(object, grasp, options);
  ASSERT_EQ(e.snapped.size(), 1u);
  ASSERT_EQ(e.warnings.size(), 1u);
  EXPECT_NE(e.warnings[0].find("grasp snap: contact 2: given without a normal, moved 0.48"), std::string::npos)
      << e.warnings[0];
  EXPECT_TRUE(evaluateGrasp(object, near, options).warnings.empty());
}

TEST(ContactCheck, EdgesAndVerticesTakeTheNormalsThatMeetThere) {
  const GraspedObject& object = boxObject();
  const EvaluationOptions options = defaultEvaluationOptions();
  GraspSpec grasp = goodGrasp("edge");
  // On the box edge x = 0.03, y = 0.02: the normal of either face, or any between, is on the surface.
  for (const Eigen::Vector3d& normal : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 1, 0)}) {
    grasp.contacts[0] = {{0.03, 0.02, 0.003}, normal.normalized()};
    EXPECT_TRUE(evaluateGrasp(object, grasp, options).warnings.empty()) << normal.transpose();
  }
  // At the corner (0.03, 0.02, 0.015) the +z normal too...
  grasp.contacts[0] = {{0.03, 0.02, 0.015}, {0, 0, 1}};
  EXPECT_TRUE(evaluateGrasp(object, grasp, options).warnings.empty());
  // ...and a normal pointing out of the edge but 40 degrees below the face plane is warned.
  grasp.contacts[0] = {{0.03, 0.02, 0.003}, Eigen::Vector3d(1, 1, -std::sqrt(2.0) * std::tan(40.0 * kPi / 180.0)).normalized()};
  const std::vector<std::string> w = evaluateGrasp(object, grasp, options).warnings;
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("40.0 degrees"), std::string::npos) << w[0];
}

TEST(ContactCheck, AngleOfRandomInteriorContactsIsTheTiltGiven) {
  // Contacts sampled on an ellipsoid with their face normal tilted by a known angle: the reported
  // angle is that tilt (printed to 0.1 degree), warned exactly beyond the tolerance.
  const GraspedObject object(testing::ellipsoid(2, 0.03, 0.02, 0.015));
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> degrees(0.0, 89.0);
  const std::regex angle(R"(normal is ([0-9.]+) degrees)");
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Contact> contacts = testing::randomContacts(object.mesh(), 1, random);
    const double tilt = degrees(random);
    const Eigen::Vector3d n = contacts[0].normal;
    const Eigen::Vector3d side = n.unitOrthogonal();
    GraspSpec grasp;
    grasp.id = std::to_string(trial);
    grasp.contacts = {{contacts[0].position, std::cos(tilt * kPi / 180.0) * n + std::sin(tilt * kPi / 180.0) * side}};
    const std::vector<std::string> w = checkGivenContacts(object, grasp, {});
    std::smatch match;
    const bool warned = !w.empty() && std::regex_search(w[0], match, angle);
    // Contacts at an edge can see the neighbour's normal: only those far from 30 are asserted.
    if (tilt > 30.5) {
      ASSERT_TRUE(warned) << tilt;
      EXPECT_NEAR(std::stod(match[1]), tilt, 0.051 + 1e-9) << w[0];
    } else if (tilt < 29.5) {
      EXPECT_TRUE(w.empty()) << tilt << ": " << w[0];
    }
  }
}

TEST(ContactCheck, TheClosestFacesShortcutDecidesAsTheFullCheck) {
  // Within the tolerance of the closest point's own face, the faces meeting there are not looked
  // up. With tolerance 0 they always are, and the warning gives the full angle A: at any other
  // tolerance t, a contact is warned exactly when A > t. Contacts at vertices, on edges and inside
  // faces of the box and of an ellipsoid, normals tilted from a face normal by 0 to 89 degrees.
  const GraspedObject ellipsoid(testing::ellipsoid(2, 0.03, 0.02, 0.015));
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> degrees(0.0, 89.0), unit(0.0, 1.0);
  const std::regex angle(R"(normal is ([0-9.]+) degrees)");
  int skipped_lookups = 0, full_lookups = 0;
  for (const GraspedObject* object : {&boxObject(), &ellipsoid}) {
    const TriangleMesh& mesh = object->mesh();
    for (int trial = 0; trial < 150; ++trial) {
      const Eigen::Index t = static_cast<Eigen::Index>(unit(random) * static_cast<double>(mesh.triangles.rows() - 1));
      const Eigen::Vector3d a = mesh.vertices.row(object->properties().oriented_triangles(t, 0));
      const Eigen::Vector3d b = mesh.vertices.row(object->properties().oriented_triangles(t, 1));
      const Eigen::Vector3d c = mesh.vertices.row(object->properties().oriented_triangles(t, 2));
      const Eigen::Vector3d face = (b - a).cross(c - a).normalized();
      const int where = trial % 3;  // a vertex, the middle of an edge, inside the face
      const Eigen::Vector3d p = where == 0 ? a : where == 1 ? Eigen::Vector3d((a + b) / 2) : Eigen::Vector3d((a + b + c) / 3);
      const double tilt = degrees(random) * kPi / 180.0;
      const Eigen::Vector3d side = Eigen::AngleAxisd(2 * kPi * unit(random), face) * face.unitOrthogonal();
      GraspSpec grasp;
      grasp.id = std::to_string(trial);
      grasp.contacts = {{p, std::cos(tilt) * face + std::sin(tilt) * side}};
      const std::vector<std::string> full = checkGivenContacts(*object, grasp, normalTolerance(0.0));
      std::smatch match;
      const double all_faces = !full.empty() && std::regex_search(full[0], match, angle) ? std::stod(match[1]) : 0.0;
      for (double tolerance : {5.0, 30.0, 60.0}) {
        if (std::abs(all_faces - tolerance) < 0.06) continue;  // the message rounds to 0.1 degree
        const std::vector<std::string> w = checkGivenContacts(*object, grasp, normalTolerance(tolerance));
        EXPECT_EQ(!w.empty(), all_faces > tolerance) << "tolerance " << tolerance << ", angle " << all_faces << ": "
                                                     << (w.empty() ? "" : w[0]);
        const double own = std::atan2(face.cross(grasp.contacts[0].normal).norm(), face.dot(grasp.contacts[0].normal));
        (own * 180.0 / kPi <= tolerance ? skipped_lookups : full_lookups) += 1;
      }
    }
  }
  // Both paths were taken (the closest face may be a neighbour of the one drawn, hence no exact count).
  EXPECT_GT(skipped_lookups, 100);
  EXPECT_GT(full_lookups, 100);
}

TEST(ContactCheck, TrianglesNearAPointAgreeWithAScanOfEveryTriangle) {
  const GraspedObject& object = boxObject();
  const SurfaceLocator& locator = object.surfaceLocator();
  const TriangleMesh& mesh = object.mesh();
  std::mt19937_64 random(3);
  std::uniform_int_distribution<Eigen::Index> vertex(0, mesh.vertices.rows() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    // A mesh vertex, a point on an edge, or a random point near the surface.
    Eigen::Vector3d p = mesh.vertices.row(vertex(random));
    if (trial % 3 == 1) p = 0.5 * (p + Eigen::Vector3d(mesh.vertices.row(vertex(random))));
    if (trial % 3 == 2) p = locator.closest(Eigen::Vector3d(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5) * 0.08).point.position;
    const double radius = 1e-9;
    std::vector<int> scan;
    for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
      const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
                            c = mesh.vertices.row(mesh.triangles(t, 2));
      if (pointTriangleDistance(p, a, b, c) <= radius) scan.push_back(static_cast<int>(t));
    }
    std::vector<int> near;
    for (const SurfacePoint& s : locator.trianglesNear(p, radius)) near.push_back(s.triangle);
    EXPECT_EQ(near, scan) << p.transpose();
  }
  EXPECT_THROW(locator.trianglesNear(Eigen::Vector3d(NAN, 0, 0), 0.0), InputError);
  EXPECT_THROW(locator.trianglesNear(Eigen::Vector3d::Zero(), -1.0), InputError);
}

TEST(ContactCheck, ToleranceValidation) {
  const GraspedObject& object = boxObject();
  const EvaluationOptions options = defaultEvaluationOptions();
  for (const ContactCheckOptions& bad : {normalTolerance(91.0),
                                         normalTolerance(-1.0),
                                         normalTolerance(NAN),
                                         distanceTolerance(-1.0),
                                         distanceTolerance(INFINITY)}) {
    EXPECT_THROW(validateContactCheckOptions(bad), InputError);
    EXPECT_THROW(evaluateGrasps(object, std::vector<GraspSpec>{goodGrasp("g")}, options, 1, bad), InputError);
  }
}

// ---- unknown keys of grasp lines ----------------------------------------------------------

TEST(GraspKeys, ClosestKeySuggestsOnlyNearKeys) {
  const std::array<std::string_view, 4> known{"id", "contacts", "friction", "cone_edges"};
  EXPECT_EQ(closestKey("fricton", known), "friction");
  EXPECT_EQ(closestKey("Friction", known), "friction");
  EXPECT_EQ(closestKey("contact", known), "contacts");
  EXPECT_EQ(closestKey("cone-edges", known), "cone_edges");
  EXPECT_EQ(closestKey("ix", known), "id");
  EXPECT_EQ(closestKey("xy", known), "");  // 2 edits from "id": too far for a 2-letter key
  EXPECT_EQ(closestKey("frictionless", known), "");
  EXPECT_EQ(closestKey("weight", known), "");
  EXPECT_EQ(closestKey(std::string(1000, 'a'), known), "");
}

TEST(GraspKeys, UnknownKeysAreWarningsNamingTheLine) {
  const std::string text =
      R"({"id": "a", "fricton": 0.9, "contacts": [{"position": [0.03, 0, 0], "normal": [1, 0, 0]}]})" "\n"
      "\n"
      R"({"id": "b", "weight": 2, "contacts": [{"position": [0.03, 0, 0], "nromal": [1, 0, 0], "normal": [1, 0, 0]}]})" "\n"
      R"({"id": "c", "q1": 0.1, "rank": 1, "status": "ok", "ows_model": "face", "contacts": [{"position": [0.03, 0, 0], "normal": [1, 0, 0]}]})" "\n";
  const std::vector<GraspLine> lines = readGraspText(text, "g.jsonl");
  ASSERT_EQ(lines.size(), 3u);
  ASSERT_TRUE(lines[0].grasp && lines[1].grasp && lines[2].grasp);
  ASSERT_EQ(lines[0].grasp->warnings.size(), 1u);
  EXPECT_EQ(lines[0].grasp->warnings[0], R"(g.jsonl:1: unknown key "fricton" ignored (did you mean "friction"?))");
  EXPECT_FALSE(lines[0].grasp->friction.has_value());  // ignored: the default is used
  ASSERT_EQ(lines[1].grasp->warnings.size(), 2u);
  EXPECT_EQ(lines[1].grasp->warnings[0], R"(g.jsonl:3: unknown key "weight" ignored)");
  EXPECT_EQ(lines[1].grasp->warnings[1], R"(g.jsonl:3: contact 0: unknown key "nromal" ignored (did you mean "normal"?))");
  EXPECT_TRUE(lines[2].grasp->warnings.empty());  // the keys of graspq's own records

  // The warnings travel into the record, and stay with an error record.
  const GraspedObject& object = boxObject();
  GraspSpec grasp = goodGrasp("w");
  grasp.warnings = lines[0].grasp->warnings;
  const EvaluationOptions options = defaultEvaluationOptions();
  const GraspEvaluation e = evaluateGrasp(object, grasp, options);
  ASSERT_EQ(e.warnings.size(), 1u);
  EXPECT_EQ(evaluationRecord(e, options.metrics)["warnings"][0], lines[0].grasp->warnings[0]);
  grasp.contacts[0].normal = {-1, 0, 0};
  const std::vector<GraspEvaluation> failed = evaluateGrasps(object, std::vector<GraspSpec>{grasp}, options, 1);
  ASSERT_FALSE(failed[0].ok());
  const nlohmann::ordered_json record = evaluationRecord(failed[0], options.metrics);
  EXPECT_EQ(record["status"], "error");
  ASSERT_TRUE(record.contains("warnings"));
  EXPECT_TRUE(anyContains(record["warnings"].get<std::vector<std::string>>(), "fricton"));
}

}  // namespace
}  // namespace graspq
