// The graspq command line, run as a user runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "support/cli.h"
#include "support/paths.h"

namespace graspq {
namespace {

using namespace graspq::testing;  // CliRun, graspq(), example(), jsonLines(), dataDir()

class Cli : public CliTest {};

TEST_F(Cli, InfoPrintsMeshProperties) {
  const CliRun run = graspq("info --mesh " + example("ellipsoid.off"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json info = nlohmann::json::parse(run.out);
  EXPECT_EQ(info["vertices"], 642);
  EXPECT_EQ(info["triangles"], 1280);
  EXPECT_EQ(info["closed"], true);
  EXPECT_EQ(info["ows_points"], 642 * 8);
  // The inscribed polyhedron holds a little less than the ellipsoid's 4/3 pi abc.
  const double ratio = info["volume"].get<double>() / (4.0 / 3.0 * 3.14159265358979 * 0.06 * 0.04 * 0.03);
  EXPECT_GT(ratio, 0.98);
  EXPECT_LT(ratio, 1.0);
  EXPECT_LT(std::abs(info["center_of_mass"][0].get<double>()), 1e-12);
}

TEST_F(Cli, EvalWritesOneRecordPerGraspInOrder) {
  const CliRun run = graspq("eval --mesh " + example("ellipsoid.off") + " --grasps " + example("ellipsoid.grasps.jsonl"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto records = jsonLines(run.out);
  ASSERT_EQ(records.size(), 10u);
  EXPECT_EQ(records[0]["id"], "pinch");
  EXPECT_EQ(records[0]["force_closure"], false);
  EXPECT_EQ(records[0]["q1"], 0.0);
  EXPECT_EQ(records[1]["id"], "tripod");
  EXPECT_EQ(records[1]["force_closure"], true);
  EXPECT_EQ(records[1]["status"], "ok");
  EXPECT_EQ(records[1]["method"], "support");  // the default method
  EXPECT_GT(records[1]["qows"].get<double>(), 0.0);
  EXPECT_GT(records[1]["time_us"].get<double>(), 0.0);
  EXPECT_EQ(records[2]["friction"], 1.0);   // per-grasp override
  EXPECT_EQ(records[4]["cone_edges"], 16);  // per-grasp override
  EXPECT_NE(run.err.find("10 grasps"), std::string::npos) << run.err;
  // --metric q1 alone, and flags as defaults.
  const CliRun q1 = graspq("eval --metric q1 --friction 0.8 -d 6 --mesh " + example("ellipsoid.off") + " --grasps " +
                        example("ellipsoid.grasps.jsonl"));
  ASSERT_EQ(q1.exit_code, 0) << q1.err;
  const auto q1_records = jsonLines(q1.out);
  EXPECT_FALSE(q1_records[1].contains("qows"));
  EXPECT_EQ(q1_records[1]["friction"], 0.8);
  EXPECT_EQ(q1_records[1]["cone_edges"], 6);
  EXPECT_EQ(q1_records[2]["friction"], 1.0);
}

TEST_F(Cli, EvalThreadsGiveTheSameRecordsInTheSameOrder) {
  const std::string files = " --mesh " + example("ellipsoid.off") + " --grasps " + example("ellipsoid.grasps.jsonl");
  for (const char* method : {"support", "brute", "paper"}) {
    SCOPED_TRACE(method);
    const CliRun one = graspq(std::string("eval --method ") + method + files);
    const CliRun two = graspq(std::string("eval --threads 2 --method ") + method + files);
    ASSERT_EQ(one.exit_code, 0) << one.err;
    ASSERT_EQ(two.exit_code, 0) << two.err;
    auto a = jsonLines(one.out), b = jsonLines(two.out);
    ASSERT_EQ(a.size(), 10u);
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i].erase("time_us");
      b[i].erase("time_us");
      EXPECT_EQ(a[i], b[i]) << "record " << i;
    }
  }
  const CliRun bad = graspq("eval --threads 0" + files);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--threads must be >= 1"), std::string::npos) << bad.err;
}

TEST_F(Cli, EvalReadsStandardInputAndJsonArraysLikeAFile) {
  const std::string mesh = " --mesh " + example("ellipsoid.off");
  const CliRun file = graspq("eval" + mesh + " --grasps " + example("ellipsoid.grasps.jsonl"));
  const CliRun piped = graspq("eval" + mesh + " --grasps - < " + example("ellipsoid.grasps.jsonl"));
  ASSERT_EQ(file.exit_code, 0) << file.err;
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  // The same grasps as one JSON array, pretty-printed.
  nlohmann::json array = nlohmann::json::array();
  {
    std::ifstream in(example("ellipsoid.grasps.jsonl"));
    for (std::string line; std::getline(in, line);) {
      if (!line.empty()) array.push_back(nlohmann::json::parse(line));
    }
  }
  const auto path = std::filesystem::temp_directory_path() / ("graspq-array-" + std::to_string(getpid()) + ".json");
  std::ofstream(path) << array.dump(2) << "\n";
  const CliRun from_array = graspq("eval" + mesh + " --grasps " + path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(from_array.exit_code, 0) << from_array.err;
  auto a = jsonLines(file.out), b = jsonLines(piped.out), c = jsonLines(from_array.out);
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(b.size(), a.size());
  ASSERT_EQ(c.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (auto* r : {&a[i], &b[i], &c[i]}) r->erase("time_us");
    EXPECT_EQ(a[i], b[i]) << "record " << i;
    EXPECT_EQ(a[i], c[i]) << "record " << i;
  }
  EXPECT_EQ(from_array.err.find("not valid JSON"), std::string::npos) << from_array.err;
}

TEST_F(Cli, EvalFaceOwsModelIsNamedInRecordsAndExactAgainstBrute) {
  const std::string files = " --mesh " + example("ellipsoid.off") + " --grasps " + example("ellipsoid.grasps.jsonl");
  const CliRun support = graspq("eval --ows-model face" + files);
  const CliRun brute = graspq("eval --ows-model face --method brute" + files);
  const CliRun vertex = graspq("eval" + files);
  ASSERT_EQ(support.exit_code, 0) << support.err;
  ASSERT_EQ(brute.exit_code, 0) << brute.err;
  const auto s = jsonLines(support.out), b = jsonLines(brute.out), v = jsonLines(vertex.out);
  ASSERT_EQ(s.size(), 10u);
  int closure = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i]["ows_model"], "face");
    EXPECT_FALSE(v[i].contains("ows_model")) << "the default model is not written";
    EXPECT_EQ(s[i]["force_closure"], b[i]["force_closure"]);
    if (!s[i]["force_closure"].get<bool>()) continue;
    ++closure;
    const double qs = s[i]["qows"].get<double>(), qb = b[i]["qows"].get<double>();
    EXPECT_NEAR(qs, qb, 1e-9 * qb) << s[i]["id"];
    EXPECT_EQ(s[i]["q1"], v[i]["q1"]) << "Q1 does not depend on the OWS";
  }
  EXPECT_GT(closure, 3);
  const CliRun bad = graspq("eval --ows-model edge" + files);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--ows-model"), std::string::npos) << bad.err;
}

TEST_F(Cli, TableFormatIsReadable) {
  const CliRun run = graspq("eval --format table --mesh " + example("ellipsoid.off") + " --grasps " + example("ellipsoid.grasps.jsonl"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out.rfind("id ", 0), 0u);
  EXPECT_NE(run.out.find("tripod "), std::string::npos);
  EXPECT_NE(run.out.find("not_force_closure"), std::string::npos);
}

TEST_F(Cli, MalformedGraspLineIsAnErrorRecordAndTheOthersAreEvaluated) {
  const auto path = std::filesystem::temp_directory_path() / ("graspq-cli-mixed-" + std::to_string(getpid()) + ".jsonl");
  {
    std::ifstream good(example("ellipsoid.grasps.jsonl"));
    std::string first, second;
    std::getline(good, first);
    std::getline(good, second);
    std::ofstream(path) << first << "\n{\"id\": \"broken\", \"contacts\": [{\"position\": [0, 0]}]}\n" << second << "\n";
  }
  const CliRun run = graspq("eval --mesh " + example("ellipsoid.off") + " --grasps " + path.string());
  EXPECT_EQ(run.exit_code, 2);
  const auto records = jsonLines(run.out);
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[1]["id"], "broken");
  EXPECT_EQ(records[1]["status"], "error");
  EXPECT_NE(records[1]["message"].get<std::string>().find(path.string() + ":2:"), std::string::npos);
  EXPECT_EQ(records[2]["id"], "tripod");
  EXPECT_EQ(records[2]["status"], "ok");
}

TEST_F(Cli, BadArgumentsAndFilesGiveOneLineErrors) {
  const std::string grasps = " --grasps " + example("ellipsoid.grasps.jsonl");
  const std::string mesh = " --mesh " + example("ellipsoid.off");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"eval --mesh /nonexistent.off" + grasps, "/nonexistent.off: no such file"},
      {"eval" + mesh + " --grasps /nonexistent.jsonl", "/nonexistent.jsonl: cannot open grasp file"},
      {"eval --friction 0" + mesh + grasps, "friction coefficient must be finite and > 0"},
      {"eval --friction -0.5" + mesh + grasps, "friction coefficient must be finite and > 0"},
      {"eval --cone-edges 2" + mesh + grasps, "at least 3 edges"},
      {"eval --method magic" + mesh + grasps, "unknown method 'magic'"},
      {"eval --metric q7" + mesh + grasps, "unknown metric 'q7'"},
      {"eval --torque-scale 0" + mesh + grasps, "torque scale must be finite and > 0"},
  };
  for (const auto& [arguments, expected] : cases) {
    SCOPED_TRACE(arguments);
    const CliRun run = graspq(arguments);
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_EQ(run.err.rfind("graspq: error: ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_TRUE(run.out.empty());
  }
}

TEST_F(Cli, EveryBadInputFileIsRefusedOrWarned) {
  for (const auto& entry : std::filesystem::directory_iterator(testing::dataDir() / "bad-inputs")) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const CliRun run = graspq("info --mesh " + entry.path().string());
    if (name == "missingFace.ascii.stl" || name == "singleFace.ascii.stl") {
      EXPECT_EQ(run.exit_code, 0) << run.err;
      EXPECT_NE(run.err.find("mesh is open"), std::string::npos) << run.err;
    } else if (name == "wrongHeader.bin.stl" || name == "wrongNormals.ascii.stl") {
      // A binary STL whose header starts with "solid" is binary by its size; zero stored normals
      // are one counted warning (docs/inputs.md): both are read.
      EXPECT_EQ(run.exit_code, 0) << run.err;
      EXPECT_TRUE(nlohmann::json::accept(run.out)) << run.out;
    } else {
      EXPECT_EQ(run.exit_code, 1) << run.err;
      EXPECT_EQ(run.err.rfind("graspq: error: " + entry.path().string(), 0), 0u) << run.err;
      EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    }
  }
}

TEST_F(Cli, InfoAndEvalWorkOnEveryDataMesh) {
  const auto grasps = std::filesystem::temp_directory_path() / ("graspq-cli-shared-" + std::to_string(getpid()) + ".jsonl");
  for (const auto& entry : std::filesystem::directory_iterator(testing::dataDir() / "meshes")) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const CliRun info = graspq("info --mesh " + entry.path().string());
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const nlohmann::json properties = nlohmann::json::parse(info.out);
    if (!properties["closed"].get<bool>()) {
      EXPECT_NE(info.err.find("mesh is open"), std::string::npos);
    }
    // A grasp around the centre of mass, contacts at rho in four directions, snapped onto the
    // surface (an axis normal given there could point into the object: an error by design).
    const double rho = properties["rho"];
    const auto& c = properties["center_of_mass"];
    std::ofstream(grasps) << nlohmann::json{{"id", "around"},
                                           {"contacts",
                                            {{{"position", {c[0].get<double>() + rho, c[1], c[2]}}},
                                             {{"position", {c[0].get<double>() - rho, c[1], c[2]}}},
                                             {{"position", {c[0], c[1].get<double>() + rho, c[2]}}},
                                             {{"position", {c[0], c[1].get<double>() - rho, c[2]}}}}}}
                                 .dump()
                          << "\n";
    const CliRun eval = graspq("eval --mesh " + entry.path().string() + " --grasps " + grasps.string());
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
    const auto records = jsonLines(eval.out);
    ASSERT_EQ(records.size(), 1u);
    EXPECT_TRUE(records[0]["status"] == "ok" || records[0]["status"] == "not_force_closure") << records[0].dump();
  }
}

}  // namespace
}  // namespace graspq
