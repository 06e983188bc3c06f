#include "surface_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "graspq/grasp/surface_analysis.h"

namespace graspq::cli {
namespace {

/// Viridis (matplotlib's perceptually uniform colormap) as a degree-6 polynomial fit in t in
/// [0, 1]; within 3/255 of the tabulated map in every channel.
std::array<unsigned char, 3> viridis(double t) {
  static constexpr double kCoefficients[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                                                 {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                                                 {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                                                 {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                                                 {6.228269936347081, 14.17993336680509, 56.69055260068105},
                                                 {4.776384997670288, -13.74514537774601, -65.35303263337234},
                                                 {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
  t = std::clamp(t, 0.0, 1.0);
  std::array<unsigned char, 3> rgb{};
  for (int c = 0; c < 3; ++c) {
    double value = 0.0;
    for (int i = 6; i >= 0; --i) value = value * t + kCoefficients[i][c];
    rgb[static_cast<std::size_t>(c)] = static_cast<unsigned char>(std::lround(std::clamp(value, 0.0, 1.0) * 255.0));
  }
  return rgb;
}

std::string readText(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(path + ": is a directory, not a grasp file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open grasp file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Writes the star-shaped surface: one vertex per direction with a finite I (at I(u) u, coloured
/// by I), the complete triangles; directions without a finite I and their triangles are left out.
void writePly(const std::string& path, const DisturbanceSurface& surface, const std::string& header_comment) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write the PLY file");
  const std::size_t n = surface.values.size();
  std::vector<int> index(n, -1);
  int kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(surface.values[i].intensity)) index[i] = kept++;
  }
  const double lo =
      surface.min_direction >= 0 ? surface.values[static_cast<std::size_t>(surface.min_direction)].intensity : 0.0;
  const double hi =
      surface.max_direction >= 0 ? surface.values[static_cast<std::size_t>(surface.max_direction)].intensity : 1.0;
  out << "ply\nformat ascii 1.0\n";
  std::istringstream comments(header_comment);
  for (std::string line; std::getline(comments, line);) out << "comment " << line << "\n";
  out << "element vertex " << kept << "\n"
      << "property double x\nproperty double y\nproperty double z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "property double intensity\n"
      << "element face " << surface.complete_triangles.size() << "\n"
      << "property list uchar int vertex_indices\n"
      << "end_header\n";
  char buffer[160];
  for (std::size_t i = 0; i < n; ++i) {
    if (index[i] < 0) continue;
    const double value = surface.values[i].intensity;
    const Eigen::Vector3d p = value * surface.sphere.directions.row(static_cast<Eigen::Index>(i)).transpose();
    const auto rgb = viridis(hi > lo ? (value - lo) / (hi - lo) : 0.5);
    std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g %d %d %d %.17g\n", p.x(), p.y(), p.z(), rgb[0], rgb[1],
                  rgb[2], value);
    out << buffer;
  }
  for (int t : surface.complete_triangles) {
    out << "3 " << index[static_cast<std::size_t>(surface.sphere.triangles(t, 0))] << " "
        << index[static_cast<std::size_t>(surface.sphere.triangles(t, 1))] << " "
        << index[static_cast<std::size_t>(surface.sphere.triangles(t, 2))] << "\n";
  }
  out.flush();
  if (!out) throw InputError(path + ": error while writing the PLY file");
}

}  // namespace

GraspSpec readOneGrasp(const std::string& path, const std::string& id) {
  const std::string text = readText(path);
  auto pick = [&](std::vector<GraspSpec> grasps) {
    if (grasps.empty()) throw InputError(path + ": holds no grasp");
    if (id.empty()) return grasps.front();
    for (GraspSpec& g : grasps) {
      if (g.id == id) return g;
    }
    throw InputError(path + ": no grasp with id '" + id + "' among its " + std::to_string(grasps.size()));
  };
  // One JSON document (an object, or an array of objects), possibly over several lines.
  nlohmann::json document = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!document.is_discarded()) {
    if (document.is_object()) return pick({parseGrasp(document, path, "grasp")});
    if (document.is_array()) {
      std::vector<GraspSpec> grasps;
      for (std::size_t i = 0; i < document.size(); ++i) {
        grasps.push_back(parseGrasp(document[i], path + ": grasp " + std::to_string(i), "grasp " + std::to_string(i)));
      }
      return pick(grasps);
    }
    throw InputError(path + ": a grasp file holds a JSON object, an array of them, or JSON Lines");
  }
  // Otherwise JSON Lines: the first grasp, or the one with the id; a malformed chosen line is an error.
  const std::vector<GraspLine> lines = readGraspFile(path);
  if (lines.empty()) throw InputError(path + ": holds no grasp");
  for (const GraspLine& line : lines) {
    if (!id.empty() && line.id != id) continue;
    if (!line.grasp) throw InputError(line.error);
    return *line.grasp;
  }
  throw InputError(path + ": no grasp with id '" + id + "' among its " + std::to_string(lines.size()) + " lines");
}

CLI::App* addSurfaceCommand(CLI::App& app, SurfaceArguments& a) {
  CLI::App* command =
      addMeshCommand(app, "surface",
                     "disturbance-force surface of one grasp as PLY, with its volume and the Q_OWS check as JSON "
                     "(Figs. 7 and 8 of Liu and Carpin's OWS paper, CASE 2015)",
                     a.mesh);
  command->add_option("--grasp,-g", a.grasp, "one grasp: a JSON object, an array of grasps, or a JSON Lines file")
      ->required();
  command->add_option("--id", a.id, "the grasp to take from the file (default: the first)");
  command
      ->add_option("--directions", a.directions,
                   "force directions: the vertices of an icosphere, 12, 42, 162, 642, 2562, 10242 or 40962")
      ->default_val(2562);
  command->add_option("--friction,--mu", a.friction, "friction coefficient mu > 0 (the grasp's \"friction\" overrides)")
      ->default_val(0.5);
  command
      ->add_option("--cone-edges,-d", a.cone_edges, "friction cone edges d >= 3 (the grasp's \"cone_edges\" overrides)")
      ->default_val(8);
  command
      ->add_option("--cone", a.cone,
                   "which cone of a vertex must contain a force direction: polyhedral (the d edges, the OWS's "
                   "model) or circular (the Coulomb cone)")
      ->check(CLI::IsMember({"polyhedral", "circular"}))
      ->default_val("polyhedral");
  command
      ->add_option("--angular-tolerance", a.angular_tolerance,
                   "radians by which the cones are widened so that a vertex's own edges are admitted")
      ->default_val(1e-9);
  addOwsModelOption(command, a.ows_model);
  addGwsOption(command, a.gws);
  addContactModelOptions(command, a.contact_model, a.torsional_friction);
  addContactCheckOptions(command, a.contact_check);
  command->add_option("--ply", a.ply, "output: the surface I(u) u as ASCII PLY, coloured by I (viridis)")->required();
  return command;
}

int runSurface(const SurfaceArguments& arguments) {
  SurfaceAnalysisOptions options;
  options.directions = arguments.directions;
  icosphereLevel(options.directions);  // before anything is read: fail fast
  options.disturbance.cone = parseAdmissibleCone(arguments.cone);
  options.disturbance.angular_tolerance = arguments.angular_tolerance;
  validateDisturbanceOptions(options.disturbance);
  options.friction.friction = arguments.friction;
  options.friction.cone_edges = arguments.cone_edges;
  if (!arguments.contact_model.empty()) {  // a named model applies to jaw grasps too, as in eval
    options.friction.contact = parseContactModel(arguments.contact_model);
    options.jaw_contact_model = options.friction.contact;
  }
  options.friction.torsional_friction = arguments.torsional_friction;
  const OwsModel ows_model = parseOwsModel(arguments.ows_model);
  options.gws = parseGwsNorm(arguments.gws);
  const ContactCheckOptions check = arguments.contact_check.options();
  validateContactCheckOptions(check);
  GraspSpec grasp = readOneGrasp(arguments.grasp, arguments.id);
  EvaluationOptions defaults;
  defaults.friction = options.friction;
  defaults.jaw_contact_model = options.jaw_contact_model;
  validateFrictionModel(resolveGraspOptions(grasp, defaults).friction);  // before the mesh: fail fast
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;

  // The contact check of eval (a normal into the object is an error, the rest warnings).
  for (const std::string& w : grasp.warnings) warn(w);
  try {
    for (const std::string& w : checkGivenContacts(object, grasp, check)) warn(w);
  } catch (const InputError& e) {
    throw InputError("grasp " + grasp.id + ": " + e.what());
  }
  const SurfaceAnalysis analysis = analyzeDisturbanceSurface(object, std::move(grasp), options);
  const double distance_tolerance = check.distance_tolerance.value_or(defaultDistanceTolerance(object));
  for (const std::string& w : snapWarnings(analysis.grasp_id, analysis.snapped, distance_tolerance)) warn(w);
  nlohmann::ordered_json out = surfaceReportInModel(
      surfaceReport(analysis, object, arguments.mesh.mesh, analysis.forceClosure() ? std::optional(arguments.ply) : std::nullopt),
      object, analysis.contacts, analysis.model, ows_model, analysis.gws);
  if (analysis.model.contact != ContactModel::kHard) {
    out["contact_model"] = std::string(toString(analysis.model.contact));
    if (analysis.model.contact == ContactModel::kSoft) out["torsional_friction"] = *analysis.model.torsional_friction;
  }
  if (!analysis.forceClosure()) {
    std::cout << out.dump(2) << "\n";
    std::cerr << "graspq: grasp " << analysis.grasp_id << ": " << toString(analysis.status) << " ("
              << analysis.message << "): no disturbance surface, " << arguments.ply << " not written\n";
    return 2;
  }
  const DisturbanceSurface& surface = *analysis.surface;
  std::ostringstream comment;
  comment << "graspq disturbance-force surface: vertex = I(u) u for the icosphere directions u ("
          << arguments.directions << ", level " << analysis.level << ")\n"
          << "mesh " << arguments.mesh.mesh << ", grasp " << analysis.grasp_id << ", friction " << analysis.model.friction
          << ", cone edges " << analysis.model.cone_edges << ", " << toString(analysis.options.cone) << " cones"
          << (analysis.gws == GwsNorm::kLinf ? ", GWS linf" : "") << "\n"
          << "colour: viridis from min I (dark) to max I (yellow); property intensity = I(u)\n"
          << surface.unadmitted << " directions no vertex admits are left out, with the "
          << surface.sphere.triangles.rows() - static_cast<Eigen::Index>(surface.complete_triangles.size())
          << " triangles touching them";
  writePly(arguments.ply, surface, comment.str());
  // The boundary warning comes first, the disagreements after the surface, as they are found.
  for (const std::string& w : analysis.warnings) {
    if (w.rfind("the Q_OWS check", 0) != 0) warn(w);
  }
  std::cout << out.dump(2) << "\n";
  if (!analysis.check_holds) warn(analysis.warnings.back());
  return 0;
}

}  // namespace graspq::cli
