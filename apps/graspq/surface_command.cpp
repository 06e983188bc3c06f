#include "surface_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "graspq/metrics/disturbance_surface.h"

namespace graspq::cli {
namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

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

/// I at one direction, for the JSON: value, direction, and the vertex whose wrench attains it.
nlohmann::ordered_json extreme(const DisturbanceSurface& surface, int direction, const DisturbanceCones& cones) {
  if (direction < 0) return nullptr;
  const DirectionResistance& r = surface.values[static_cast<std::size_t>(direction)];
  return {{"intensity", r.intensity},
          {"direction", toJson(surface.sphere.directions.row(direction).transpose())},
          {"direction_index", direction},
          {"vertex", cones.meshVertex(r.vertex)},
          {"position", toJson(cones.positions().row(r.vertex).transpose())},
          {"admitting_vertices", r.admitting}};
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
      app.add_subcommand("surface",
                         "disturbance-force surface of one grasp as PLY, with its volume and the Q_OWS check as JSON "
                         "(the seed paper's Figs. 7 and 8)");
  command->add_option("--mesh,-m", a.mesh.mesh, "object mesh: OFF, STL, OBJ, PLY (anything assimp reads)")->required();
  command->add_flag("--lenient-stl", a.mesh.lenient_stl,
                    "read STL files that break the format's soft rules, with warnings");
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
  command->add_option("--ply", a.ply, "output: the surface I(u) u as ASCII PLY, coloured by I (viridis)")->required();
  return command;
}

int runSurface(const SurfaceArguments& arguments) {
  const int level = icosphereLevel(arguments.directions);  // before anything is read: fail fast
  DisturbanceOptions options;
  options.cone = arguments.cone == "circular" ? AdmissibleCone::kCircular : AdmissibleCone::kPolyhedral;
  options.angular_tolerance = arguments.angular_tolerance;
  validateDisturbanceOptions(options);
  GraspSpec grasp = readOneGrasp(arguments.grasp, arguments.id);
  FrictionModel model;
  model.friction = grasp.friction.value_or(arguments.friction);
  model.cone_edges = grasp.cone_edges.value_or(arguments.cone_edges);
  validateFrictionModel(model);
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;
  // A contact without a normal moves to the closest surface point and takes that triangle's normal.
  std::vector<SnappedContact> snapped;
  if (!grasp.contacts_without_normal.empty()) snapped = snapContactsWithoutNormal(grasp, object.surfaceLocator());

  nlohmann::ordered_json out;
  out["mesh"] = arguments.mesh.mesh;
  out["grasp"] = grasp.id;
  out["friction"] = model.friction;
  out["cone_edges"] = model.cone_edges;
  out["cone"] = std::string(toString(options.cone));
  out["angular_tolerance"] = options.angular_tolerance;
  if (!snapped.empty()) {
    nlohmann::ordered_json moved = nlohmann::ordered_json::array();
    for (const SnappedContact& m : snapped) {
      const Contact& c = grasp.contacts[m.contact];
      moved.push_back({{"contact", m.contact},
                       {"distance", m.distance},
                       {"position", toJson(c.position)},
                       {"normal", toJson(c.normal)}});
    }
    out["snapped"] = std::move(moved);
  }

  // Q1 and Q_OWS by the fastest exact method, independently of the full hull used below.
  EvaluationOptions evaluation;
  evaluation.friction = model;
  const GraspQuality quality = object.evaluate(grasp.contacts, model, evaluation);

  auto start = Clock::now();
  const DisturbanceCones cones(object.mesh(), object.properties(), model, options);
  const DisturbanceResistance resistance(cones, grasp.contacts);
  const double setup_ms = millisecondsSince(start);
  if (!resistance.forceClosure()) {
    out["status"] = std::string(toString(resistance.status()));
    out["force_closure"] = false;
    out["message"] = resistance.message();
    out["ply"] = nullptr;
    std::cout << out.dump(2) << "\n";
    std::cerr << "graspq: grasp " << grasp.id << ": " << toString(resistance.status()) << " (" << resistance.message()
              << "): no disturbance surface, " << arguments.ply << " not written\n";
    return 2;
  }
  if (quality.status != QualityStatus::kOk) {
    warn("grasp " + grasp.id + ": the support method says " + std::string(toString(quality.status)) +
         " but the full hull is force closure: the grasp is at the force-closure boundary");
  }

  start = Clock::now();
  const DisturbanceSurface surface = disturbanceSurface(resistance, icosphereDirections(level));
  const double surface_ms = millisecondsSince(start);
  start = Clock::now();
  const OwsEdgeCheck check = resistance.owsEdgeCheck();
  const double check_ms = millisecondsSince(start);
  const LimitingDisturbance limit = resistance.limiting();

  std::ostringstream comment;
  comment << "graspq disturbance-force surface: vertex = I(u) u for the icosphere directions u ("
          << arguments.directions << ", level " << level << ")\n"
          << "mesh " << arguments.mesh.mesh << ", grasp " << grasp.id << ", friction " << model.friction
          << ", cone edges " << model.cone_edges << ", " << toString(options.cone) << " cones\n"
          << "colour: viridis from min I (dark) to max I (yellow); property intensity = I(u)\n"
          << surface.unadmitted << " directions no vertex admits are left out, with the "
          << surface.sphere.triangles.rows() - static_cast<Eigen::Index>(surface.complete_triangles.size())
          << " triangles touching them";
  writePly(arguments.ply, surface, comment.str());

  const std::size_t n = surface.values.size();
  const bool below = check.min_intensity <= check.qows * (1.0 + 1e-12);
  const bool above =
      options.cone != AdmissibleCone::kPolyhedral || check.min_intensity >= check.lower_bound * (1.0 - 1e-9);
  const double own_vs_support = std::abs(check.qows - quality.qows) / std::max(check.qows, quality.qows);
  if (quality.status == QualityStatus::kOk && own_vs_support > 1e-9) {
    warn("Q_OWS from the full hull (" + formatValue(check.qows) + ") and from the support method (" +
         formatValue(quality.qows) + ") differ by " + formatValue(own_vs_support) + " relative");
  }

  out["status"] = "ok";
  out["force_closure"] = true;
  out["directions"] = n;
  out["icosphere_level"] = level;
  out["admitted_directions"] = n - surface.unadmitted;
  out["unadmitted_directions"] = surface.unadmitted;
  out["unbounded_directions"] = surface.unbounded;
  out["triangles"] = surface.sphere.triangles.rows();
  out["triangles_written"] = surface.complete_triangles.size();
  out["closed"] = surface.closed();
  out["volume"] = surface.volume;
  out["min"] = extreme(surface, surface.min_direction, cones);
  out["max"] = extreme(surface, surface.max_direction, cones);
  out["q1"] = quality.q1;
  out["q_ows"] = quality.qows;
  const int d = cones.coneEdges();
  out["ows_edge_check"] = {
      {"directions", check.directions},
      {"q_ows_own_edges", check.qows},
      {"min_intensity", check.min_intensity},
      {"ratio", check.min_intensity / check.qows},
      {"lower_bound",
       options.cone == AdmissibleCone::kPolyhedral ? nlohmann::json(check.lower_bound) : nlohmann::json(nullptr)},
      {"holds", below && above},
      {"direction", toJson(cones.edges().row(check.direction).transpose())},
      {"edge_of_vertex", cones.meshVertex(check.direction / d)},
      {"limiting_vertex", cones.meshVertex(check.vertex)},
      {"vertices_searched", check.vertices_searched},
      {"pairs_evaluated", check.pairs_evaluated},
  };
  out["limiting_disturbance"] = {
      {"intensity", limit.qows},
      {"vertex", limit.mesh_vertex},
      {"position", toJson(limit.position)},
      {"direction", toJson(limit.direction)},
      {"force", toJson(limit.wrench.head<3>())},
      {"torque", toJson(limit.wrench.tail<3>())},
      {"facet_offset", limit.facet_offset},
  };
  out["gws_facets"] = resistance.facetCount();
  out["ply"] = arguments.ply;
  out["time_ms"] = {{"hull_and_bounds", setup_ms}, {"surface", surface_ms}, {"ows_edge_check", check_ms}};
  std::cout << out.dump(2) << "\n";
  if (!(below && above)) {
    warn("the Q_OWS check at the OWS edge directions failed: min I " + formatValue(check.min_intensity) + ", Q_OWS " +
         formatValue(check.qows));
  }
  return 0;
}

}  // namespace graspq::cli
