// The graspq subcommands: each takes its parsed options and returns the process exit code.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "graspq/grasp/evaluation.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"

namespace graspq::cli {

struct MeshArguments {
  std::string mesh;
  bool lenient_stl = false;
};

/// Arguments of the check of user-given contacts against the surface (ContactCheckOptions).
struct ContactCheckArguments {
  double normal_tolerance_deg = 30.0;
  std::optional<double> distance_tolerance;  // default: 1% of the bounding-box diagonal
  ContactCheckOptions options() const {
    return {.enabled = true, .normal_tolerance_deg = normal_tolerance_deg, .distance_tolerance = distance_tolerance};
  }
};

struct InfoArguments {
  MeshArguments mesh;
  int cone_edges = 8;
};

struct EvalArguments {
  MeshArguments mesh;
  std::string grasps;
  std::string metrics;  // empty: every metric of q1, qows, qellipsoid the method computes
  std::string method = "support";
  std::string ows_vertices = "all";
  std::string ows_model = "vertex";
  std::string gws = "l1";
  std::size_t memory_budget_mib = 8192;
  std::string tws;
  double friction = 0.5;
  int cone_edges = 8;
  std::optional<double> torque_scale;
  std::string cone_convention = "unit-edges";
  std::string contact_model;  ///< empty: not named (hard; jaw grasps soft)
  std::vector<double> wrench;   // fx,fy,fz,tx,ty,tz for metric resistance
  std::vector<double> gravity;  // gx,gy,gz (with mass): the object's weight at its centre of mass
  std::optional<double> mass;
  std::optional<double> torsional_friction;  // not given: the object's default
  std::string format = "jsonl";
  int threads = 1;
  ContactCheckArguments contact_check;
  std::size_t max_points = 65535;  // per-grasp work limits (EvaluationOptions)
  std::size_t max_facets = 200000;
  double time_limit_ms = 0.0;
  double progress_interval_s = 5.0;
};

int runInfo(const InfoArguments& arguments);
int runEval(const EvalArguments& arguments);

}  // namespace graspq::cli
