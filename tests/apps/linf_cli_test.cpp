// graspq eval and bench with --gws linf (the L-infinity GWS), run as a user runs them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "support/cli.h"
#include "support/paths.h"

namespace graspq {
namespace {

using testing::example;
using testing::graspq;
using testing::jsonLines;

class LinfCli : public testing::CliTest {
 protected:
  void SetUp() override {
    testing::CliTest::SetUp();
    directory_ = std::filesystem::temp_directory_path() / ("graspq-linf-" + std::to_string(getpid()));
    std::filesystem::create_directories(directory_);
    // The example grasps of 2 and 3 contacts (qhull's full hull of the sums of 4 contacts at d = 3
    // already has 20,000 facets), and power.jsonl with the 5-contact one alone.
    std::ifstream in(example("ellipsoid.grasps.jsonl"));
    std::ofstream out(grasps()), power((directory_ / "power.jsonl").string());
    for (std::string line; std::getline(in, line);) {
      const bool is_power = line.find("\"power\"") != std::string::npos;
      if (line.find("\"pinch\"") != std::string::npos || line.find("\"tripod") != std::string::npos) out << line << "\n";
      if (is_power) power << line << "\n";
    }
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }
  std::string grasps() const { return (directory_ / "grasps.jsonl").string(); }
  std::filesystem::path directory_;
};

TEST_F(LinfCli, EvalSupportAgreesWithEnumerationAndIsNamedInRecords) {
  const std::string files = " -d 3 --mesh " + example("ellipsoid.off") + " --grasps " + grasps();
  const auto support = graspq("eval --gws linf" + files);
  const auto brute = graspq("eval --gws linf --method brute" + files);
  const auto l1 = graspq("eval" + files);
  ASSERT_EQ(support.exit_code, 0) << support.err;
  ASSERT_EQ(brute.exit_code, 0) << brute.err;
  ASSERT_EQ(l1.exit_code, 0) << l1.err;
  const auto s = jsonLines(support.out), b = jsonLines(brute.out), l = jsonLines(l1.out);
  ASSERT_EQ(s.size(), 3u);
  ASSERT_EQ(b.size(), s.size());
  int closure = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    SCOPED_TRACE(s[i]["id"].get<std::string>());
    EXPECT_EQ(s[i]["gws"], "linf");
    EXPECT_EQ(b[i]["gws"], "linf");
    EXPECT_FALSE(l[i].contains("gws")) << "the default l1 is not written";
    EXPECT_EQ(s[i]["force_closure"], b[i]["force_closure"]);
    EXPECT_EQ(s[i]["force_closure"], l[i]["force_closure"]) << "force closure does not depend on the norm";
    if (!s[i]["force_closure"].get<bool>()) continue;
    ++closure;
    for (const char* metric : {"q1", "qows"}) {
      const double qs = s[i][metric].get<double>(), qb = b[i][metric].get<double>(), ql = l[i][metric].get<double>();
      EXPECT_NEAR(qs, qb, 1e-9 * qb) << metric;
      EXPECT_GE(qs, ql * (1 - 1e-9)) << metric << ": the l1 GWS is inside the linf GWS";
      EXPECT_GT(qs, ql * (1 + 1e-6)) << metric << ": strictly larger for these grasps of 3 contacts";
    }
  }
  EXPECT_EQ(closure, 2) << "the tripods; the hard pinch has rank 5";
}

TEST_F(LinfCli, BadRequestsAreClearErrors) {
  const std::string files = " --mesh " + example("ellipsoid.off") + " --grasps " + grasps();
  const auto bad = graspq("eval --gws l2" + files);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--gws"), std::string::npos) << bad.err;
  const auto pqh = graspq("eval --gws linf --method pqh" + files);
  EXPECT_NE(pqh.exit_code, 0);
  EXPECT_NE(pqh.err.find("methods support and brute"), std::string::npos) << pqh.err;
  // brute past the enumeration limit: 5 contacts at d = 16 make 17^5 points; the grasp is an
  // error record naming the count and the limit.
  const auto big = graspq("eval --gws linf --method brute -d 16 --mesh " + example("ellipsoid.off") + " --grasps " +
                          (directory_ / "power.jsonl").string());
  EXPECT_NE(big.out.find("1419857 points"), std::string::npos) << big.out << big.err;
  EXPECT_NE(big.out.find("limit of 200000"), std::string::npos) << big.out;
}

TEST_F(LinfCli, BenchTimesTheLinfMethods) {
  const std::string json = (directory_ / "bench.json").string();
  const auto run = graspq("bench --gws linf --mesh " + example("ellipsoid.off") +
                          " --grasps 2 --contacts 3 -d 3 --no-setup --seed 2 --json " + json);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("GWS linf"), std::string::npos) << run.out;
  std::ifstream in(json);
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["gws"], "linf");
  EXPECT_TRUE(report["exact_methods_agree"].get<bool>()) << report.dump(2);
  for (const char* m : {"brute", "support", "qhull-q1", "support-q1"}) EXPECT_TRUE(report["methods"].contains(m)) << m;
  const auto refused = graspq("bench --gws linf --methods paper --mesh " + example("ellipsoid.off") + " --grasps 1 --no-setup");
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("does not compute the L-infinity GWS"), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace graspq
