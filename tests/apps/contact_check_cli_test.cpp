// The contact check and the grasp-line warnings through `graspq eval` (records, stderr, the
// table), and the face OWS model through plan, compare, surface and bench against eval.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli.h"
#include "support/files.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using testing::graspq;
using testing::jsonLines;

class ContactCheckCli : public testing::CliTest {
 protected:
  void SetUp() override {
    testing::CliTest::SetUp();
    directory_ = testing::scratchDirectory("contact-check");
    mesh_ = (directory_ / "box.off").string();
    testing::writeOff(testing::box(0.03, 0.02, 0.015, 2), mesh_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (directory_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path directory_;
  std::string mesh_;
};

// Four force-closure contacts on the 6 x 4 x 3 cm box; `first` replaces the first contact.
std::string graspLine(const std::string& id, const std::string& first, const std::string& extra = "") {
  return R"({"id": ")" + id + R"(", )" + extra + R"("contacts": [)" + first +
         R"(, {"position": [-0.03, -0.003, 0.002], "normal": [-1, 0, 0]},
             {"position": [0.005, 0.02, -0.004], "normal": [0, 1, 0]},
             {"position": [-0.002, -0.02, 0.006], "normal": [0, -1, 0]}]})";
}

std::string oneLine(std::string text) {
  std::erase(text, '\n');
  return text + "\n";
}

constexpr const char* kGood = R"({"position": [0.03, 0.004, 0.001], "normal": [1, 0, 0]})";

TEST_F(ContactCheckCli, InwardNormalIsAnErrorRecordTheRestIsEvaluated) {
  const std::string grasps = write(
      "inward.jsonl",
      oneLine(graspLine("good", kGood)) +
          oneLine(graspLine("inward", R"({"position": [0.03, 0.004, 0.001], "normal": [-1, 0, 0]})")) +
          oneLine(graspLine("tilted", R"({"position": [0.03, 0.004, 0.001], "normal": [0.7071067811865476, 0.7071067811865476, 0]})")) +
          oneLine(graspLine("far", R"({"position": [0.0378, 0.004, 0.001], "normal": [1, 0, 0]})")) +
          oneLine(graspLine("snapped", R"({"position": [0.5, 0.004, 0.001]})")) +
          oneLine(graspLine("typo", kGood, R"("fricton": 0.9, "zzzz": 1, )")));
  const testing::CliRun run = graspq("eval --mesh " + mesh_ + " --grasps " + grasps);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  const std::vector<nlohmann::json> records = jsonLines(run.out);
  ASSERT_EQ(records.size(), 6u) << run.out;
  EXPECT_EQ(records[0]["status"], "ok");
  EXPECT_FALSE(records[0].contains("warnings"));
  EXPECT_EQ(records[1]["status"], "error");
  const std::string message = records[1]["message"];
  EXPECT_NE(message.find("grasp inward: contact 0: "), std::string::npos) << message;
  EXPECT_NE(message.find("180.0 degrees"), std::string::npos) << message;
  for (std::size_t i = 2; i < records.size(); ++i) {
    EXPECT_EQ(records[i]["status"], "ok") << records[i];
    ASSERT_TRUE(records[i].contains("warnings")) << records[i];
  }
  EXPECT_NE(records[2]["warnings"][0].get<std::string>().find("45.0 degrees"), std::string::npos);
  // 10% of the 78 mm diagonal off the face x = 0.03
  EXPECT_NE(records[3]["warnings"][0].get<std::string>().find("contact 0: position is 0.0078"), std::string::npos)
      << records[3]["warnings"];
  EXPECT_TRUE(records[4].contains("snapped"));
  EXPECT_NE(records[4]["warnings"][0].get<std::string>().find("given without a normal, moved 0.47"), std::string::npos)
      << records[4]["warnings"];
  ASSERT_EQ(records[5]["warnings"].size(), 2u);
  EXPECT_EQ(records[5]["warnings"][0], grasps + R"(:6: unknown key "fricton" ignored (did you mean "friction"?))");
  EXPECT_EQ(records[5]["warnings"][1], grasps + R"(:6: unknown key "zzzz" ignored)");
  EXPECT_EQ(records[5]["friction"], 0.5);  // the typo is not read as friction
  // Every warning on stderr too.
  EXPECT_NE(run.err.find("graspq: warning: grasp tilted: contact 0: normal is 45.0 degrees"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("did you mean \"friction\""), std::string::npos) << run.err;

  // Wider tolerances silence the check's warnings, not the file's.
  const testing::CliRun wide =
      graspq("eval --mesh " + mesh_ + " --grasps " + grasps + " --normal-tolerance-deg 50 --distance-tolerance 1");
  const std::vector<nlohmann::json> relaxed = jsonLines(wide.out);
  ASSERT_EQ(relaxed.size(), 6u);
  for (std::size_t i : {2u, 3u, 4u}) EXPECT_FALSE(relaxed[i].contains("warnings")) << relaxed[i];
  EXPECT_TRUE(relaxed[5].contains("warnings"));
  EXPECT_EQ(graspq("eval --mesh " + mesh_ + " --grasps " + grasps + " --normal-tolerance-deg 95").exit_code, 1);

  // The table marks the snapped and warned grasps, and says what the marks mean.
  const testing::CliRun table = graspq("eval --mesh " + mesh_ + " --grasps " + grasps + " --format table");
  EXPECT_NE(table.out.find("notes"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("snapped, 1 warning"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("2 warnings"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("\nsnapped: contacts without a normal"), std::string::npos) << table.out;
  // A clean table has no notes column.
  const std::string clean = write("clean.jsonl", oneLine(graspLine("good", kGood)));
  EXPECT_EQ(graspq("eval --mesh " + mesh_ + " --grasps " + clean + " --format table").out.find("notes"),
            std::string::npos);
}

TEST_F(ContactCheckCli, ManyWarningsAreCollapsed) {
  std::string text;
  for (int i = 0; i < 25; ++i) text += oneLine(graspLine(std::to_string(i), kGood, R"("fricton": 0.9, )"));
  const testing::CliRun run = graspq("eval --mesh " + mesh_ + " --grasps " + write("many.jsonl", text));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(jsonLines(run.out).size(), 25u);
  std::size_t lines = 0;
  for (std::size_t at = run.err.find("fricton"); at != std::string::npos; at = run.err.find("fricton", at + 1)) ++lines;
  EXPECT_EQ(lines, 10u) << run.err;
  EXPECT_NE(run.err.find("15 more warnings about grasps not shown (25 in all"), std::string::npos) << run.err;
}

TEST_F(ContactCheckCli, FaceModelThroughPlanCompareAndSurfaceEqualsEval) {
  const testing::CliRun plan =
      graspq("plan --mesh " + mesh_ + " --contacts 4 --samples 150 --top 10 --threads 1 --ows-model face");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const std::vector<nlohmann::json> planned = jsonLines(plan.out);
  ASSERT_GE(planned.size(), 2u) << plan.out;
  for (const nlohmann::json& r : planned) EXPECT_EQ(r["ows_model"], "face");
  const std::string grasps = write("planned.jsonl", plan.out);
  // Plan records read back without a warning about their own keys.
  const testing::CliRun eval = graspq("eval --mesh " + mesh_ + " --grasps " + grasps + " --ows-model face");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_EQ(eval.err.find("warning"), std::string::npos) << eval.err;
  const std::vector<nlohmann::json> evaluated = jsonLines(eval.out);
  ASSERT_EQ(evaluated.size(), planned.size());
  const testing::CliRun vertex = graspq("eval --mesh " + mesh_ + " --grasps " + grasps);
  const std::vector<nlohmann::json> by_vertex = jsonLines(vertex.out);
  bool models_differ = false;
  for (std::size_t i = 0; i < planned.size(); ++i) {
    EXPECT_NEAR(evaluated[i]["qows"].get<double>(), planned[i]["qows"].get<double>(), 1e-12);
    EXPECT_NEAR(evaluated[i]["q1"].get<double>(), planned[i]["q1"].get<double>(), 1e-12);
    models_differ |= std::abs(by_vertex[i]["qows"].get<double>() - evaluated[i]["qows"].get<double>()) > 1e-6;
  }
  EXPECT_TRUE(models_differ) << "the test cannot tell the models apart";

  const testing::CliRun surface = graspq("surface --mesh " + mesh_ + " --grasp " + grasps + " --directions 42 --ply " +
                                         (directory_ / "s.ply").string() + " --ows-model face");
  ASSERT_EQ(surface.exit_code, 0) << surface.err;
  const nlohmann::json report = nlohmann::json::parse(surface.out);
  EXPECT_EQ(report["ows_model"], "face");
  EXPECT_NEAR(report["q_ows"].get<double>(), evaluated[0]["qows"].get<double>(), 1e-12);

  const testing::CliRun compare = graspq("compare --mesh " + mesh_ + " --grasps " + grasps + " --ows-model face");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  const nlohmann::json summary = nlohmann::json::parse(compare.out);
  EXPECT_EQ(summary["ows_model"], "face");
  ASSERT_FALSE(summary["top_pairs"].empty()) << compare.out;
  for (const char* side : {"preferred_by_q1", "preferred_by_qows"}) {
    const nlohmann::json& g = summary["top_pairs"][0][side];
    const auto same = std::find_if(evaluated.begin(), evaluated.end(), [&](const nlohmann::json& e) { return e["id"] == g["id"]; });
    ASSERT_NE(same, evaluated.end());
    EXPECT_NEAR(g["qows"].get<double>(), (*same)["qows"].get<double>(), 1e-12);
  }
}

TEST_F(ContactCheckCli, BenchTimesBothModelsAgainstTheirOwnReference) {
  const std::string json = (directory_ / "bench.json").string();
  const testing::CliRun run = graspq("bench --mesh " + mesh_ +
                                     " --grasps 4 --methods brute,support,pqh --no-setup --ows-model vertex,face --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json report = nlohmann::json::parse(testing::readFile(json));
  const nlohmann::json& methods = report["methods"];
  for (const char* name : {"brute", "support", "brute/face", "support/face", "pqh"}) {
    ASSERT_TRUE(methods.contains(name)) << name << ": " << methods.dump();
    EXPECT_LT(methods[name]["max_rel_diff"].get<double>(), 1e-9) << name;
  }
  EXPECT_FALSE(methods.contains("pqh/face"));  // Q1 does not depend on the OWS
  EXPECT_NE(run.out.find("support/face"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace graspq
