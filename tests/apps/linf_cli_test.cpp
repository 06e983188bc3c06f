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

using testing::CliRun;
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

TEST_F(LinfCli, PlanRanksByTheLinfGwsAndEvalReproducesItsRecords) {
  const std::string plan = "plan --mesh " + example("ellipsoid.off") + " -n 3 -d 3 --samples 150 --top 4 --seed 3 -j 1";
  const auto linf = graspq(plan + " --gws linf");
  const auto l1 = graspq(plan);
  ASSERT_EQ(linf.exit_code, 0) << linf.err;
  ASSERT_EQ(l1.exit_code, 0) << l1.err;
  const auto records = jsonLines(linf.out), plain = jsonLines(l1.out);
  ASSERT_EQ(records.size(), 4u) << linf.err;
  ASSERT_EQ(plain.size(), records.size());
  for (const auto& r : plain) EXPECT_FALSE(r.contains("gws")) << "the default l1 is not written";
  const std::string planned = (directory_ / "planned.jsonl").string();
  {
    std::ofstream out(planned);
    for (const auto& r : records) {
      EXPECT_EQ(r["gws"], "linf");
      out << r.dump() << "\n";
    }
  }
  // The records read back as grasps: eval --gws linf gives the same values bit for bit, the brute
  // reference to 1e-9, and the l1 values are smaller (the l1 GWS is inside the linf one).
  const std::string files = " -d 3 --metric q1,qows --mesh " + example("ellipsoid.off") + " --grasps " + planned;
  const auto again = graspq("eval --gws linf" + files);
  const auto brute = graspq("eval --gws linf --method brute" + files);
  const auto smaller = graspq("eval" + files);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  ASSERT_EQ(brute.exit_code, 0) << brute.err;
  const auto a = jsonLines(again.out), b = jsonLines(brute.out), s = jsonLines(smaller.out);
  ASSERT_EQ(a.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    SCOPED_TRACE(records[i]["id"].get<std::string>());
    for (const char* metric : {"q1", "qows"}) {
      EXPECT_EQ(a[i][metric].get<double>(), records[i][metric].get<double>()) << metric;
      EXPECT_NEAR(b[i][metric].get<double>(), records[i][metric].get<double>(), 1e-9 * b[i][metric].get<double>());
      EXPECT_GT(records[i][metric].get<double>(), s[i][metric].get<double>() * (1 + 1e-6)) << metric;
    }
  }
  const auto bad = graspq(plan + " --gws l2");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--gws"), std::string::npos) << bad.err;
}

TEST_F(LinfCli, CompareAndSurfaceUseTheLinfGwsThroughout) {
  // compare: the records say which norm, Q1 and Q_OWS are eval --gws linf's, and the limiting
  // disturbance, from the full hull of the enumerated sums, agrees with Q_OWS (no warning).
  const std::string mesh = " --mesh " + example("ellipsoid.off");
  const std::string sample = " -d 3 --sample 300 --contacts 3 --seed 1 --top-pairs 2";
  const auto compare = graspq("compare" + mesh + sample + " --gws linf");
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_EQ(compare.err.find("differ"), std::string::npos) << compare.err;
  const nlohmann::json report = nlohmann::json::parse(compare.out);
  EXPECT_EQ(report["gws"], "linf");
  ASSERT_EQ(report["top_pairs"].size(), 2u) << report.dump(2);
  const std::string paired = (directory_ / "paired.jsonl").string();
  {
    std::ofstream out(paired);
    for (const auto& pair : report["top_pairs"]) {
      for (const char* side : {"preferred_by_q1", "preferred_by_qows"}) out << pair[side]["grasp"].dump() << "\n";
    }
  }
  const auto eval = jsonLines(graspq("eval --gws linf -d 3" + mesh + " --grasps " + paired).out);
  ASSERT_EQ(eval.size(), 4u);
  std::size_t k = 0;
  for (const auto& pair : report["top_pairs"]) {
    for (const char* side : {"preferred_by_q1", "preferred_by_qows"}) {
      const nlohmann::json& g = pair[side];
      const nlohmann::json& e = eval[k++];
      EXPECT_EQ(g["q1"].get<double>(), e["q1"].get<double>());
      EXPECT_EQ(g["qows"].get<double>(), e["qows"].get<double>());
      EXPECT_NEAR(g["largest_disturbance"].get<double>(), g["qows"].get<double>(), 1e-9 * g["qows"].get<double>());
    }
  }
  const nlohmann::json plain = nlohmann::json::parse(graspq("compare" + mesh + sample).out);
  EXPECT_EQ(plain["gws"], "l1");
  EXPECT_EQ(plain["force_closure"], report["force_closure"]) << "force closure does not depend on the norm";
  const auto table = graspq("compare" + mesh + sample + " --gws linf --format table");
  EXPECT_NE(table.out.find("(GWS linf)"), std::string::npos) << table.out;
  const auto tripods = jsonLines(graspq("eval --gws linf -d 3" + mesh + " --grasps " + grasps()).out);

  // surface: the check at the OWS edge directions holds on the linf hull, q_ows is eval's, and
  // the surface encloses more than the l1 one.
  const std::string ply = (directory_ / "tripod.ply").string();
  const std::string surface = "surface" + mesh + " -d 3 --grasp " + grasps() + " --id tripod --directions 162 --ply " + ply;
  const auto linf = graspq(surface + " --gws linf");
  const auto l1 = graspq(surface);
  ASSERT_EQ(linf.exit_code, 0) << linf.err;
  ASSERT_EQ(l1.exit_code, 0) << l1.err;
  const nlohmann::json s = nlohmann::json::parse(linf.out), t = nlohmann::json::parse(l1.out);
  EXPECT_EQ(s["gws"], "linf");
  EXPECT_FALSE(t.contains("gws"));
  EXPECT_TRUE(s["ows_edge_check"]["holds"].get<bool>()) << s.dump(2);
  double tripod_qows = 0;
  for (const auto& r : tripods) {
    if (r["id"] == "tripod") tripod_qows = r["qows"].get<double>();
  }
  EXPECT_EQ(s["q_ows"].get<double>(), tripod_qows);
  EXPECT_NEAR(s["ows_edge_check"]["q_ows_own_edges"].get<double>(), tripod_qows, 1e-9 * tripod_qows);
  EXPECT_GT(s["volume"].get<double>(), t["volume"].get<double>() * (1 + 1e-6));
  EXPECT_GT(s["gws_facets"].get<int>(), t["gws_facets"].get<int>());
  for (const std::string& command : {"compare" + mesh + " --grasps " + grasps(), surface}) {
    const auto bad = graspq(command + " --gws l2");
    EXPECT_NE(bad.exit_code, 0) << command;
    EXPECT_NE(bad.err.find("--gws"), std::string::npos) << bad.err;
  }
}

TEST_F(LinfCli, TheFlagReadsTheSameInEverySubcommand) {
  for (const std::string command : {"eval", "robust", "plan", "compare", "surface", "bench"}) {
    const CliRun help = graspq(command + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_NE(help.out.find("linf (each normal force at most 1"), std::string::npos) << command << help.out;
  }
}

TEST_F(LinfCli, RobustRecordsNameTheNorm) {
  const auto run = graspq("robust --gws linf -d 3 --samples 3 --sigma-friction 0.05 --mesh " + example("ellipsoid.off") +
                          " --grasps " + grasps());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto records = jsonLines(run.out);
  ASSERT_EQ(records.size(), 3u);
  for (const auto& r : records) EXPECT_EQ(r["gws"], "linf") << r.dump();
}

}  // namespace
}  // namespace graspq
