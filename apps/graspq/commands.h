// The graspq subcommands: each takes its parsed options and returns the process exit code.
#pragma once

#include <optional>
#include <string>

#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"

namespace graspq::cli {

struct MeshArguments {
  std::string mesh;
  bool lenient_stl = false;
};

struct InfoArguments {
  MeshArguments mesh;
  int cone_edges = 8;
};

struct EvalArguments {
  MeshArguments mesh;
  std::string grasps;
  std::string metrics = "q1,qows";
  std::string method = "brute";
  double friction = 0.5;
  int cone_edges = 8;
  std::optional<double> torque_scale;
  std::string cone_convention = "unit-edges";
  std::string format = "jsonl";
};

int runInfo(const InfoArguments& arguments);
int runEval(const EvalArguments& arguments);

}  // namespace graspq::cli
