// graspq robust: the robust quality of the grasps of a file: every eval option, plus S perturbed
// copies of each grasp (object pose, friction, contact normals) and the statistics of their
// metrics (docs/robust.md).
#pragma once

#include <cstdint>
#include <string>

#include "commands.h"
#include "graspq/grasp/robust.h"

namespace CLI {
class App;
}

namespace graspq::cli {

/// The perturbation flags of robust and plan --robust-samples (--sigma-position, ...).
struct PerturbationArguments {
  double sigma_position = 0.0;  // mesh units
  double sigma_rotation_deg = 0.0;
  double sigma_friction = 0.0;
  double sigma_normal_deg = 0.0;
};

/// Adds --sigma-position, --sigma-rotation, --sigma-friction, --sigma-normal.
void addPerturbationOptions(CLI::App* command, PerturbationArguments& arguments);

/// The robust options of S = `samples` and the flags, validated, the messages naming the flags
/// (`samples_flag` for S).
RobustOptions robustOptions(long long samples, const PerturbationArguments& sigmas, std::uint64_t seed,
                            const std::string& samples_flag = "--samples");

struct RobustArguments {
  EvalArguments eval;     // every option of eval, registered by addEvalOptions()
  long long samples = 0;  // signed, so that a negative value gets a clear message
  PerturbationArguments sigmas;
  std::uint64_t seed = 1;
};

/// Registers `robust` and its options on `app`.
CLI::App* addRobustCommand(CLI::App& app, RobustArguments& arguments);

/// Exit code 0, 2 when a grasp line was malformed or invalid (as eval).
int runRobust(const RobustArguments& arguments);

}  // namespace graspq::cli
