// graspq compare: Q1 against Q_OWS over a set of grasps (the Fig. 6 experiment of Liu and Carpin's OWS paper, CASE 2015):
// Kendall's tau-b between the two rankings, and the pairs the two metrics order most differently,
// each grasp with the largest disturbance it resists and the disturbance that limits it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "commands.h"

namespace CLI {
class App;
}

namespace graspq::cli {

struct CompareArguments {
  MeshArguments mesh;
  std::string grasps;      // a grasp file (JSON Lines), or empty with sample > 0
  int sample = 0;          // grasps to sample instead (uniform by area, face normals)
  int contacts = 4;        // contacts per sampled grasp
  std::uint64_t seed = 1;  // of the sampler
  double friction = 0.5;
  int cone_edges = 8;
  std::string ows_model = "vertex";
  std::string gws = "l1";  // --gws: the GWS of Q1, Q_OWS and the limiting disturbances
  std::string contact_model;  // empty: hard, soft for jaw grasps; a grasp's or contact's own overrides
  std::optional<double> torsional_friction;  // not given: the object's default
  ContactCheckArguments contact_check;  // grasps of a file only (sampled ones are on the surface)
  std::size_t top_pairs = 5;
  std::string format = "json";
};

/// Adds the `compare` subcommand and its options to `app`, bound to `arguments`.
CLI::App* addCompareCommand(CLI::App& app, CompareArguments& arguments);

/// Exit codes: 0; 2 when some lines of the grasp file are malformed (the others are compared);
/// 1 invalid input (graspq: error: ...).
int runCompare(const CompareArguments& arguments);

}  // namespace graspq::cli
