// graspq surface: the disturbance-force surface of one grasp (Figs. 7 and 8 of Liu and Carpin's OWS paper, CASE 2015) as
// PLY, with its volume, extremes and the Q_OWS check at the OWS edge directions as JSON.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "commands.h"
#include "graspq/grasp/grasp_file.h"

namespace CLI {
class App;
}

namespace graspq::cli {

struct SurfaceArguments {
  MeshArguments mesh;
  std::string grasp;  // one grasp: a JSON object, a JSON array of grasps, or a JSON Lines file
  std::string id;     // pick this grasp (default: the first)
  std::size_t directions = 2562;
  double friction = 0.5;
  int cone_edges = 8;
  std::string cone = "polyhedral";
  double angular_tolerance = 1e-9;
  std::string ows_model = "vertex";  // of "q_ows"; the surface is of the vertex cones either way
  std::string gws = "l1";            // --gws: the GWS norm of the surface, its check, q1 and q_ows
  std::string contact_model;  // empty: hard, soft for jaw grasps; the grasp's or a contact's own overrides
  std::optional<double> torsional_friction;  // not given: the object's default
  ContactCheckArguments contact_check;
  std::string ply;
};

/// Adds the `surface` subcommand and its options to `app`, bound to `arguments`.
CLI::App* addSurfaceCommand(CLI::App& app, SurfaceArguments& arguments);

/// Exit codes: 0 surface written; 2 no surface (the grasp is not force closure, or qhull failed:
/// the JSON on stdout says which); 1 invalid input (graspq: error: ...).
int runSurface(const SurfaceArguments& arguments);

/// The grasp of a file holding one grasp object, an array of grasps, or JSON Lines: the one whose
/// id is `id`, or the first when `id` is empty.
/// @throws InputError naming the file when it cannot be read, holds no (such) grasp, or the chosen
/// grasp is malformed.
GraspSpec readOneGrasp(const std::string& path, const std::string& id);

}  // namespace graspq::cli
