// graspq plan: sample candidate grasps on a mesh, evaluate them in parallel, write the best K
// (docs/planning.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "commands.h"
#include "robust_command.h"

namespace CLI {
class App;
}

namespace graspq::cli {

struct PlanArguments {
  MeshArguments mesh;
  std::optional<int> contacts;  // required for --gripper contacts; jaws: 2
  long long samples = 1000;  // signed, so that a negative value gets a clear message
  long long top = 10;
  std::string metric = "qows";
  std::uint64_t seed = 1;
  int threads = 0;  // 0: the hardware concurrency
  double min_separation = 0.0;
  std::string sampler = "uniform";
  double friction = 0.5;
  int cone_edges = 8;
  std::string ows_model = "vertex";
  std::string gws = "l1";  // --gws (cli_common's addGwsOption)
  std::string gripper = "contacts";
  double max_width = 0.0;  // --gripper jaw
  std::string contact_model;  // --contact-model (cli_common's addContactModelOptions; empty: hard, soft for jaws)
  std::optional<double> torsional_friction;  // not given: the object's default
  double progress_interval_s = 5.0;  // between plain progress lines when stderr is not a terminal
  // --robust-samples S > 0: rank by the robust mean of --metric (docs/robust.md, "plan")
  long long robust_samples = 0;
  long long robust_candidates = 0;  // 0: 4 K
  PerturbationArguments robust_sigmas;
};

/// Registers `plan` and its options on `app`.
CLI::App* addPlanCommand(CLI::App& app, PlanArguments& arguments);

/// Exit code 0, or 130 when SIGINT stopped the run (the ranking so far is still written).
int runPlan(const PlanArguments& arguments);

}  // namespace graspq::cli
