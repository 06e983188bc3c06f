// --contact-model and --torsional-friction in every subcommand that evaluates grasps (eval, plan,
// compare, surface, view, bench), defined once (apps/graspq/cli_common.cpp), and the check of
// docs/peers.md: a soft-finger antipodal pinch of data/meshes/closed-cylinder.off is force closure.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "support/cli.h"
#include "support/files.h"
#include "support/paths.h"

namespace graspq {
namespace {

using testing::CliRun;
using testing::graspq;
using testing::jsonLines;

class ContactModelCli : public testing::CliTest {};

std::filesystem::path temporary(const std::string& what) {
  static const std::filesystem::path directory = testing::scratchDirectory("contact-model-cli");
  static int calls = 0;
  return directory / (std::to_string(++calls) + "-" + what);
}

std::string cylinderMeshOption() { return " --mesh " + (testing::dataDir() / "meshes" / "closed-cylinder.off").string(); }

// Two fingers on opposite sides of the cylinder (radius 0.03, axis z), through its axis.
constexpr const char* kPinch =
    R"({"id": "pinch", "contacts": [{"position": [0.03, 0, 0], "normal": [1, 0, 0]}, )"
    R"({"position": [-0.03, 0, 0], "normal": [-1, 0, 0]}]})";
constexpr const char* kPinchY =
    R"({"id": "pinch-y", "contacts": [{"position": [0, 0.03, 0.01], "normal": [0, 1, 0]}, )"
    R"({"position": [0, -0.03, 0.01], "normal": [0, -1, 0]}]})";

std::string writeGrasps(const std::string& lines, const std::string& name) {
  const auto path = temporary(name);
  std::ofstream(path) << lines;
  return path.string();
}

TEST_F(ContactModelCli, SoftAntipodalPinchOfTheClosedCylinderIsForceClosure) {
  const std::string grasps = " --grasps " + writeGrasps(std::string(kPinch) + "\n", "pinch.jsonl");
  const CliRun hard = graspq("eval" + cylinderMeshOption() + grasps);
  ASSERT_EQ(hard.exit_code, 0) << hard.err;
  const nlohmann::json h = jsonLines(hard.out).at(0);
  EXPECT_FALSE(h["force_closure"].get<bool>());
  EXPECT_EQ(h["status"], "not_force_closure");
  EXPECT_FALSE(h.contains("contact_model")) << "hard is the default and is not written";

  for (const std::string method : {"support", "brute", "pqh"}) {
    SCOPED_TRACE(method);
    const CliRun soft =
        graspq("eval" + cylinderMeshOption() + grasps + " --method " + method + " --contact-model soft --torsional-friction 0.005");
    ASSERT_EQ(soft.exit_code, 0) << soft.err;
    const nlohmann::json s = jsonLines(soft.out).at(0);
    EXPECT_TRUE(s["force_closure"].get<bool>()) << soft.out;
    EXPECT_EQ(s["status"], "ok");
    EXPECT_GT(s["q1"].get<double>(), 0.0);
    EXPECT_EQ(s["contact_model"], "soft");
    EXPECT_EQ(s["torsional_friction"].get<double>(), 0.005);
  }
  // The grasp line's own model gives the same record values as the flags.
  const std::string own = writeGrasps(
      R"({"id": "pinch", "contact_model": "soft", "torsional_friction": 0.005, "contacts": [{"position": [0.03, 0, 0], "normal": [1, 0, 0]}, {"position": [-0.03, 0, 0], "normal": [-1, 0, 0]}]})"
      "\n",
      "own.jsonl");
  const CliRun by_line = graspq("eval" + cylinderMeshOption() + " --grasps " + own);
  const CliRun by_flag = graspq("eval" + cylinderMeshOption() + grasps + " --contact-model soft --torsional-friction 0.005");
  ASSERT_EQ(by_line.exit_code, 0) << by_line.err;
  EXPECT_EQ(jsonLines(by_line.out).at(0)["q1"], jsonLines(by_flag.out).at(0)["q1"]);
  EXPECT_EQ(jsonLines(by_line.out).at(0)["qows"], jsonLines(by_flag.out).at(0)["qows"]);
  // Torsion is what closes it: gamma = 0 leaves the two hard contacts.
  const CliRun none = graspq("eval" + cylinderMeshOption() + grasps + " --contact-model soft --torsional-friction 0");
  EXPECT_FALSE(jsonLines(none.out).at(0)["force_closure"].get<bool>());
}

TEST_F(ContactModelCli, SurfaceAndCompareTakeTheContactModel) {
  const std::string one = writeGrasps(std::string(kPinch) + "\n", "surface.jsonl");
  const std::string ply = temporary("pinch.ply").string();
  const CliRun hard = graspq("surface" + cylinderMeshOption() + " --grasp " + one + " --directions 162 --ply " + ply);
  EXPECT_EQ(hard.exit_code, 2) << "a hard pinch is not force closure: no surface";
  const CliRun soft = graspq("surface" + cylinderMeshOption() + " --grasp " + one +
                             " --directions 162 --contact-model soft --torsional-friction 0.005 --ply " + ply);
  ASSERT_EQ(soft.exit_code, 0) << soft.err;
  const nlohmann::json report = nlohmann::json::parse(soft.out);
  EXPECT_TRUE(report["force_closure"].get<bool>());
  EXPECT_EQ(report["contact_model"], "soft");
  EXPECT_TRUE(std::filesystem::exists(ply));
  // Its Q_OWS is eval's (the disturbance cones are keyed by the contact model too).
  const CliRun eval =
      graspq("eval" + cylinderMeshOption() + " --grasps " + one + " --contact-model soft --torsional-friction 0.005");
  const double qows = jsonLines(eval.out).at(0)["qows"].get<double>();
  EXPECT_NEAR(report["q_ows"].get<double>(), qows, 1e-9 * qows);

  const std::string two = writeGrasps(std::string(kPinch) + "\n" + kPinchY + "\n", "compare.jsonl");
  const CliRun compare_hard = graspq("compare" + cylinderMeshOption() + " --grasps " + two);
  ASSERT_EQ(compare_hard.exit_code, 0) << compare_hard.err;
  EXPECT_EQ(nlohmann::json::parse(compare_hard.out)["force_closure"], 0);
  const CliRun compare_soft =
      graspq("compare" + cylinderMeshOption() + " --grasps " + two + " --contact-model soft --torsional-friction 0.005");
  ASSERT_EQ(compare_soft.exit_code, 0) << compare_soft.err;
  const nlohmann::json c = nlohmann::json::parse(compare_soft.out);
  EXPECT_EQ(c["force_closure"], 2);
  EXPECT_EQ(c["contact_model"], "soft");
  EXPECT_EQ(c["numerical_failures"], 0);
}

TEST_F(ContactModelCli, PlanRanksSoftPinchesAndItsRecordsReadBack) {
  const std::string plan =
      "plan" + cylinderMeshOption() + " --contacts 2 --sampler antipodal --samples 40 --top 3 --threads 1 --metric q1";
  const CliRun hard = graspq(plan);
  ASSERT_EQ(hard.exit_code, 0) << hard.err;
  EXPECT_TRUE(jsonLines(hard.out).empty()) << "two hard contacts are never force closure";
  EXPECT_NE(hard.err.find("never give force closure"), std::string::npos) << hard.err;
  const CliRun soft = graspq(plan + " --contact-model soft --torsional-friction 0.005");
  ASSERT_EQ(soft.exit_code, 0) << soft.err;
  EXPECT_EQ(soft.err.find("never give force closure"), std::string::npos) << soft.err;
  const std::vector<nlohmann::json> ranking = jsonLines(soft.out);
  ASSERT_EQ(ranking.size(), 3u) << soft.err;
  std::string lines;
  for (const nlohmann::json& r : ranking) {
    EXPECT_EQ(r["contact_model"], "soft");
    EXPECT_EQ(r["torsional_friction"].get<double>(), 0.005);
    EXPECT_GT(r["q1"].get<double>(), 0.0);
    lines += r.dump() + "\n";
  }
  // A ranked line fed back to eval (default flags: hard) is evaluated as it was planned.
  const CliRun again = graspq("eval" + cylinderMeshOption() + " --grasps " + writeGrasps(lines, "ranked.jsonl"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const std::vector<nlohmann::json> records = jsonLines(again.out);
  ASSERT_EQ(records.size(), ranking.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i]["q1"], ranking[i]["q1"]);
    EXPECT_EQ(records[i]["qows"], ranking[i]["qows"]);
  }
}

TEST_F(ContactModelCli, WithoutTorsionalFrictionGammaIsOnePercentOfRhoInEverySubcommand) {
  const double gamma = 0.01 * GraspedObject(loadMesh(testing::dataDir() / "meshes" / "closed-cylinder.off").mesh).properties().rho;
  const std::string grasps = " --grasps " + writeGrasps(std::string(kPinch) + "\n", "pinch-default.jsonl");
  const CliRun eval = graspq("eval" + cylinderMeshOption() + grasps + " --contact-model soft");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const nlohmann::json record = jsonLines(eval.out).at(0);
  EXPECT_EQ(record["torsional_friction"].get<double>(), gamma);
  EXPECT_TRUE(record["force_closure"].get<bool>());
  // The same as giving it.
  std::ostringstream given;
  given.precision(17);
  given << gamma;
  const CliRun by_flag = graspq("eval" + cylinderMeshOption() + grasps + " --contact-model soft --torsional-friction " + given.str());
  EXPECT_EQ(jsonLines(by_flag.out).at(0)["q1"], record["q1"]);
  EXPECT_EQ(jsonLines(by_flag.out).at(0)["qows"], record["qows"]);
  const CliRun compare = graspq("compare" + cylinderMeshOption() + grasps + " --contact-model soft");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_EQ(nlohmann::json::parse(compare.out)["torsional_friction"].get<double>(), gamma) << compare.out;
  const CliRun surface = graspq("surface" + cylinderMeshOption() + " --grasp " + writeGrasps(std::string(kPinch) + "\n", "pinch-surface.jsonl") +
                                " --directions 42 --contact-model soft --ply " + temporary("default.ply").string());
  ASSERT_EQ(surface.exit_code, 0) << surface.err;
  const nlohmann::json s = nlohmann::json::parse(surface.out);
  EXPECT_EQ(s["torsional_friction"].get<double>(), gamma);
  EXPECT_NEAR(s["q_ows"].get<double>(), record["qows"].get<double>(), 1e-9 * record["qows"].get<double>());
  const auto json = temporary("bench-default.json");
  const CliRun bench = graspq("bench" + cylinderMeshOption() +
                              " --grasps 2 --contacts 3 --methods support --no-setup --contact-model soft --json " + json.string());
  ASSERT_EQ(bench.exit_code, 0) << bench.err;
  EXPECT_EQ(nlohmann::json::parse(testing::readFile(json))["torsional_friction"].get<double>(), gamma);
}

TEST_F(ContactModelCli, PlanRanksByThePeersMetrics) {
  const std::string plan = "plan" + cylinderMeshOption() + " --contacts 4 --samples 30 --top 5 --threads 1 --seed 3";
  for (const std::string metric : {"msv", "isotropy", "volume"}) {
    SCOPED_TRACE(metric);
    const CliRun run = graspq(plan + " --metric " + metric);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::vector<nlohmann::json> ranking = jsonLines(run.out);
    ASSERT_GE(ranking.size(), 2u) << run.err;
    std::string lines;
    for (std::size_t r = 0; r < ranking.size(); ++r) {
      ASSERT_TRUE(ranking[r].contains(metric)) << ranking[r].dump();
      EXPECT_GT(ranking[r][metric].get<double>(), 0.0);
      if (r > 0) {
        EXPECT_GE(ranking[r - 1][metric].get<double>(), ranking[r][metric].get<double>());
      }
      lines += ranking[r].dump() + "\n";
    }
    // eval reproduces the ranked value.
    const CliRun again = graspq("eval" + cylinderMeshOption() + " --metric q1,qows," + metric + " --grasps " +
                                writeGrasps(lines, "ranked-" + metric + ".jsonl"));
    ASSERT_EQ(again.exit_code, 0) << again.err;
    const std::vector<nlohmann::json> records = jsonLines(again.out);
    for (std::size_t r = 0; r < records.size(); ++r) EXPECT_EQ(records[r][metric], ranking[r][metric]);
  }
  const CliRun bad = graspq(plan + " --metric resistance");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("unknown ranking metric 'resistance'"), std::string::npos) << bad.err;
}

TEST_F(ContactModelCli, BenchTimesEachContactModelOnTheSameGrasps) {
  const auto json = temporary("bench.json");
  const CliRun run = graspq("bench" + cylinderMeshOption() +
                            " --grasps 4 --contacts 3 --methods support,pqh,brute --no-setup --contact-model hard,soft "
                            "--torsional-friction 0.005 --json " + json.string());
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json report = nlohmann::json::parse(testing::readFile(json));
  EXPECT_TRUE(report["exact_methods_agree"].get<bool>());
  for (const std::string name : {"support/hard", "support/soft", "pqh/hard", "pqh/soft", "brute/soft"}) {
    ASSERT_TRUE(report["methods"].contains(name)) << name << "\n" << run.out;
  }
  EXPECT_EQ(report["methods"]["support/soft"]["contact_model"], "soft");
  EXPECT_GT(report["methods"]["support/soft"]["median_time_ratio_to_hard"].get<double>(), 0.0);
  EXPECT_EQ(report["methods"]["support/hard"]["median_time_ratio_to_hard"].get<double>(), 1.0);
  EXPECT_NE(run.out.find("t_over_hard"), std::string::npos) << run.out;
  const CliRun bad = graspq("bench" + cylinderMeshOption() + " --grasps 1 --no-setup --contact-model hard,sticky");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("unknown contact model 'sticky'"), std::string::npos) << bad.err;
}

TEST_F(ContactModelCli, TheFlagsReadTheSameInEverySubcommand) {
  for (const std::string command : {"eval", "plan", "compare", "surface", "view", "bench"}) {
    SCOPED_TRACE(command);
    const CliRun help = graspq(command + " --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("--contact-model"), std::string::npos);
    EXPECT_NE(help.out.find("--torsional-friction"), std::string::npos);
    EXPECT_NE(help.out.find("frictionless (normal force only; --friction 0 allowed)"), std::string::npos) << help.out;
  }
  // A bad value is refused before anything is read.
  const std::string pinch = writeGrasps(std::string(kPinch) + "\n", "bad.jsonl");
  const std::vector<std::string> commands = {"eval --grasps " + pinch, "plan --contacts 2", "compare --grasps " + pinch,
                                             "surface --ply x.ply --grasp " + pinch};
  for (const std::string& command : commands) {
    SCOPED_TRACE(command);
    const CliRun run = graspq(command + cylinderMeshOption() + " --contact-model sticky");
    EXPECT_NE(run.exit_code, 0);
    EXPECT_NE(run.err.find("sticky"), std::string::npos) << run.err;
    const CliRun negative = graspq(command + cylinderMeshOption() + " --contact-model soft --torsional-friction -1");
    EXPECT_EQ(negative.exit_code, 1) << negative.err;
    EXPECT_NE(negative.err.find("torsional friction must be finite and >= 0"), std::string::npos) << negative.err;
  }
}

TEST_F(ContactModelCli, ViewShowsEachGraspsContactModel) {
  const std::string grasps = writeGrasps(std::string(kPinch) + "\n", "view.jsonl");
  const auto page = temporary("view.html");
  const CliRun run = graspq("view" + cylinderMeshOption() + " --grasps " + grasps + " --contact-model frictionless --friction 0 --out " +
                            page.string());
  if (run.exit_code == 1 && run.err.find("viewer") != std::string::npos) GTEST_SKIP() << run.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string html = testing::readFile(page);
  EXPECT_NE(html.find("\"contact_model\":\"frictionless\""), std::string::npos);
}

}  // namespace
}  // namespace graspq
