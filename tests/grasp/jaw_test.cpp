// Parallel-jaw grasps: parsing the "jaw" of a grasp line, closing the jaws on the surface
// (closeJaws, against a brute-force ray cast over every triangle), evaluating jaw grasps.
#include "graspq/grasp/jaw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "graspq/grasp/evaluation.h"
#include "graspq/mesh/closest_point.h"
#include "graspq/mesh/load_mesh.h"
#include "support/grasp_sweep.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

JawSpec makeJaw(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double width,
                const Eigen::Vector3d& approach) {
  JawSpec jaw{center, axis, width, approach};
  validateJaw(jaw, "test");
  return jaw;
}

GraspSpec parseLine(const std::string& line) { return parseGrasp(nlohmann::json::parse(line), "f.jsonl:1", "line 1"); }

std::string parseError(const std::string& line) {
  try {
    parseLine(line);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// ---- parsing ------------------------------------------------------------------------------------

TEST(JawGraspFile, ReadsAJawAndWritesItBack) {
  const GraspSpec g = parseLine(
      R"({"id": "j", "jaw": {"center": [0, 0, 0.01], "axis": [2, 0, 0], "width": 0.08, "approach": [0, 0, -1]},
          "friction": 0.4})");
  ASSERT_TRUE(g.jaw);
  EXPECT_TRUE(g.contacts.empty());
  EXPECT_EQ(g.jaw->axis, Eigen::Vector3d(1, 0, 0));  // divided by its length
  EXPECT_EQ(g.jaw->width, 0.08);
  EXPECT_EQ(g.jaw->approach, Eigen::Vector3d(0, 0, -1));
  EXPECT_TRUE(g.warnings.empty());
  const GraspSpec back = parseGrasp(graspToJson(g), "x", "y");
  ASSERT_TRUE(back.jaw);
  EXPECT_EQ(back.jaw->center, g.jaw->center);
  EXPECT_EQ(back.jaw->axis, g.jaw->axis);
  EXPECT_EQ(back.jaw->width, g.jaw->width);
  EXPECT_EQ(back.jaw->approach, g.jaw->approach);
  EXPECT_EQ(*back.friction, 0.4);
  EXPECT_FALSE(graspToJson(g).contains("contacts"));
}

TEST(JawGraspFile, AUnitAxisReadsBackBitForBit) {
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d a = Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    Eigen::Vector3d t1, t2;
    tangentBasis(a, t1, t2);
    const JawSpec jaw = makeJaw(Eigen::Vector3d(normal(random), normal(random), normal(random)), a, 0.1, t2);
    GraspSpec g;
    g.id = "j";
    g.jaw = jaw;
    const GraspSpec back = parseGrasp(nlohmann::json::parse(graspToJson(g).dump()), "x", "y");
    EXPECT_EQ(back.jaw->axis, jaw.axis);
    EXPECT_EQ(back.jaw->approach, jaw.approach);
    EXPECT_EQ(back.jaw->center, jaw.center);
  }
}

TEST(JawGraspFile, AnApproachOffOrthogonalIsOrthogonalisedWithAWarning) {
  const GraspSpec g = parseLine(
      R"({"jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "width": 1, "approach": [1, 0, 1]}})");
  EXPECT_NEAR(g.jaw->approach.dot(g.jaw->axis), 0.0, 1e-15);
  EXPECT_NEAR((g.jaw->approach - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_NE(g.warnings[0].find("45 degrees off orthogonal"), std::string::npos) << g.warnings[0];
}

TEST(JawGraspFile, EachBadFieldHasItsMessage) {
  const std::string ok_jaw = R"("center": [0, 0, 0], "axis": [1, 0, 0], "width": 1, "approach": [0, 0, 1])";
  EXPECT_NE(parseError(R"({"jaw": {)" + ok_jaw + R"(}, "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}]})")
                .find("either \"contacts\" or \"jaw\", not both"),
            std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": [1, 2]})").find("jaw: must be an object"), std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": {"axis": [1, 0, 0], "width": 1, "approach": [0, 0, 1]}})").find("jaw: missing \"center\""),
            std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": {"center": [0, 0, 0], "width": 1, "approach": [0, 0, 1]}})").find("jaw: missing \"axis\""),
            std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "approach": [0, 0, 1]}})").find("missing \"width\""),
            std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "width": 1}})").find("missing \"approach\""),
            std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": {"center": [0, 0], "axis": [1, 0, 0], "width": 1, "approach": [0, 0, 1]}})")
                .find("\"center\" must be an array of 3 numbers"),
            std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": {"center": [0, 0, 0], "axis": [0, 0, 0], "width": 1, "approach": [0, 0, 1]}})")
                .find("\"axis\" has zero length"),
            std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "width": 1, "approach": [0, 0, 0]}})")
                .find("\"approach\" has zero length"),
            std::string::npos);
  for (const char* width : {"0", "-1", "2e9", "\"w\""}) {
    const std::string error = parseError(std::string(R"({"jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "width": )") +
                                         width + R"(, "approach": [0, 0, 1]}})");
    EXPECT_NE(error.find("\"width\" must be"), std::string::npos) << width << ": " << error;
  }
  EXPECT_NE(parseError(R"({"jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "width": 1, "approach": [-1, 0.001, 0]}})")
                .find("is parallel to the \"axis\""),
            std::string::npos);
  EXPECT_NE(parseError(R"({"jaw": {"center": [0, 1e300, 0], "axis": [1, 0, 0], "width": 1, "approach": [0, 0, 1]}})")
                .find("beyond +-1e9"),
            std::string::npos);
  EXPECT_NE(parseError(R"({"id": "g"})").find("missing \"contacts\" array (or a \"jaw\")"), std::string::npos);
  // Every message names the line and the grasp.
  EXPECT_EQ(parseError(R"({"id": "g", "jaw": 1})").rfind("f.jsonl:1: grasp g: jaw: ", 0), 0u);
  // An unknown key of the jaw is a warning with a suggestion.
  const GraspSpec typo = parseLine(R"({"jaw": {)" + ok_jaw + R"(, "widht": 2}})");
  ASSERT_EQ(typo.warnings.size(), 1u);
  EXPECT_NE(typo.warnings[0].find("did you mean \"width\""), std::string::npos) << typo.warnings[0];
}

// ---- closing the jaws: known answers -----------------------------------------------------------

TEST(CloseJaws, ABoxAcrossTwoOppositeFaces) {
  const TriangleMesh mesh = testing::box(0.05, 0.03, 0.02, 4);
  const SurfaceLocator locator(mesh, computeMeshProperties(mesh));
  const JawSpec jaw = makeJaw({0.004, 0.011, -0.003}, {1, 0, 0}, 0.16, {0, 0, -1});
  const JawClosure c = closeJaws(locator, jaw);
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_NEAR((c.contacts[0].position - Eigen::Vector3d(-0.05, 0.011, -0.003)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((c.contacts[1].position - Eigen::Vector3d(0.05, 0.011, -0.003)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((c.contacts[0].normal - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((c.contacts[1].normal - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
  // jaw 0 starts at x = 0.004 - 0.08 and travels to -0.05; jaw 1 from 0.084 to 0.05
  EXPECT_NEAR(c.travel[0], 0.026, 1e-15);
  EXPECT_NEAR(c.travel[1], 0.034, 1e-15);
  // Off-center: the box lies between the center and jaw 1; jaw 0 travels past the center.
  const JawClosure off = closeJaws(locator, makeJaw({-0.06, 0, 0}, {1, 0, 0}, 0.24, {0, 1, 0}));
  ASSERT_TRUE(off.ok()) << off.message;
  EXPECT_NEAR(off.contacts[0].position.x(), -0.05, 1e-15);
  EXPECT_NEAR(off.contacts[1].position.x(), 0.05, 1e-15);
  EXPECT_NEAR(off.travel[0], 0.13, 1e-15);
}

TEST(CloseJaws, JawsStartingOnTheFacesTouchThere) {
  const TriangleMesh mesh = testing::box(0.05, 0.03, 0.02, 2);
  const SurfaceLocator locator(mesh, computeMeshProperties(mesh));
  const JawClosure c = closeJaws(locator, makeJaw({0.001, 0, 0.003}, {0, 1, 0}, 0.06, {1, 0, 0}));
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_NEAR(c.contacts[0].position.y(), -0.03, 1e-15);
  EXPECT_NEAR(c.contacts[1].position.y(), 0.03, 1e-15);
  EXPECT_NEAR(c.travel[0], 0.0, 1e-12);
}

TEST(CloseJaws, AJawNarrowerThanTheObjectCannotClose) {
  const TriangleMesh mesh = testing::box(0.05, 0.03, 0.02, 2);
  const SurfaceLocator locator(mesh, computeMeshProperties(mesh));
  const JawClosure c = closeJaws(locator, makeJaw({0, 0, 0}, {1, 0, 0}, 0.09, {0, 0, 1}));
  EXPECT_EQ(c.status, QualityStatus::kJawsCannotClose);
  EXPECT_NE(c.message.find("jaw 0 starts inside the object"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("wider than the jaw width 0.09"), std::string::npos) << c.message;
  // One jaw inside, the other outside: cannot close either.
  const JawClosure half = closeJaws(locator, makeJaw({0.05, 0, 0}, {1, 0, 0}, 0.06, {0, 0, 1}));
  EXPECT_EQ(half.status, QualityStatus::kJawsCannotClose);
  EXPECT_NE(half.message.find("jaw 0"), std::string::npos) << half.message;
  // A jaw deep inside a large object, with no crossing within its width.
  const TriangleMesh big = testing::box(10, 10, 10, 1);
  const SurfaceLocator big_locator(big, computeMeshProperties(big));
  EXPECT_EQ(closeJaws(big_locator, makeJaw({0, 0, 0}, {1, 0, 0}, 0.1, {0, 0, 1})).status, QualityStatus::kJawsCannotClose);
}

TEST(CloseJaws, JawsThatMissTheObject) {
  const TriangleMesh mesh = testing::box(0.05, 0.03, 0.02, 2);
  const SurfaceLocator locator(mesh, computeMeshProperties(mesh));
  // Beside the box.
  const JawClosure beside = closeJaws(locator, makeJaw({0, 0.1, 0}, {1, 0, 0}, 0.2, {0, 0, 1}));
  EXPECT_EQ(beside.status, QualityStatus::kJawsMiss);
  EXPECT_NE(beside.message.find("the jaws miss the object"), std::string::npos) << beside.message;
  // Along the line of the box, but too narrow to reach it: both jaws on one side.
  EXPECT_EQ(closeJaws(locator, makeJaw({0.2, 0, 0}, {1, 0, 0}, 0.1, {0, 0, 1})).status, QualityStatus::kJawsMiss);
  EXPECT_EQ(toString(QualityStatus::kJawsMiss), "jaws_miss");
  EXPECT_EQ(toString(QualityStatus::kJawsCannotClose), "jaws_cannot_close");
}

TEST(CloseJaws, AClosedCylinderAcrossItsDiameter) {
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "closed-cylinder.off").mesh);
  // r = 0.03, 48 sides; a direction through the middle of two opposite sides, at mid-height.
  const double angle = std::numbers::pi / 48.0;
  const Eigen::Vector3d axis(std::cos(angle), std::sin(angle), 0.0);
  const JawClosure c = closeJaws(object.surfaceLocator(), makeJaw({0, 0, 0.005}, axis, 0.08, {0, 0, -1}));
  ASSERT_TRUE(c.ok()) << c.message;
  const double apothem = 0.03 * std::cos(angle);
  for (int k = 0; k < 2; ++k) {
    const Contact& contact = c.contacts[k];
    EXPECT_NEAR(contact.position.z(), 0.005, 1e-15);
    EXPECT_NEAR(contact.position.head<2>().norm(), apothem, 1e-12);       // on the curved surface
    EXPECT_NEAR(std::abs(contact.normal.z()), 0.0, 1e-12);                // a side's normal
    EXPECT_NEAR(contact.normal.dot(axis), k == 0 ? -1.0 : 1.0, 1e-12);    // outward, facing its jaw
  }
  EXPECT_NEAR((c.contacts[0].normal + c.contacts[1].normal).norm(), 0.0, 1e-12);  // antipodal
}

// ---- closing the jaws: against a brute-force ray cast ------------------------------------------

/// t of the ray o + t u through triangle (a, b, c), or NaN (Moller-Trumbore, no tolerance: random
/// rays do not graze).
double crossing(const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = u.cross(e2);
  const double det = e1.dot(p);
  if (det == 0.0) return std::nan("");
  const Eigen::Vector3d s = o - a;
  const double v = s.dot(p) / det;
  const Eigen::Vector3d q = s.cross(e1);
  const double w = u.dot(q) / det;
  if (v < 0.0 || w < 0.0 || v + w > 1.0) return std::nan("");
  return e2.dot(q) / det;
}

struct Reference {
  bool inside = false;
  bool touches = false;
  Eigen::Vector3d position;
};

/// One jaw by brute force: inside when the ray ahead crosses the (closed) surface an odd number
/// of times; else the nearest crossing within the width.
Reference referenceJaw(const TriangleMesh& mesh, const Eigen::Vector3d& start, const Eigen::Vector3d& u, double width) {
  int crossings = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const double s = crossing(start, u, mesh.vertices.row(mesh.triangles(t, 0)).transpose(),
                              mesh.vertices.row(mesh.triangles(t, 1)).transpose(),
                              mesh.vertices.row(mesh.triangles(t, 2)).transpose());
    if (!(s > 0.0)) continue;
    ++crossings;
    nearest = std::min(nearest, s);
  }
  Reference r;
  r.inside = crossings % 2 == 1;
  r.touches = !r.inside && nearest <= width;
  r.position = start + nearest * u;
  return r;
}

TEST(CloseJaws, AgreeWithABruteForceRayCastOnRandomJaws) {
  const std::size_t count = testing::sweepSize("GRASPQ_JAW_SWEEP", 150);
  for (const char* name : {"elephant.off", "knot1.off"}) {
    const TriangleMesh mesh = loadMesh(testing::dataDir() / "meshes" / name).mesh;
    const MeshProperties properties = computeMeshProperties(mesh);
    ASSERT_TRUE(properties.closed) << name;
    const SurfaceLocator locator(mesh, properties);
    const Eigen::Vector3d low = mesh.vertices.colwise().minCoeff(), high = mesh.vertices.colwise().maxCoeff();
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal;
    std::size_t seen[3] = {0, 0, 0};
    for (std::size_t i = 0; i < count; ++i) {
      Eigen::Vector3d center;
      for (int k = 0; k < 3; ++k) center[k] = low[k] + unit(random) * (high[k] - low[k]);
      const Eigen::Vector3d axis = Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
      Eigen::Vector3d t1, t2;
      tangentBasis(axis, t1, t2);
      const double width = (0.2 + 1.2 * unit(random)) * (high - low).norm();
      const JawSpec jaw = makeJaw(center, axis, width, t1);
      const JawClosure c = closeJaws(locator, jaw);
      const auto starts = jawStarts(jaw);
      const Reference r0 = referenceJaw(mesh, starts[0], axis, width);
      const Reference r1 = referenceJaw(mesh, starts[1], -axis, width);
      const std::string at = std::string(name) + " jaw " + std::to_string(i);
      if (r0.inside || r1.inside) {
        EXPECT_EQ(c.status, QualityStatus::kJawsCannotClose) << at;
        ++seen[2];
      } else if (!r0.touches || !r1.touches) {
        EXPECT_EQ(c.status, QualityStatus::kJawsMiss) << at;
        ++seen[1];
      } else {
        ASSERT_TRUE(c.ok()) << at << ": " << c.message;
        EXPECT_NEAR((c.contacts[0].position - r0.position).norm(), 0.0, 1e-12 * width) << at;
        EXPECT_NEAR((c.contacts[1].position - r1.position).norm(), 0.0, 1e-12 * width) << at;
        EXPECT_LT(c.contacts[0].normal.dot(axis), 0.0) << at;
        EXPECT_GT(c.contacts[1].normal.dot(axis), 0.0) << at;
        ++seen[0];
      }
    }
    // The sweep exercises every outcome.
    EXPECT_GT(seen[0], 0u) << name;
    EXPECT_GT(seen[1], 0u) << name;
    EXPECT_GT(seen[2], 0u) << name;
  }
}

// ---- evaluating jaw grasps ----------------------------------------------------------------------

TEST(JawEvaluation, ASoftJawPinchOfTheClosedCylinderIsForceClosure) {
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "closed-cylinder.off").mesh);
  GraspSpec grasp = parseLine(
      R"({"id": "pinch", "jaw": {"center": [0, 0, 0.01], "axis": [0.9978589232386035, 0.06540312923014306, 0],
          "width": 0.08, "approach": [0, 0, -1]}})");
  const EvaluationOptions defaults = defaultEvaluationOptions();
  const GraspEvaluation e = evaluateGrasp(object, grasp, defaults);
  ASSERT_TRUE(e.ok()) << e.error;
  EXPECT_EQ(e.model.contact, ContactModel::kSoft);  // the jaw default
  EXPECT_EQ(e.quality.status, QualityStatus::kOk) << e.quality.message;
  EXPECT_TRUE(e.quality.force_closure);
  EXPECT_GT(e.quality.q1, 0.0);
  EXPECT_GT(e.quality.qows, 0.0);
  ASSERT_EQ(e.contacts.size(), 2u);
  // The same two contacts given as contacts, soft: the same values.
  GraspSpec as_contacts;
  as_contacts.id = "contacts";
  as_contacts.contacts = e.contacts;
  as_contacts.contact_model = ContactModel::kSoft;
  const GraspEvaluation same = evaluateGrasp(object, as_contacts, defaults);
  EXPECT_EQ(same.quality.q1, e.quality.q1);
  EXPECT_EQ(same.quality.qows, e.quality.qows);
  // Hard contacts (named on the grasp line, or by the caller's default) are never force closure.
  grasp.contact_model = ContactModel::kHard;
  EXPECT_EQ(evaluateGrasp(object, grasp, defaults).quality.status, QualityStatus::kNotForceClosure);
  grasp.contact_model.reset();
  EvaluationOptions hard = defaults;
  hard.jaw_contact_model = ContactModel::kHard;
  EXPECT_EQ(evaluateGrasp(object, grasp, hard).quality.status, QualityStatus::kNotForceClosure);
  // The record carries the jaw and the contacts found.
  const nlohmann::ordered_json record = evaluationRecord(e, defaults.metrics);
  EXPECT_EQ(record["contact_model"], "soft");
  EXPECT_EQ(record["jaw"]["width"], 0.08);
  ASSERT_EQ(record["jaw_contacts"].size(), 2u);
  EXPECT_EQ(record["jaw_contacts"][1]["position"][0].get<double>(), e.contacts[1].position.x());
  // ... and reads back as the same jaw grasp, silently.
  const GraspSpec back = parseGrasp(nlohmann::json::parse(record.dump()), "r", "r");
  EXPECT_TRUE(back.warnings.empty());
  EXPECT_EQ(evaluateGrasp(object, back, defaults).quality.q1, e.quality.q1);
}

TEST(JawEvaluation, JawsThatDoNotCloseGetTheirStatusNotAnError) {
  const GraspedObject object(testing::box(0.05, 0.03, 0.02, 2));
  std::vector<GraspSpec> grasps(2);
  grasps[0].id = "miss";
  grasps[0].jaw = makeJaw({0, 1, 0}, {1, 0, 0}, 0.2, {0, 0, 1});
  grasps[1].id = "narrow";
  grasps[1].jaw = makeJaw({0, 0, 0}, {1, 0, 0}, 0.05, {0, 0, 1});
  const std::vector<GraspEvaluation> e = evaluateGrasps(object, grasps, defaultEvaluationOptions(), 2);
  ASSERT_TRUE(e[0].ok());
  EXPECT_EQ(e[0].quality.status, QualityStatus::kJawsMiss);
  EXPECT_EQ(e[1].quality.status, QualityStatus::kJawsCannotClose);
  EXPECT_FALSE(e[1].quality.force_closure);
  const nlohmann::ordered_json record = evaluationRecord(e[1], defaultEvaluationOptions().metrics);
  EXPECT_EQ(record["status"], "jaws_cannot_close");
  EXPECT_EQ(record["q1"], 0.0);
  EXPECT_TRUE(record["jaw_contacts"].empty());
  EXPECT_NE(record["message"].get<std::string>().find("starts inside"), std::string::npos);
}

}  // namespace
}  // namespace graspq
