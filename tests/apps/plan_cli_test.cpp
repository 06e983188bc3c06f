// graspq plan (and eval's snapping of contacts without a normal), run as a user runs them.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <sstream>

#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/mass_properties.h"
#include "support/cli.h"
#include "support/files.h"
#include "support/paths.h"

namespace graspq {
namespace {

using testing::CliRun;
using testing::example;
using testing::graspq;
using testing::jsonLines;

using testing::readFile;

/// A new file name in this process's own directory (CTest runs tests in parallel processes).
std::filesystem::path temporary(const std::string& what) {
  static const std::filesystem::path directory = testing::scratchDirectory("plan-cli");
  static int calls = 0;
  return directory / (std::to_string(++calls) + "-" + what);
}

/// graspq eval of `grasps` (JSON Lines) on examples/ellipsoid.off, through a temporary file `name`.
CliRun evalOnEllipsoid(const std::string& grasps, const std::string& name) {
  const auto path = temporary(name);
  std::ofstream(path) << grasps;
  const CliRun run = graspq("eval --mesh " + example("ellipsoid.off") + " --grasps " + path.string());
  std::filesystem::remove(path);
  return run;
}

/// The records without time_us (a measured time, the one field that differs from run to run).
std::string withoutTimes(const std::string& text) {
  std::string out;
  for (nlohmann::json record : jsonLines(text)) {
    record.erase("time_us");
    out += record.dump() + "\n";
  }
  return out;
}

/// Evaluates plan's output with `graspq eval` and checks that every value is reproduced exactly.
void expectEvalReproduces(const std::string& mesh, const std::string& plan_output) {
  const auto grasps = temporary("plan.jsonl");
  std::ofstream(grasps) << plan_output;
  const CliRun eval = graspq("eval --mesh " + mesh + " --grasps " + grasps.string());
  std::filesystem::remove(grasps);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const auto planned = jsonLines(plan_output), evaluated = jsonLines(eval.out);
  ASSERT_EQ(evaluated.size(), planned.size());
  for (std::size_t i = 0; i < planned.size(); ++i) {
    SCOPED_TRACE(planned[i]["id"].get<std::string>());
    EXPECT_EQ(evaluated[i]["id"], planned[i]["id"]);
    EXPECT_EQ(evaluated[i]["force_closure"], true);
    EXPECT_EQ(evaluated[i]["status"], "ok");
    // Bit for bit: the doubles were printed shortest-round-trip and read back.
    EXPECT_EQ(evaluated[i]["q1"].get<double>(), planned[i]["q1"].get<double>());
    EXPECT_EQ(evaluated[i]["qows"].get<double>(), planned[i]["qows"].get<double>());
    EXPECT_EQ(evaluated[i]["facets_built"], planned[i]["facets_built"]);
    EXPECT_EQ(evaluated[i]["method"], planned[i]["method"]);
  }
}

/// Whether every face normal is within 90 deg - atan(mu) of one direction (the area-weighted
/// mean normal): then every cone force has a negative component along it, so no grasp of the
/// mesh is force closure (a sheet such as mesh_with_border.off or the flat degtri_sliding.off).
bool forceClosureImpossible(const std::filesystem::path& path, double mu) {
  const TriangleMesh mesh = loadMesh(path).mesh;
  const MeshProperties p = computeMeshProperties(mesh);
  std::vector<Eigen::Vector3d> normals;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (Eigen::Index t = 0; t < p.oriented_triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(p.oriented_triangles(t, 0)),
                          b = mesh.vertices.row(p.oriented_triangles(t, 1)),
                          c = mesh.vertices.row(p.oriented_triangles(t, 2));
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() == 0.0) continue;
    mean += cross;
    normals.push_back(cross.normalized());
  }
  if (mean.norm() == 0.0) return false;
  mean.normalize();
  const double limit = std::cos(std::numbers::pi / 2 - std::atan(mu));
  return std::all_of(normals.begin(), normals.end(), [&](const Eigen::Vector3d& n) { return n.dot(mean) > limit; });
}

class PlanCli : public testing::CliTest {};

TEST_F(PlanCli, EveryDataMeshGivesForceClosureGraspsThatEvalReproduces) {
  std::size_t meshes = 0, impossible = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::dataDir() / "meshes")) {
    const std::string mesh = entry.path().string();
    const bool no_closure = forceClosureImpossible(entry.path(), 0.5);
    impossible += no_closure;
    ++meshes;
    std::string both;
    // 3 contacts by the antipodal sampler, 4 uniform: both samplers on every mesh, few samples.
    const std::pair<std::size_t, std::string> runs[] = {{3, "--contacts 3 --sampler antipodal"}, {4, "--contacts 4"}};
    for (const auto& [contacts, grasp] : runs) {
      SCOPED_TRACE(mesh + " " + grasp);
      const CliRun plan = graspq("plan --mesh " + mesh + " " + grasp + " --samples 60 --top 3 --threads 2 --seed 3");
      ASSERT_EQ(plan.exit_code, 0) << plan.err;
      EXPECT_NE(plan.err.find("graspq: plan: "), std::string::npos);
      const auto records = jsonLines(plan.out);
      if (no_closure) {
        EXPECT_TRUE(records.empty());
        EXPECT_NE(plan.err.find(" 0 force closure"), std::string::npos) << plan.err;
        continue;
      }
      EXPECT_GE(records.size(), 1u) << plan.err;
      EXPECT_LE(records.size(), 3u);
      for (std::size_t r = 0; r < records.size(); ++r) {
        EXPECT_EQ(records[r]["rank"], r + 1);
        EXPECT_EQ(records[r]["force_closure"], true);
        EXPECT_EQ(records[r]["contacts"].size(), contacts);
        if (r > 0) {
          EXPECT_GE(records[r - 1]["qows"].get<double>(), records[r]["qows"].get<double>());
        }
      }
      both += plan.out;
    }
    if (entry.path().filename() == "mesh_with_border.off") {
      EXPECT_TRUE(no_closure);  // an open sheet: see forceClosureImpossible
    }
    if (!both.empty()) expectEvalReproduces(mesh, both);
  }
  EXPECT_EQ(meshes, 26u);  // 23 published meshes and 3 generated convex ones (data/README.md)
  EXPECT_EQ(impossible, 2u);  // mesh_with_border.off and degtri_sliding.off
}

TEST_F(PlanCli, SameOutputForOneAndTwoThreadsAndRunToRun) {
  const std::string base =
      "plan --mesh " + example("ellipsoid.off") + " --contacts 4 --samples 400 --top 8 --seed 9 --threads ";
  const CliRun one = graspq(base + "1"), two = graspq(base + "2"), again = graspq(base + "2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(jsonLines(one.out).size(), 8u);
  EXPECT_EQ(withoutTimes(one.out), withoutTimes(two.out));
  EXPECT_EQ(withoutTimes(two.out), withoutTimes(again.out));
  // Another seed, other grasps.
  const CliRun other =
      graspq("plan --mesh " + example("ellipsoid.off") + " --contacts 4 --samples 400 --top 8 --seed 10");
  EXPECT_NE(withoutTimes(one.out), withoutTimes(other.out));
  expectEvalReproduces(example("ellipsoid.off"), one.out);
}

TEST_F(PlanCli, WritesTheTopKOfManyCandidatesWithDefaultsAndASummary) {
  const CliRun run =
      graspq("plan --mesh " + example("ellipsoid.off") + " --contacts 4 --samples 3000 --top 5 --metric q1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto records = jsonLines(run.out);
  ASSERT_EQ(records.size(), 5u);
  for (std::size_t r = 0; r < records.size(); ++r) {
    EXPECT_EQ(records[r]["rank"], r + 1);
    EXPECT_EQ(records[r]["friction"], 0.5);
    EXPECT_EQ(records[r]["cone_edges"], 8);
    EXPECT_EQ(records[r]["method"], "support");
    EXPECT_TRUE(records[r].contains("qows"));
    for (const auto& contact : records[r]["contacts"]) {
      EXPECT_EQ(contact["position"].size(), 3u);
      EXPECT_EQ(contact["normal"].size(), 3u);
    }
    if (r > 0) {
      EXPECT_GE(records[r - 1]["q1"].get<double>(), records[r]["q1"].get<double>());
    }
  }
  EXPECT_NE(run.err.find("3000 candidates"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("grasps/s"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("ranked by q1"), std::string::npos) << run.err;
}

TEST_F(PlanCli, MinSeparationIsHonouredAndReported) {
  const double d = 0.05;  // the example ellipsoid is 12 x 8 x 6 cm
  const CliRun run =
      graspq("plan --mesh " + example("ellipsoid.off") + " --contacts 4 --samples 500 --top 10 --min-separation 0.05");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::regex rejected(R"(\((\d+) rejected by --min-separation)");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(run.err, match, rejected)) << run.err;
  EXPECT_GT(std::stoi(match[1].str()), 0);
  const auto records = jsonLines(run.out);
  ASSERT_FALSE(records.empty());
  for (const auto& record : records) {
    const auto& c = record["contacts"];
    for (std::size_t i = 0; i < c.size(); ++i) {
      for (std::size_t j = i + 1; j < c.size(); ++j) {
        double squared = 0.0;
        for (std::size_t k = 0; k < 3; ++k) {
          const double delta = c[i]["position"][k].get<double>() - c[j]["position"][k].get<double>();
          squared += delta * delta;
        }
        EXPECT_GE(std::sqrt(squared), d);
      }
    }
  }
}

TEST_F(PlanCli, TwoContactsWarnThatNoGraspIsForceClosure) {
  const CliRun run =
      graspq("plan --mesh " + example("ellipsoid.off") + " --contacts 2 --sampler antipodal --samples 50");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.out.empty());
  EXPECT_NE(run.err.find("never give force closure"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("50 evaluated: 0 force closure, 50 not force closure"), std::string::npos) << run.err;
}

TEST_F(PlanCli, BadArgumentsGiveOneLineErrors) {
  const std::string mesh = " --mesh " + example("ellipsoid.off");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--contacts 0", "at least 1 contact"},
      {"--contacts 4 --top 0", "--top must be at least 1"},
      {"--contacts 4 --samples 0", "--samples must be at least 1"},
      {"--contacts 4 --samples -3", "--samples must be at least 1"},
      {"--contacts 4 --metric q2", "unknown ranking metric 'q2'"},
      {"--contacts 4 --sampler antipodal", "antipodal sampler draws 2 or 3 contacts"},
      {"--contacts 4 --sampler gaussian", "unknown sampler 'gaussian'"},
      {"--contacts 4 --threads -1", "--threads must be at least 1"},
      {"--contacts 4 --min-separation -1", "--min-separation must be finite and >= 0"},
      {"--contacts 4 --friction 0", "friction"},
      {"--contacts 4 --cone-edges 2", "3 edges"},
  };
  for (const auto& [arguments, expected] : cases) {
    SCOPED_TRACE(arguments);
    const CliRun run = graspq("plan" + mesh + " " + arguments);
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_TRUE(run.out.empty());
    EXPECT_NE(run.err.find("graspq: error: "), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
  }
  const CliRun missing = graspq("plan --contacts 4 --mesh /nonexistent/mesh.off");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nonexistent/mesh.off"), std::string::npos) << missing.err;
}

TEST_F(PlanCli, SigintStopsAndStillWritesTheRankingSoFar) {
  const auto out_path = temporary("sigint.jsonl");
  const int out_fd = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(out_fd, 0);
  int err_pipe[2];
  ASSERT_EQ(pipe(err_pipe), 0);
  const std::string cli = testing::cliPath().string(), mesh = example("ellipsoid.off");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // only async-signal-safe calls until exec (this process may have threads)
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_fd);
    close(err_pipe[0]);
    close(err_pipe[1]);
    // Far more candidates than the run will reach; a progress line every 0.1 s.
    execl(cli.c_str(), cli.c_str(), "plan", "--mesh", mesh.c_str(), "--contacts", "4", "--samples", "1000000000",
          "--top", "5", "--threads", "2", "--progress-interval", "0.1", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out_fd);
  close(err_pipe[1]);
  // Read stderr; once a progress line reports a force-closure grasp, send SIGINT.
  const std::regex progress(R"(graspq: plan: (\d+)/1000000000 candidates \(\d+%\), (\d+) force closure)");
  std::string err, pending;
  bool interrupted = false;
  for (;;) {
    pollfd watch{err_pipe[0], POLLIN, 0};
    // A safety net against a hang, not a timing assertion: nothing in this run takes a minute.
    if (poll(&watch, 1, 60'000) <= 0) {
      kill(child, SIGKILL);
      ADD_FAILURE() << "no output from graspq plan for 60 s; stderr so far:\n" << err;
      break;
    }
    char buffer[4096];
    const ssize_t n = read(err_pipe[0], buffer, sizeof buffer);
    if (n <= 0) break;  // the child closed stderr: it has exited
    err.append(buffer, static_cast<std::size_t>(n));
    pending.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t end; !interrupted && (end = pending.find('\n')) != std::string::npos; pending.erase(0, end + 1)) {
      std::smatch match;
      const std::string line = pending.substr(0, end);
      if (std::regex_search(line, match, progress) && std::stoul(match[2].str()) >= 1) {
        ASSERT_EQ(kill(child, SIGINT), 0);
        interrupted = true;
      }
    }
  }
  close(err_pipe[0]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(interrupted) << err;
  ASSERT_TRUE(WIFEXITED(status)) << "graspq did not exit by itself; stderr:\n" << err;
  EXPECT_EQ(WEXITSTATUS(status), 130) << err;
  EXPECT_NE(err.find("graspq: interrupted: stopped after "), std::string::npos) << err;
  const std::string out = readFile(out_path);
  std::filesystem::remove(out_path);
  const auto records = jsonLines(out);  // valid JSON, every line
  ASSERT_GE(records.size(), 1u) << err;
  ASSERT_LE(records.size(), 5u);
  for (std::size_t r = 0; r < records.size(); ++r) {
    EXPECT_EQ(records[r]["rank"], r + 1);
    if (r > 0) {
      EXPECT_GE(records[r - 1]["qows"].get<double>(), records[r]["qows"].get<double>());
    }
  }
  expectEvalReproduces(mesh, out);
}

TEST_F(PlanCli, EvalSnapsContactsWithoutNormalAndSaysByHowFar) {
  // Grasps from plan (on the surface, face normals), then moved off the surface along their
  // normals by known distances and written without normals.
  const CliRun plan = graspq("plan --mesh " + example("ellipsoid.off") + " --contacts 4 --samples 200 --top 3");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const auto planned = jsonLines(plan.out);
  ASSERT_EQ(planned.size(), 3u);
  const std::array<double, 4> offsets = {0.002, 0.0, 0.001, 0.0005};
  std::string lines;
  for (const nlohmann::json& record : planned) {
    nlohmann::json grasp = {{"id", record["id"]}, {"contacts", nlohmann::json::array()}};
    for (std::size_t k = 0; k < 4; ++k) {
      nlohmann::json contact = record["contacts"][k];
      if (k == 1) {  // this one keeps its normal: not snapped
        grasp["contacts"].push_back(contact);
        continue;
      }
      for (std::size_t i = 0; i < 3; ++i) {
        contact["position"][i] = contact["position"][i].get<double>() + offsets[k] * contact["normal"][i].get<double>();
      }
      contact.erase("normal");
      grasp["contacts"].push_back(contact);
    }
    lines += grasp.dump() + "\n";
  }
  const CliRun eval = evalOnEllipsoid(lines, "snap.jsonl");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const auto records = jsonLines(eval.out);
  ASSERT_EQ(records.size(), 3u);
  std::string snapped_grasps;
  for (std::size_t g = 0; g < 3; ++g) {
    SCOPED_TRACE(records[g]["id"].get<std::string>());
    const nlohmann::json& snapped = records[g]["snapped"];
    ASSERT_EQ(snapped.size(), 3u);
    nlohmann::json grasp = {{"id", records[g]["id"]}, {"contacts", planned[g]["contacts"]}};
    std::size_t s = 0;
    for (std::size_t k : {0u, 2u, 3u}) {
      EXPECT_EQ(snapped[s]["contact"], k);
      // The ellipsoid is convex: a point moved out along a face normal projects back where it was.
      EXPECT_NEAR(snapped[s]["distance"].get<double>(), std::abs(offsets[k]), 1e-12);
      for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(snapped[s]["position"][i].get<double>(), planned[g]["contacts"][k]["position"][i].get<double>(),
                    1e-12);
        EXPECT_NEAR(snapped[s]["normal"][i].get<double>(), planned[g]["contacts"][k]["normal"][i].get<double>(), 1e-12);
      }
      grasp["contacts"][k] = {{"position", snapped[s]["position"]}, {"normal", snapped[s]["normal"]}};
      ++s;
    }
    // Same grasp, so the same values up to the rounding of the snapped positions.
    EXPECT_NEAR(records[g]["qows"].get<double>(), planned[g]["qows"].get<double>(),
                1e-9 * planned[g]["qows"].get<double>());
    EXPECT_NEAR(records[g]["q1"].get<double>(), planned[g]["q1"].get<double>(), 1e-9 * planned[g]["q1"].get<double>());
    snapped_grasps += grasp.dump() + "\n";
  }
  // The snapped contacts as reported, given explicitly: exactly the values of the snapped run.
  const CliRun again = evalOnEllipsoid(snapped_grasps, "snapped.jsonl");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto explicit_records = jsonLines(again.out);
  ASSERT_EQ(explicit_records.size(), 3u);
  for (std::size_t g = 0; g < 3; ++g) {
    EXPECT_FALSE(explicit_records[g].contains("snapped"));
    EXPECT_EQ(explicit_records[g]["qows"].get<double>(), records[g]["qows"].get<double>());
    EXPECT_EQ(explicit_records[g]["q1"].get<double>(), records[g]["q1"].get<double>());
  }
}

}  // namespace
}  // namespace graspq
