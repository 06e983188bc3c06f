// graspq view: one self-contained HTML page (three.js bundled in, no network) that shows a mesh,
// its grasps with their contacts, normals and friction cones, a sortable table of their metrics
// and a disturbance-force surface (docs/viewer.md).
#pragma once

#include <optional>
#include <string>

#include "commands.h"

namespace CLI {
class App;
}

namespace graspq::cli {

struct ViewArguments {
  MeshArguments mesh;
  std::string grasps;    // JSON Lines grasp file
  std::string results;   // optional: `graspq eval` records, matched by id
  std::string surface;   // optional: the PLY of `graspq surface`
  std::string title;     // default: the mesh's file name
  double friction = 0.5;
  int cone_edges = 8;
  std::string contact_model;  // of grasps without their own "contact_model" (empty: hard, soft for jaw grasps; frictionless: no cone drawn)
  std::optional<double> torsional_friction;  // not given: the object's default
  std::string out;
};

/// Adds the `view` subcommand and its options to `app`, bound to `arguments`.
CLI::App* addViewCommand(CLI::App& app, ViewArguments& arguments);

/// Exit codes: 0 page written; 2 page written but some lines of the grasp or results file were
/// skipped (warnings on stderr and on the page); 1 invalid input or a graspq built without the
/// viewer (graspq: error: ...).
int runView(const ViewArguments& arguments);

}  // namespace graspq::cli
