#include "cli_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "graspq/grasp/task_wrench_file.h"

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
                   "or linf (each normal force at most 1: GraspIt!'s L-infinity GWS; eval, robust and bench: methods "
                   "support and brute)")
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

void addContactModelOptions(CLI::App* command, std::string& contact_model, std::optional<double>& torsional_friction, bool per_grasp,
                            bool several) {
  const std::string overrides = per_grasp ? "; a grasp's or contact's \"contact_model\" overrides" : "";
  CLI::Option* model = command->add_option(
      "--contact-model", contact_model,
      std::string(several ? "comma-separated contact models, each timed on the same grasps: " : "") +
          "hard (point contact with friction), soft (adds a torsional moment about the normal, |tau| <= "
          "--torsional-friction times the normal force) or frictionless (normal force only; --friction 0 allowed); " +
          // several: bench, whose jaw grasps come only from --grasp-file
          std::string(several ? "default hard, and soft for the jaw grasps of --grasp-file"
                              : "default hard, and soft for jaw grasps") +
          overrides);
  if (!several) model->check(CLI::IsMember({"hard", "soft", "frictionless"}));
  command
      ->add_option("--torsional-friction", torsional_friction,
                   std::string("soft contacts: gamma >= 0, a length in the mesh's unit: |torsion| <= gamma times the "
                               "normal force (default: 1% of the object's rho, whatever the mesh's unit)") +
                       (per_grasp ? " (a grasp's \"torsional_friction\" overrides)" : ""));
}

void addEvalOptions(CLI::App* command, EvalArguments& eval) {
  command->add_option("--grasps,-g", eval.grasps,
                           "grasp file: JSON Lines (one grasp a line) or a JSON array of grasps; - reads standard input")
      ->required();
  command->add_option("--metric", eval.metrics,
                           "comma-separated metrics: q1, qows, qellipsoid, qtws, msv, isotropy, resistance, volume "
                           "(default: q1 and qows, or qellipsoid for the ellipsoid methods; qtws is added when --tws "
                           "is given; resistance needs --wrench or --gravity with --mass)");
  command->add_option("--method", eval.method,
                           "support (exact, fastest), pqh (Q1), paper (Q_OWS, Algorithm 1), brute (full qhull), "
                           "ellipsoid-qhull, ellipsoid-partial (approximate, Borst et al.)")
      ->default_val("support");
  command->add_option("--ows-vertices", eval.ows_vertices,
                           "paper: associate all OWS points (exact) or hull = V(CH(OWS)) by qhull, as in the paper")
      ->check(CLI::IsMember({"all", "hull"}))
      ->default_val("all");
  addOwsModelOption(command, eval.ows_model);
  addGwsOption(command, eval.gws);
  addContactCheckOptions(command, eval.contact_check);
  command->add_option("--memory-budget", eval.memory_budget_mib, "MiB allowed for the OWS points (a grasp past it: limit_exceeded) and for CH(OWS) with --ows-vertices hull")
      ->default_val(8192);
  command->add_option("--tws", eval.tws,
                           "task wrench space: a file of wrenches, one 'fx fy fz tx ty tz' a line (metric qtws)");
  command->add_option("--friction,--mu", eval.friction, "friction coefficient mu > 0 (a grasp's \"friction\" overrides)")
      ->default_val(0.5);
  command->add_option("--cone-edges,-d", eval.cone_edges, "friction cone edges d >= 3 (a grasp's \"cone_edges\" overrides)")
      ->default_val(8);
  command->add_option("--torque-scale", eval.torque_scale, "divide torques by this length for Q1 (default: rho)");
  command->add_option("--cone-convention", eval.cone_convention,
                           "unit-edges (unit forces, the paper) or unit-normal (GraspIt!/Dex-Net)")
      ->check(CLI::IsMember({"unit-edges", "unit-normal"}))
      ->default_val("unit-edges");
  addContactModelOptions(command, eval.contact_model, eval.torsional_friction);
  CLI::Option* wrench = command->add_option("--wrench", eval.wrench,
                           "metric resistance: the wrench to resist, fx,fy,fz,tx,ty,tz (torque about the centre of mass)")
      ->delimiter(',')
      ->expected(6);
  CLI::Option* gravity = command->add_option("--gravity", eval.gravity,
                           "metric resistance: the object's weight m g at its centre of mass, with --mass: gx,gy,gz")
      ->delimiter(',')
      ->expected(3)
      ->excludes(wrench);
  command->add_option("--mass", eval.mass, "the object's mass m > 0 (with --gravity)")->needs(gravity);
  gravity->needs("--mass");
  command->add_option("--format", eval.format, "jsonl (machine-readable) or table (for people)")
      ->check(CLI::IsMember({"jsonl", "table"}))
      ->default_val("jsonl");
  command->add_option("--threads,-j", eval.threads,
                           "grasps evaluated in parallel (the records and their order do not depend on it)")
      ->default_val(1);
  command->add_option("--max-points", eval.max_points,
                           "per grasp: most GWS points (contacts x cone edges); beyond: status limit_exceeded")
      ->default_val(eval.max_points);
  command->add_option("--max-facets", eval.max_facets,
                           "per grasp: most hull facets a method may create; beyond: status limit_exceeded")
      ->default_val(eval.max_facets);
  command->add_option("--time-limit-ms", eval.time_limit_ms,
                           "per grasp: stop a method after this many ms, status time_limit (0: no limit)")
      ->default_val(0);
  command->add_option("--progress-interval", eval.progress_interval_s,
                           "seconds between progress lines on stderr (0: none)")
      ->default_val(eval.progress_interval_s);
}

EvaluationOptions evaluationOptions(const EvalArguments& arguments) {
  EvaluationOptions options;
  options.method = parseMethod(arguments.method);
  if (!arguments.tws.empty()) {
    options.task_wrenches = std::make_shared<const WrenchPoints>(readTaskWrenchFile(arguments.tws));
  }
  if (arguments.metrics.empty()) {
    options.metrics = methodMetrics(options.method);
    options.metrics.qtws = options.metrics.qtws && options.task_wrenches;
  } else {
    options.metrics = parseMetricList(arguments.metrics);
    if (options.metrics.qtws && !options.task_wrenches) {
      throw InputError("metric qtws needs a task wrench space (--tws FILE)");
    }
  }
  options.ows_vertices = parseOwsVertices(arguments.ows_vertices);
  options.ows_model = parseOwsModel(arguments.ows_model);
  options.gws = parseGwsNorm(arguments.gws);
  options.memory_budget_bytes = arguments.memory_budget_mib << 20;
  options.friction.friction = arguments.friction;
  options.friction.cone_edges = arguments.cone_edges;
  options.friction.convention = parseConeConvention(arguments.cone_convention);
  if (!arguments.contact_model.empty()) {  // a named model applies to jaw grasps too
    options.friction.contact = parseContactModel(arguments.contact_model);
    options.jaw_contact_model = options.friction.contact;
  }
  options.friction.torsional_friction = arguments.torsional_friction;
  options.torque_scale = arguments.torque_scale;
  options.max_points = arguments.max_points;
  options.max_facets = arguments.max_facets;
  options.time_limit_ms = arguments.time_limit_ms;
  if (!arguments.wrench.empty()) {
    options.resistance_wrench = Wrench(Eigen::Map<const Wrench>(arguments.wrench.data()));
  } else if (!arguments.gravity.empty()) {
    if (!arguments.mass) throw InputError("--gravity needs --mass");
    options.resistance_wrench =
        weightWrench(Eigen::Vector3d(arguments.gravity[0], arguments.gravity[1], arguments.gravity[2]), *arguments.mass);
  }
  if (options.metrics.resistance && !options.resistance_wrench) {
    throw InputError("metric resistance needs a wrench to resist (--wrench, or --gravity with --mass)");
  }
  return options;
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

EvalInputs readEvalInputs(const EvalArguments& arguments) {
  EvalInputs inputs;
  inputs.options = evaluationOptions(arguments);
  if (arguments.threads < 1) throw InputError("--threads must be >= 1, got " + std::to_string(arguments.threads));
  validateEvaluationOptions(inputs.options);
  inputs.check = arguments.contact_check.options();
  validateContactCheckOptions(inputs.check);
  // Before the mesh, to fail fast; on the threads the evaluation will use.
  inputs.lines = readGraspFile(arguments.grasps, arguments.threads);
  inputs.object = loadObject(arguments.mesh);
  return inputs;
}

void appendMetricColumns(std::vector<std::string>& header, const MetricSelection& metrics, const std::string& suffix) {
  for (const NamedValue<Metric>& metric : metricNames()) {
    if (metrics.has(metric.value)) header.push_back(std::string(metric.name) + suffix);
  }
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
