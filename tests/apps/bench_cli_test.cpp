// graspq bench, run as a user runs it: every method on the same sampled grasps, checked to agree.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.h"
#include "support/paths.h"

namespace graspq {
namespace {

using testing::example;
using testing::runCli;

class BenchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::cliPath().empty()) GTEST_SKIP() << "graspq executable not built (GRASPQ_BUILD_APPS=OFF)";
    directory_ = std::filesystem::temp_directory_path() / ("graspq-bench-" + std::to_string(getpid()));
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }
  std::string path(const std::string& name) const { return (directory_ / name).string(); }
  std::filesystem::path directory_;
};

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST_F(BenchCli, EveryMethodOnTheSameGraspsAgreesAndIsReported) {
  const std::string json = path("summary.json"), csv = path("rows.csv");
  const auto run = runCli("bench --mesh " + example("ellipsoid.off") +
                          " --grasps 4 --methods brute,paper,support,qhull-q1,pqh,support-q1,ellipsoid-qhull,ellipsoid-partial"
                          " --no-setup --seed 3 --json " + json + " --csv " + csv);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("x_brute"), std::string::npos) << run.out;
  const nlohmann::json summary = readJson(json);
  EXPECT_EQ(summary["grasps"], 4);
  EXPECT_TRUE(summary["exact_methods_agree"].get<bool>());
  EXPECT_FALSE(summary.contains("setup"));
  for (const char* label : {"brute", "paper", "support", "qhull-q1", "pqh", "support-q1", "ellipsoid-qhull", "ellipsoid-partial"}) {
    SCOPED_TRACE(label);
    ASSERT_TRUE(summary["methods"].contains(label));
    const auto& m = summary["methods"][label];
    EXPECT_GT(m["median_us"].get<double>(), 0.0);
    EXPECT_GE(m["p90_us"].get<double>(), m["median_us"].get<double>());
    EXPECT_LE(m["max_rel_diff"].get<double>(), 1e-9);
    EXPECT_GT(m["median_facets"].get<double>(), 0.0);
  }
  EXPECT_DOUBLE_EQ(summary["methods"]["brute"]["median_speedup_vs_brute"].get<double>(), 1.0);
  // One CSV row per grasp and method, with the values the methods agreed on.
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "grasp,method,time_us,facets_built,force_closure,q1,qows,qellipsoid,status");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_NE(line.find(",1,"), std::string::npos) << "every sampled grasp is force closure: " << line;
  }
  EXPECT_EQ(rows, 4 * 8);
}

TEST_F(BenchCli, SameSeedSameGraspsWhateverTheThreads) {
  auto values = [&](int threads) {
    const std::string csv = path("threads-" + std::to_string(threads) + ".csv");  // (not "t" + ...: GCC 12 -Wrestrict)
    const auto run = runCli("bench --mesh " + example("ellipsoid.off") + " --grasps 6 --methods support --no-setup --seed 9"
                            " --threads " + std::to_string(threads) + " --csv " + csv);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    std::ifstream in(csv);
    std::vector<std::string> qows;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) qows.push_back(line.substr(line.find(",1,")));  // from force_closure on
    return qows;
  };
  const auto one = values(1), two = values(2);
  EXPECT_EQ(one.size(), 6u);
  EXPECT_EQ(one, two);
}

TEST_F(BenchCli, RepeatsAndMethodOrderKeepEveryResultAndAreReported) {
  // --repeat R times each cell R times and keeps the fastest run, --order method times each
  // method over all grasps in a row: the values, facets and statuses are those of one run in
  // grasp order.
  auto rows = [&](int repeat, const std::string& order) {
    const std::string name = "repeat-" + std::to_string(repeat) + "-" + order;
    const std::string csv = path(name + ".csv"), json = path(name + ".json");
    const auto run = runCli("bench --mesh " + example("ellipsoid.off") + " --grasps 4 --methods support,pqh,brute --no-setup"
                            " --seed 9 --repeat " + std::to_string(repeat) + " --order " + order + " --csv " + csv +
                            " --json " + json);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json report = readJson(json);
    EXPECT_EQ(report["repeat"], repeat);
    EXPECT_EQ(report["order"], order);
    std::ifstream in(csv);
    std::vector<std::string> kept;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      // grasp,method,time_us,facets_built,...: everything but the time
      const std::size_t second = line.find(',', line.find(',') + 1), third = line.find(',', second + 1);
      kept.push_back(line.substr(0, second) + line.substr(third));
    }
    return kept;
  };
  const auto once = rows(1, "grasp");
  EXPECT_EQ(once.size(), 4u * 3u);
  EXPECT_EQ(once, rows(3, "grasp"));
  EXPECT_EQ(once, rows(2, "method"));
}

TEST_F(BenchCli, ObjectSetUpIsComparedWithABoundedQhullRun) {
  const std::string json = path("setup.json");
  // 0.3 s is far too little for CH(OWS) of 5,136 points in 6-D: the run must be cut, and said so.
  const auto run = runCli("bench --mesh " + example("ellipsoid.off") +
                          " --grasps 1 --methods support --setup-timeout 0.3 --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json setup = readJson(json)["setup"];
  EXPECT_EQ(setup["qhull_status"], "timeout");
  EXPECT_TRUE(setup["speedup_is_lower_bound"].get<bool>());
  EXPECT_GT(setup["graspq_seconds"].get<double>(), 0.0);
  EXPECT_GT(setup["graspq_mib"].get<double>(), 0.0);
  EXPECT_NE(run.out.find("CH(OWS) by qhull: timeout"), std::string::npos) << run.out;
  // A memory bound qhull cannot live within is reported as such.
  const auto starved = runCli("bench --mesh " + example("ellipsoid.off") +
                              " --grasps 1 --methods support --setup-memory 1 --setup-timeout 30 --json " + json);
  ASSERT_EQ(starved.exit_code, 0) << starved.err;
  const nlohmann::json starved_setup = readJson(json)["setup"];
  // qhull's own allocator reports "insufficient memory" (out_of_memory); an abort inside the C
  // library under the bound is reported as a failure with that explanation. Never "finished".
  const std::string status = starved_setup["qhull_status"];
  EXPECT_TRUE(status == "out_of_memory" || status == "failed") << starved_setup.dump();
  EXPECT_FALSE(starved_setup["qhull_detail"].get<std::string>().empty());
  EXPECT_TRUE(starved_setup["speedup_is_lower_bound"].get<bool>());
}

TEST_F(BenchCli, BadArgumentsAreOneLineErrors) {
  for (const std::string& arguments : {std::string("--methods fastest"), std::string("--grasps 0"), std::string("--contacts 0"),
                                       std::string("--threads 0"), std::string("--repeat 0"), std::string("--cone-edges 2")}) {
    SCOPED_TRACE(arguments);
    const auto run = runCli("bench --mesh " + example("ellipsoid.off") + " --no-setup " + arguments);
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_EQ(run.err.rfind("graspq: error: ", 0), 0u) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
  // Two point contacts are never force closure: no grasp to time, and the message says so.
  const auto none = runCli("bench --mesh " + example("ellipsoid.off") + " --no-setup --contacts 2 --grasps 2 --max-candidates 50");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("no force-closure grasp among 50"), std::string::npos) << none.err;
}

TEST_F(BenchCli, AGraspFileIsTimedOnItsForceClosureGraspsWithEvalsValues) {
  // The bundled ellipsoid's hand-made grasps, several with their own friction and cone edges:
  // bench times the force-closure ones and computes what eval computes for them.
  const std::string grasps = example("ellipsoid.grasps.jsonl");
  const auto eval = runCli("eval --mesh " + example("ellipsoid.off") + " --grasps " + grasps);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  std::vector<nlohmann::json> closure;
  std::size_t lines = 0;
  for (const nlohmann::json& record : testing::jsonLines(eval.out)) {
    ++lines;
    if (record["force_closure"].get<bool>()) closure.push_back(record);
  }
  ASSERT_GE(closure.size(), 3u);
  ASSERT_LT(closure.size(), lines);  // some are not force closure: they are left out
  const std::string json = path("file.json"), csv = path("file.csv");
  const auto run = runCli("bench --mesh " + example("ellipsoid.off") + " --grasp-file " + grasps +
                          " --methods support,pqh --no-setup --json " + json + " --csv " + csv);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("force-closure grasps of " + grasps), std::string::npos) << run.out;
  const nlohmann::json summary = readJson(json);
  EXPECT_EQ(summary["grasp_file"], grasps);
  EXPECT_EQ(summary["grasps"], closure.size());
  EXPECT_EQ(summary["grasps_read"], lines);
  EXPECT_EQ(summary["grasps_not_force_closure"], lines - closure.size());
  EXPECT_EQ(summary["grasps_with_errors"], 0);
  EXPECT_FALSE(summary.contains("seed"));
  EXPECT_TRUE(summary["exact_methods_agree"].get<bool>());
  // grasp,method,time_us,facets_built,force_closure,q1,qows,qellipsoid,status
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 9u) << line;
    const std::size_t g = std::stoul(cells[0]);
    ASSERT_LT(g, closure.size());
    SCOPED_TRACE(closure[g]["id"].get<std::string>() + " " + cells[1]);
    EXPECT_EQ(cells[4], "1");
    const double expected = cells[1] == "support" ? closure[g]["qows"].get<double>() : closure[g]["q1"].get<double>();
    const double got = std::stod(cells[1] == "support" ? cells[6] : cells[5]);
    EXPECT_NEAR(got, expected, 1e-12 * expected);
    ++rows;
  }
  EXPECT_EQ(rows, 2 * closure.size());
}

TEST_F(BenchCli, AGraspFileSLinesThatCannotBeTimedAreLeftOutAndTold) {
  const std::string file = path("mixed.jsonl");
  {
    std::ifstream examples(example("ellipsoid.grasps.jsonl"));
    std::ofstream out(file);
    out << "not json\n";
    // a normal pointing into the object: eval refuses the grasp
    out << R"({"id": "inward", "contacts": [{"position": [0.06, 0, 0], "normal": [-1, 0, 0]}, )"
           R"({"position": [-0.06, 0, 0], "normal": [1, 0, 0]}]})" << "\n";
    for (std::string line; std::getline(examples, line);) out << line << "\n";
  }
  const std::string json = path("mixed.json");
  const auto run = runCli("bench --mesh " + example("ellipsoid.off") + " --grasp-file " + file +
                          " --methods pqh --no-setup --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("mixed.jsonl:1: not valid JSON"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("grasp inward: contact 0: normal (-1, 0, 0) points into the object"), std::string::npos) << run.err;
  const nlohmann::json summary = readJson(json);
  EXPECT_EQ(summary["grasps_with_errors"], 2);
  EXPECT_GT(summary["grasps"].get<int>(), 0);

  // Nothing to time is an error that says why; the sampler's options do not go with a file.
  const std::string open = path("open.jsonl");
  std::ofstream(open) << R"({"id": "two", "contacts": [{"position": [0.06, 0, 0], "normal": [1, 0, 0]}, )"
                         R"({"position": [-0.06, 0, 0], "normal": [-1, 0, 0]}]})" << "\n";
  const auto none = runCli("bench --mesh " + example("ellipsoid.off") + " --no-setup --grasp-file " + open);
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("no force-closure grasp to time among its 1 grasps (1 not force closure, 0 with errors)"),
            std::string::npos)
      << none.err;
  for (const std::string& sampler : {std::string("--grasps 3"), std::string("--contacts 3"), std::string("--seed 2"),
                                     std::string("--max-candidates 9")}) {
    SCOPED_TRACE(sampler);
    const auto both = runCli("bench --mesh " + example("ellipsoid.off") + " --no-setup --grasp-file " + open + " " + sampler);
    EXPECT_NE(both.exit_code, 0);
    EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
    EXPECT_NE(both.err.find("--grasp-file"), std::string::npos) << both.err;
  }
}

}  // namespace
}  // namespace graspq
