// graspq eval: bounds on its flags, per-grasp work limits as records, records written as they
// are computed, SIGTERM stops it cleanly.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.h"
#include "support/files.h"
#include "support/paths.h"

namespace graspq {
namespace {

using namespace graspq::testing;

class EvalLimitsCli : public CliTest {};

std::filesystem::path temporaryPath(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("graspq-eval-limits-" + std::to_string(getpid()) + "-" + name);
}

TEST_F(EvalLimitsCli, FlagsOutsideTheirBoundsAreRefusedWithAClearMessage) {
  const std::string mesh = " --mesh " + example("ellipsoid.off"), grasps = " --grasps " + example("ellipsoid.grasps.jsonl");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"eval --cone-edges 1000000", "friction cone edges must be in [3, 4096], got 1000000"},
      {"eval --cone-edges 4097", "friction cone edges must be in [3, 4096], got 4097"},
      {"eval --friction 1e155", "friction coefficient must be finite and > 0, at most 1e6, got 1e+155"},
      {"eval --friction 1000001", "at most 1e6"},
      {"eval --max-facets 0", "max_facets must be >= 1"},
      {"eval --max-points 0", "max_points must be >= 1"},
      {"eval --time-limit-ms -1", "time limit must be finite and >= 0"},
      {"plan --contacts 4 --friction 1e200", "at most 1e6"},
  };
  for (const auto& [arguments, expected] : cases) {
    SCOPED_TRACE(arguments);
    const CliRun run = graspq(arguments + mesh + (arguments.starts_with("eval") ? grasps : ""));
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
    EXPECT_NE(run.err.find("graspq: error: "), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
  }
}

TEST_F(EvalLimitsCli, AGraspPastALimitIsItsOwnRecordAndTheOthersAreEvaluated) {
  // The example grasp "four-finger-d16" has 4 contacts at d = 16: 64 points; the others at most 40.
  const CliRun run = graspq("eval --max-points 40 --mesh " + example("ellipsoid.off") + " --grasps " +
                            example("ellipsoid.grasps.jsonl"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto records = jsonLines(run.out);
  ASSERT_EQ(records.size(), 10u);
  std::size_t limited = 0, evaluated = 0;
  for (const nlohmann::json& r : records) {
    if (r["status"] == "limit_exceeded") {
      ++limited;
      EXPECT_GT(r["cone_edges"].get<int>(), 8) << r;
      EXPECT_NE(r["message"].get<std::string>().find("--max-points"), std::string::npos) << r;
    } else {
      ++evaluated;
      EXPECT_TRUE(r["status"] == "ok" || r["status"] == "not_force_closure") << r;
    }
  }
  EXPECT_GE(limited, 1u);
  EXPECT_GE(evaluated, 8u);
  EXPECT_NE(run.err.find(std::to_string(limited) + " stopped by a limit"), std::string::npos) << run.err;
}

TEST_F(EvalLimitsCli, SigtermStopsEvalAndLeavesCompleteRecordsOfWhatItFinished) {
  // A batch that takes minutes with brute: the example's grasps, 400 times over.
  const auto grasps_path = temporaryPath("batch.jsonl");
  const auto out_path = temporaryPath("out.jsonl");
  std::size_t total = 0;
  {
    std::ifstream in(example("ellipsoid.grasps.jsonl"));
    std::vector<nlohmann::json> lines;
    for (std::string line; std::getline(in, line);) {
      if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
    }
    std::ofstream out(grasps_path);
    for (int copy = 0; copy < 400; ++copy) {
      for (nlohmann::json grasp : lines) {
        grasp["id"] = grasp["id"].get<std::string>() + "-" + std::to_string(copy);
        out << grasp.dump() << "\n";
        ++total;
      }
    }
  }
  const int out_fd = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(out_fd, 0);
  int err_pipe[2];
  ASSERT_EQ(pipe(err_pipe), 0);
  const std::string cli = cliPath().string(), mesh = example("ellipsoid.off"), grasps = grasps_path.string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // only async-signal-safe calls until exec
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_fd);
    close(err_pipe[0]);
    close(err_pipe[1]);
    execl(cli.c_str(), cli.c_str(), "eval", "--mesh", mesh.c_str(), "--grasps", grasps.c_str(), "--method", "brute",
          "--progress-interval", "0.05", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out_fd);
  close(err_pipe[1]);
  // Once a progress line says some grasps were written, send SIGTERM.
  const std::regex progress(R"(graspq: eval: (\d+) of (\d+) grasps)");
  std::string err, pending;
  bool terminated = false;
  for (;;) {
    pollfd watch{err_pipe[0], POLLIN, 0};
    if (poll(&watch, 1, 60'000) <= 0) {  // a safety net against a hang, not a timing assertion
      kill(child, SIGKILL);
      ADD_FAILURE() << "no output from graspq eval for 60 s; stderr so far:\n" << err;
      break;
    }
    char buffer[4096];
    const ssize_t n = read(err_pipe[0], buffer, sizeof buffer);
    if (n <= 0) break;
    err.append(buffer, static_cast<std::size_t>(n));
    pending.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t end; !terminated && (end = pending.find('\n')) != std::string::npos; pending.erase(0, end + 1)) {
      if (std::regex_search(pending.substr(0, end), progress)) {
        ASSERT_EQ(kill(child, SIGTERM), 0);
        terminated = true;
      }
    }
  }
  close(err_pipe[0]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  std::filesystem::remove(grasps_path);
  ASSERT_TRUE(terminated) << err;
  ASSERT_TRUE(WIFEXITED(status)) << "graspq did not exit by itself; stderr:\n" << err;
  EXPECT_EQ(WEXITSTATUS(status), 143) << err;
  const std::regex stopped(R"(graspq: interrupted by SIGTERM: evaluated (\d+) of (\d+) grasps)");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(err, match, stopped)) << err;
  const std::size_t done = std::stoul(match[1].str());
  EXPECT_EQ(std::stoul(match[2].str()), total);
  EXPECT_LT(done, total);
  const std::string out = readFile(out_path);
  std::filesystem::remove(out_path);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back(), '\n');
  const auto records = jsonLines(out);  // every line complete, valid JSON
  ASSERT_EQ(records.size(), done);
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_TRUE(records[i].contains("status")) << records[i];
    EXPECT_NE(records[i]["id"].get<std::string>().rfind("-" + std::to_string(i / 10)), std::string::npos);
  }
}

}  // namespace
}  // namespace graspq
