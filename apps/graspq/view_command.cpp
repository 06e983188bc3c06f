#include "view_command.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "cli_common.h"
#include "view_page.h"

namespace graspq::cli {

CLI::App* addViewCommand(CLI::App& app, ViewArguments& a) {
  CLI::App* command = addMeshCommand(app, "view",
                                     "write one self-contained HTML page (three.js, no network) showing the mesh, the "
                                     "grasps with their friction cones, their metrics and a disturbance-force surface",
                                     a.mesh);
  command
      ->add_option("--grasps,-g", a.grasps, "grasp file: JSON Lines, or a JSON array of grasps; - reads standard input")
      ->required();
  command->add_option("--results,-r", a.results, "graspq eval records (JSON Lines), matched to the grasps by id");
  command->add_option("--surface,-s", a.surface, "a disturbance-force surface written by graspq surface (PLY)");
  command->add_option("--title", a.title, "the page's title (default: the mesh's file name)");
  command->add_option("--friction,--mu", a.friction, "friction coefficient of the cones drawn (a grasp's \"friction\" overrides)")
      ->default_val(0.5);
  command->add_option("--cone-edges,-d", a.cone_edges, "friction cone edges d (a grasp's \"cone_edges\" overrides)")
      ->default_val(8);
  addContactModelOptions(command, a.contact_model, a.torsional_friction);
  command->add_option("--out,-o", a.out, "the HTML page to write")->required();
  return command;
}

int runView(const ViewArguments& arguments) {
  // Fail before reading anything when the page script is not built in.
  view::requireViewer();
  FrictionModel model;
  model.friction = arguments.friction;
  model.cone_edges = arguments.cone_edges;
  std::optional<ContactModel> contact_model;
  if (!arguments.contact_model.empty()) contact_model = parseContactModel(arguments.contact_model);
  model.contact = contact_model.value_or(ContactModel::kHard);
  model.torsional_friction = arguments.torsional_friction;
  validateFrictionModel(model);
  const auto owned = loadObject(arguments.mesh);
  view::ViewInput input;
  input.object = owned.get();
  input.mesh_name = std::filesystem::path(arguments.mesh.mesh).filename().string();
  input.title = arguments.title.empty() ? input.mesh_name : arguments.title;
  input.grasps = view::readViewGrasps(arguments.grasps, *owned, arguments.friction, arguments.cone_edges, input.warnings);
  // The page shows them, gamma as eval evaluates it (the object's default when not given).
  view::applyContactModel(input.grasps, contact_model, torsionalFriction(model, owned->properties().rho));
  const std::size_t skipped_grasps = input.warnings.size();
  std::size_t skipped_results = 0;
  if (!arguments.results.empty()) {
    const std::size_t before = input.warnings.size();
    const std::vector<nlohmann::json> results = view::readResults(arguments.results, input.warnings);
    skipped_results = input.warnings.size() - before;
    view::matchResults(input.grasps, results, input.warnings);
    input.results_name = std::filesystem::path(arguments.results).filename().string();
  }
  if (!arguments.surface.empty()) input.surface = view::readSurfacePly(arguments.surface);
  for (const std::string& w : input.warnings) warn(w);
  view::writeViewPage(input, arguments.out);
  std::cerr << "graspq: wrote " << arguments.out << " (" << input.grasps.size() << " grasps"
            << (input.surface ? ", a disturbance surface" : "") << "; three.js " << view::threeVersion() << ")\n";
  return skipped_grasps + skipped_results > 0 ? 2 : 0;
}

}  // namespace graspq::cli
