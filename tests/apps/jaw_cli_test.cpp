// Jaw grasps on the command line: plan --gripper jaw, and eval reading its output back.
#include <gtest/gtest.h>

#include <fstream>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "support/cli.h"
#include "support/files.h"
#include "support/paths.h"

namespace graspq {
namespace {

using testing::CliRun;
using testing::graspq;

class JawCli : public testing::CliTest {};

std::string cylinderPath() { return (testing::dataDir() / "meshes" / "closed-cylinder.off").string(); }

std::string writeLines(const std::string& name, const std::string& text) {
  const auto path = testing::scratchDirectory("jaw-cli") / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST_F(JawCli, PlannedJawGraspsEvaluateBackToTheSameValues) {
  const CliRun plan = graspq("plan --mesh " + cylinderPath() + " --gripper jaw --max-width 0.1 --samples 40 --top 6 --threads 2");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_EQ(plan.err.find("never give force closure"), std::string::npos) << plan.err;
  EXPECT_NE(plan.err.find("candidates of jaws (antipodal)"), std::string::npos) << plan.err;
  const std::vector<nlohmann::json> planned = testing::jsonLines(plan.out);
  ASSERT_EQ(planned.size(), 6u) << plan.err;  // soft jaw pinches are force closure
  // No --torsional-friction: 1% of the object's rho, written in every line.
  const double gamma = 0.01 * GraspedObject(loadMesh(cylinderPath()).mesh).properties().rho;
  for (const nlohmann::json& r : planned) {
    EXPECT_EQ(r["torsional_friction"].get<double>(), gamma) << r.dump();
    ASSERT_TRUE(r.contains("jaw")) << r.dump();
    EXPECT_FALSE(r.contains("contacts")) << r.dump();
    EXPECT_EQ(r["contact_model"], "soft");
    EXPECT_EQ(r["status"], "ok");
    EXPECT_LE(r["jaw"]["width"].get<double>(), 0.1);
    ASSERT_EQ(r["jaw_contacts"].size(), 2u);
    const Eigen::Vector3d axis(r["jaw"]["axis"][0], r["jaw"]["axis"][1], r["jaw"]["axis"][2]);
    const Eigen::Vector3d approach(r["jaw"]["approach"][0], r["jaw"]["approach"][1], r["jaw"]["approach"][2]);
    EXPECT_NEAR(axis.norm(), 1.0, 1e-15);
    EXPECT_NEAR(axis.dot(approach), 0.0, 1e-15);
  }
  const std::string file = writeLines("planned.jsonl", plan.out);
  // eval with no contact-model flag: the jaw lines name theirs.
  const CliRun eval = graspq("eval --mesh " + cylinderPath() + " --grasps " + file);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_EQ(eval.err.find("warning"), std::string::npos) << eval.err;  // the records read back silently
  const std::vector<nlohmann::json> records = testing::jsonLines(eval.out);
  ASSERT_EQ(records.size(), planned.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    SCOPED_TRACE(planned[i]["id"].get<std::string>());
    EXPECT_EQ(records[i]["q1"], planned[i]["q1"]);
    EXPECT_EQ(records[i]["qows"], planned[i]["qows"]);
    EXPECT_EQ(records[i]["jaw"], planned[i]["jaw"]);
    EXPECT_EQ(records[i]["jaw_contacts"], planned[i]["jaw_contacts"]);
    EXPECT_EQ(records[i]["contact_model"], "soft");
    EXPECT_EQ(records[i]["torsional_friction"].get<double>(), gamma);
  }
  // The same ranking for any thread count, and from the same seed.
  const CliRun one = graspq("plan --mesh " + cylinderPath() + " --gripper jaw --max-width 0.1 --samples 40 --top 6 --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::vector<nlohmann::json> again = testing::jsonLines(one.out);
  ASSERT_EQ(again.size(), planned.size());
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i]["jaw"], planned[i]["jaw"]);
}

TEST_F(JawCli, EvalReportsJawsThatDoNotCloseAndTheContactModelFlagOverridesTheSoftDefault) {
  const std::string file = writeLines(
      "jaws.jsonl",
      R"({"id": "pinch", "jaw": {"center": [0, 0, 0], "axis": [0.9978589232386035, 0.06540312923014306, 0], "width": 0.08, "approach": [0, 0, 1]}})"
      "\n"
      R"({"id": "miss", "jaw": {"center": [0, 0.2, 0], "axis": [1, 0, 0], "width": 0.08, "approach": [0, 0, 1]}})"
      "\n"
      R"({"id": "narrow", "jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "width": 0.05, "approach": [0, 0, 1]}})"
      "\n"
      R"({"id": "both", "jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "width": 0.05, "approach": [0, 0, 1]}, "contacts": []})"
      "\n");
  const CliRun run = graspq("eval --mesh " + cylinderPath() + " --grasps " + file);
  EXPECT_EQ(run.exit_code, 2) << run.err;  // the malformed line
  const std::vector<nlohmann::json> r = testing::jsonLines(run.out);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0]["status"], "ok");
  EXPECT_EQ(r[0]["contact_model"], "soft");
  EXPECT_EQ(r[1]["status"], "jaws_miss");
  EXPECT_EQ(r[2]["status"], "jaws_cannot_close");
  EXPECT_EQ(r[2]["q1"], 0.0);
  EXPECT_EQ(r[3]["status"], "error");
  EXPECT_NE(r[3]["message"].get<std::string>().find("not both"), std::string::npos);
  const CliRun table = graspq("eval --mesh " + cylinderPath() + " --grasps " + file + " --format table");
  EXPECT_NE(table.out.find("jaws_cannot_close"), std::string::npos) << table.out;
  // A named model applies to jaw grasps too.
  const CliRun hard = graspq("eval --mesh " + cylinderPath() + " --grasps " + file + " --contact-model hard");
  const std::vector<nlohmann::json> h = testing::jsonLines(hard.out);
  ASSERT_EQ(h.size(), 4u);
  EXPECT_EQ(h[0]["status"], "not_force_closure");
  EXPECT_EQ(h[0]["contact_model"], "hard");  // so that the record reads back the same
}

TEST_F(JawCli, SurfaceAnalysesAJawGraspAtTheContactsItsJawsCloseOn) {
  const std::string file = writeLines(
      "surface-jaws.jsonl",
      R"({"id": "pinch", "jaw": {"center": [0, 0, 0], "axis": [0.9978589232386035, 0.06540312923014306, 0], "width": 0.08, "approach": [0, 0, 1]}})"
      "\n"
      R"({"id": "miss", "jaw": {"center": [0, 0.2, 0], "axis": [1, 0, 0], "width": 0.08, "approach": [0, 0, 1]}})"
      "\n");
  const CliRun eval = graspq("eval --mesh " + cylinderPath() + " --grasps " + file);
  const std::vector<nlohmann::json> records = testing::jsonLines(eval.out);
  ASSERT_EQ(records.size(), 2u) << eval.err;
  const std::string ply = (testing::scratchDirectory("jaw-cli") / "pinch.ply").string();
  const CliRun run =
      graspq("surface --mesh " + cylinderPath() + " --grasp " + file + " --id pinch --directions 162 --ply " + ply);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["status"], "ok");
  EXPECT_EQ(out["contact_model"], "soft");  // the jaw default
  EXPECT_EQ(out["q_ows"], records[0]["qows"]);  // the grasp eval evaluates
  // A named model applies to the jaws too, as in eval (a hard pinch is not force closure), and
  // compare reads the flag the same way.
  const CliRun hard = graspq("surface --mesh " + cylinderPath() + " --grasp " + file +
                             " --id pinch --directions 162 --contact-model hard --ply " + ply);
  EXPECT_EQ(hard.exit_code, 2) << hard.err;
  EXPECT_EQ(nlohmann::json::parse(hard.out)["status"], "not_force_closure") << hard.out;
  const std::string pinches = writeLines(
      "compare-jaws.jsonl",
      R"({"id": "a", "jaw": {"center": [0, 0, 0], "axis": [0.9978589232386035, 0.06540312923014306, 0], "width": 0.08, "approach": [0, 0, 1]}})"
      "\n"
      R"({"id": "b", "jaw": {"center": [0, 0, 0], "axis": [-0.06540312923014306, 0.9978589232386035, 0], "width": 0.08, "approach": [0, 0, 1]}})"
      "\n");
  const nlohmann::json soft = nlohmann::json::parse(graspq("compare --mesh " + cylinderPath() + " --grasps " + pinches).out);
  const nlohmann::json named =
      nlohmann::json::parse(graspq("compare --mesh " + cylinderPath() + " --grasps " + pinches + " --contact-model hard").out);
  EXPECT_EQ(soft["force_closure"], 2) << soft.dump(2);
  EXPECT_EQ(named["force_closure"], 0) << named.dump(2);
  const CliRun miss =
      graspq("surface --mesh " + cylinderPath() + " --grasp " + file + " --id miss --directions 162 --ply " + ply);
  EXPECT_EQ(miss.exit_code, 1);
  EXPECT_NE(miss.err.find("grasp miss: jaws_miss"), std::string::npos) << miss.err;
}

TEST_F(JawCli, BadJawPlanArgumentsGiveOneLineErrors) {
  const std::string mesh = " --mesh " + cylinderPath();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--gripper jaw", "--gripper jaw needs --max-width"},
      {"--gripper jaw --max-width -1", "--gripper jaw needs --max-width"},
      {"--gripper jaw --max-width 0.1 --contacts 3", "--gripper jaw grasps with 2 contacts"},
      {"--samples 5", "--contacts is required"},
  };
  for (const auto& [arguments, expected] : cases) {
    SCOPED_TRACE(arguments);
    const CliRun run = graspq("plan" + mesh + " " + arguments);
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
  }
}

}  // namespace
}  // namespace graspq
