// graspq robust, run as a user runs it: zero sigmas give eval's records plus the statistics of
// the nominal values, 1 and 2 threads write the same records, bad options are clear errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli.h"

namespace graspq {
namespace {

using testing::CliRun;
using testing::example;
using testing::graspq;
using testing::jsonLines;

class RobustCli : public testing::CliTest {};

std::string exampleArguments() {
  return "--mesh " + example("ellipsoid.off") + " --grasps " + example("ellipsoid.grasps.jsonl");
}

nlohmann::json withoutTimes(nlohmann::json record) {
  record.erase("time_us");
  if (record.contains("robust")) record["robust"].erase("time_us");
  return record;
}

TEST_F(RobustCli, ZeroSigmasAreEvalsRecordsWithTheNominalValuesAsStatistics) {
  const CliRun eval = graspq("eval " + exampleArguments() + " --metric q1,qows,msv");
  const CliRun robust = graspq("robust " + exampleArguments() + " --metric q1,qows,msv --samples 3");
  ASSERT_EQ(robust.exit_code, eval.exit_code) << robust.err;
  const std::vector<nlohmann::json> a = jsonLines(eval.out), b = jsonLines(robust.out);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 5u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    nlohmann::json nominal = withoutTimes(b[i]);
    if (a[i]["status"] == "error") {
      EXPECT_EQ(nominal, a[i]);
      continue;
    }
    const nlohmann::json stats = nominal["robust"];
    nominal.erase("robust");
    EXPECT_EQ(nominal, withoutTimes(a[i]));
    EXPECT_EQ(stats["samples"], 3);
    EXPECT_EQ(stats["evaluated"], 3);
    EXPECT_EQ(stats["p_force_closure"].get<double>(), a[i]["force_closure"].get<bool>() ? 1.0 : 0.0);
    for (const char* metric : {"q1", "qows", "msv"}) {
      // JSON numbers are printed to round-trip: equal text means equal doubles.
      EXPECT_EQ(stats[metric]["mean"], a[i][metric]) << a[i]["id"] << " " << metric;
      EXPECT_EQ(stats[metric]["p50"], a[i][metric]);
      EXPECT_EQ(stats[metric]["std"].get<double>(), 0.0);
    }
  }
}

TEST_F(RobustCli, OneAndTwoThreadsWriteTheSameRecords) {
  const std::string noisy = " --samples 8 --sigma-position 0.002 --sigma-rotation 4 --sigma-friction 0.1 "
                            "--sigma-normal 2 --seed 5";
  const CliRun one = graspq("robust " + exampleArguments() + noisy + " --threads 1");
  const CliRun two = graspq("robust " + exampleArguments() + noisy + " --threads 2");
  ASSERT_EQ(one.exit_code, two.exit_code) << one.err;
  const std::vector<nlohmann::json> a = jsonLines(one.out), b = jsonLines(two.out);
  ASSERT_EQ(a.size(), b.size());
  bool spread = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(withoutTimes(a[i]), withoutTimes(b[i]));
    if (a[i].contains("robust")) spread = spread || a[i]["robust"]["q1"]["std"].get<double>() > 0.0;
  }
  EXPECT_TRUE(spread);
}

TEST_F(RobustCli, TableFormatHasTheRobustColumns) {
  const CliRun run = graspq("robust " + exampleArguments() + " --samples 2 --format table");
  EXPECT_NE(run.out.find("p_fc"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("q1_mean"), std::string::npos);
}

TEST_F(RobustCli, BadSamplesAndSigmasAreClearErrors) {
  const std::string base = "robust " + exampleArguments();
  CliRun run = graspq(base + " --samples 0");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("graspq: error: --samples must be at least 1, got 0"), std::string::npos) << run.err;
  run = graspq(base + " --samples -3");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--samples must be at least 1, got -3"), std::string::npos) << run.err;
  run = graspq(base + " --samples 5 --sigma-position -0.1");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--sigma-position must be finite and >= 0, got -0.1"), std::string::npos) << run.err;
  run = graspq(base + " --samples 5 --sigma-rotation 400");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--sigma-rotation (degrees) must be at most 180, got 400"), std::string::npos) << run.err;
  run = graspq("robust " + exampleArguments());
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("--samples"), std::string::npos) << "S is required: " << run.err;
}

TEST_F(RobustCli, PlanRanksByTheRobustMeanOfTheNominalScreen) {
  const std::string plan = "plan --mesh " + example("ellipsoid.off") + " --contacts 4 --samples 60 --top 3 --threads 2";
  // Zero sigmas: every robust mean is the nominal value, so the ranking is the nominal one.
  const CliRun nominal = graspq(plan);
  const CliRun zero = graspq(plan + " --robust-samples 2");
  ASSERT_EQ(zero.exit_code, 0) << zero.err;
  const std::vector<nlohmann::json> a = jsonLines(nominal.out), b = jsonLines(zero.out);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    nlohmann::json record = b[i];
    EXPECT_EQ(record["nominal_rank"], i + 1);
    EXPECT_EQ(record["robust"]["qows"]["mean"], a[i]["qows"]);
    record.erase("robust");
    record.erase("nominal_rank");
    EXPECT_EQ(withoutTimes(record), withoutTimes(a[i]));
  }
  EXPECT_NE(zero.err.find("evaluated 12 candidates robustly"), std::string::npos) << zero.err;
  // With perturbations: ordered by the robust mean, each from the nominal screen of R = 5.
  const CliRun noisy = graspq(plan + " --robust-samples 6 --robust-candidates 5 --sigma-rotation 10 --sigma-friction 0.2");
  ASSERT_EQ(noisy.exit_code, 0) << noisy.err;
  const std::vector<nlohmann::json> c = jsonLines(noisy.out);
  ASSERT_EQ(c.size(), 3u);
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_LE(c[i]["nominal_rank"].get<int>(), 5);
    if (i > 0) {
      EXPECT_GE(c[i - 1]["robust"]["qows"]["mean"].get<double>(), c[i]["robust"]["qows"]["mean"].get<double>());
    }
  }
  EXPECT_NE(noisy.err.find("evaluated 5 candidates robustly"), std::string::npos) << noisy.err;
  const CliRun bad = graspq(plan + " --robust-samples 3 --sigma-friction -1");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--sigma-friction must be finite and >= 0, got -1"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace graspq
