#include "cli_common.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace graspq::cli {

void addMeshOptions(CLI::App* command, MeshArguments& mesh) {
  command->add_option("--mesh,-m", mesh.mesh, "object mesh: OFF, STL, OBJ, PLY (anything assimp reads)")->required();
  command->add_flag("--lenient-stl", mesh.lenient_stl,
                    "read STL files that break the format's soft rules (stored normals against the winding, "
                    "mismatched 'solid' names, ASCII text of a binary file's size), with warnings");
}

CLI::App* addMeshCommand(CLI::App& app, const std::string& name, const std::string& description, MeshArguments& mesh) {
  CLI::App* command = app.add_subcommand(name, description);
  addMeshOptions(command, mesh);
  return command;
}

void warn(const std::string& message) { std::cerr << "graspq: warning: " << message << "\n"; }

void GraspWarnings::add(const std::string& message) {
  if (count_++ < limit_) warn(message);
}

void GraspWarnings::finish(const std::string& where) {
  if (count_ > limit_) {
    warn(std::to_string(count_ - limit_) + " more warnings about grasps not shown (" + std::to_string(count_) +
         " in all; " + where + ")");
  }
}

void addContactCheckOptions(CLI::App* command, ContactCheckArguments& arguments) {
  command
      ->add_option("--normal-tolerance-deg", arguments.normal_tolerance_deg,
                   "warn when a contact's normal is farther than this from the surface normal at the closest surface "
                   "point (more than 90: the grasp is an error)")
      ->default_val(30.0);
  command->add_option("--distance-tolerance", arguments.distance_tolerance,
                      "warn when a contact is farther than this from the surface, or snapping moved it farther (mesh "
                      "units; default: 1% of the bounding-box diagonal)");
}

void addOwsModelOption(CLI::App* command, std::string& ows_model) {
  command
      ->add_option("--ows-model", ows_model,
                   "OWS: vertex (cones of the vertex normals, Liu and Carpin) or face (cones of each triangle's own "
                   "normal at its corners: independent of how flat faces are tessellated; docs/ows-model.md)")
      ->check(CLI::IsMember({"vertex", "face"}))
      ->default_val("vertex");
}

void addGwsOption(CLI::App* command, std::string& gws) {
  command
      ->add_option("--gws", gws,
                   "grasp wrench space: l1 (the normal forces sum to at most 1: the hull of the contacts' wrenches) "
                   "or linf (each normal force at most 1: GraspIt!'s L-infinity GWS, methods support and brute)")
      ->check(CLI::IsMember({"l1", "linf"}))
      ->default_val("l1");
}

void ContactModelArguments::applyTo(FrictionModel& model) const {
  model.contact = parseContactModel(contact_model.empty() ? "hard" : contact_model);
  model.torsional_friction = torsional_friction;
}

void ContactModelArguments::applyTo(EvaluationOptions& options) const {
  applyTo(options.friction);
  if (!contact_model.empty()) options.jaw_contact_model = options.friction.contact;
}

void addContactModelOptions(CLI::App* command, std::string& contact_model, double& torsional_friction, bool per_grasp,
                            bool several) {
  const std::string overrides = per_grasp ? "; a grasp's or contact's \"contact_model\" overrides" : "";
  CLI::Option* model = command->add_option(
      "--contact-model", contact_model,
      std::string(several ? "comma-separated contact models, each timed on the same grasps: " : "") +
          "hard (point contact with friction), soft (adds a torsional moment about the normal, |tau| <= "
          "--torsional-friction times the normal force) or frictionless (normal force only; --friction 0 allowed); "
          "default hard, and soft for jaw grasps" +
          overrides);
  if (!several) model->check(CLI::IsMember({"hard", "soft", "frictionless"}));
  command
      ->add_option("--torsional-friction", torsional_friction,
                   std::string("soft contacts: gamma >= 0, a length in the mesh's unit: |torsion| <= gamma times the "
                               "normal force") +
                       (per_grasp ? " (a grasp's \"torsional_friction\" overrides)" : ""))
      ->default_val(FrictionModel::kDefaultTorsionalFriction);
}

std::unique_ptr<const GraspedObject> loadObject(const MeshArguments& arguments) {
  LoadedObject loaded;
  try {
    loaded = graspq::loadObject(arguments.mesh, MeshLoadOptions{.strict_stl = !arguments.lenient_stl});
  } catch (const StrictStlError& e) {
    throw InputError(std::string(e.what()) + "; use --lenient-stl to read it anyway");
  }
  for (const std::string& w : loaded.warnings) warn(w);
  return std::move(loaded.object);
}

std::string formatValue(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

void printTable(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::string line;
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      line += rows[r][c] + std::string(widths[c] - rows[r][c].size() + (c + 1 < rows[r].size() ? 2 : 0), ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::cout << line << "\n";
    if (r == 0) std::cout << std::string(line.size(), '-') << "\n";
  }
}

}  // namespace graspq::cli
