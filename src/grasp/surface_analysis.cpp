#include "graspq/grasp/surface_analysis.h"

#include "graspq/grasp/jaw.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "../common.h"

namespace graspq {

using detail::formatNumber;

namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

constexpr std::array<NamedValue<AdmissibleCone>, 2> kConeNames{{
    {AdmissibleCone::kPolyhedral, "polyhedral"},
    {AdmissibleCone::kCircular, "circular"},
}};

/// I at one direction: value, direction, and the vertex whose wrench attains it.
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

std::span<const NamedValue<AdmissibleCone>> admissibleConeNames() { return kConeNames; }
AdmissibleCone parseAdmissibleCone(std::string_view name) { return parseName(admissibleConeNames(), name, "cone"); }

SurfaceAnalysis analyzeDisturbanceSurface(const GraspedObject& object, GraspSpec grasp,
                                          const SurfaceAnalysisOptions& options) {
  SurfaceAnalysis a;
  a.level = icosphereLevel(options.directions);
  validateDisturbanceOptions(options.disturbance);
  a.options = options.disturbance;
  a.grasp_id = grasp.id;
  EvaluationOptions evaluation;  // Q1 and Q_OWS by the support method
  evaluation.friction = options.friction;
  evaluation.gws = options.gws;
  evaluation.jaw_contact_model = options.jaw_contact_model;
  a.gws = options.gws;
  evaluation = resolveGraspOptions(grasp, evaluation, object);
  validateFrictionModel(evaluation.friction);
  a.model = evaluation.friction;
  a.snapped = snapGrasp(grasp, object);
  a.contacts = grasp.contacts;
  if (grasp.jaw) {  // a jaw grasp: its contacts are where its jaws close, as eval finds them
    const JawClosure closure = closeJaws(object.surfaceLocator(), *grasp.jaw);
    if (!closure.ok()) {
      throw InputError("grasp " + grasp.id + ": " + std::string(toString(closure.status)) + ": " + closure.message);
    }
    a.contacts.assign(closure.contacts.begin(), closure.contacts.end());
  }
  a.quality = object.evaluate(a.contacts, evaluation);

  auto start = Clock::now();
  const DisturbanceCones& cones = object.disturbanceCones(a.model, a.options);
  const DisturbanceResistance resistance(cones, a.contacts, a.gws);
  a.setup_ms = millisecondsSince(start);
  if (!resistance.forceClosure()) {
    a.status = resistance.status();
    a.message = resistance.message();
    return a;
  }
  if (a.quality.status != QualityStatus::kOk) {
    a.warnings.push_back("grasp " + a.grasp_id + ": the support method says " + std::string(toString(a.quality.status)) +
                         " but the full hull is force closure: the grasp is at the force-closure boundary");
  }
  start = Clock::now();
  a.surface = disturbanceSurface(resistance, icosphereDirections(a.level));
  a.surface_ms = millisecondsSince(start);
  start = Clock::now();
  a.check = resistance.owsEdgeCheck();
  a.check_ms = millisecondsSince(start);
  a.limit = resistance.limiting();
  a.gws_facets = resistance.facetCount();

  const bool below = a.check.min_intensity <= a.check.qows * (1.0 + 1e-12);
  const bool above =
      a.options.cone != AdmissibleCone::kPolyhedral || a.check.min_intensity >= a.check.lower_bound * (1.0 - 1e-9);
  a.check_holds = below && above;
  const double own_vs_support = std::abs(a.check.qows - a.quality.qows) / std::max(a.check.qows, a.quality.qows);
  if (a.quality.status == QualityStatus::kOk && own_vs_support > 1e-9) {
    a.warnings.push_back("Q_OWS from the full hull (" + formatNumber(a.check.qows) + ") and from the support method (" +
                         formatNumber(a.quality.qows) + ") differ by " + formatNumber(own_vs_support) + " relative");
  }
  if (!a.check_holds) {
    a.warnings.push_back("the Q_OWS check at the OWS edge directions failed: min I " + formatNumber(a.check.min_intensity) +
                         ", Q_OWS " + formatNumber(a.check.qows));
  }
  return a;
}

nlohmann::ordered_json limitingDisturbanceJson(const LimitingDisturbance& limit) {
  return {{"intensity", limit.qows},
          {"vertex", limit.mesh_vertex},
          {"position", toJson(limit.position)},
          {"direction", toJson(limit.direction)},
          {"force", toJson(limit.wrench.head<3>())},
          {"torque", toJson(limit.wrench.tail<3>())},
          {"facet_offset", limit.facet_offset}};
}

nlohmann::ordered_json surfaceReport(const SurfaceAnalysis& a, const GraspedObject& object, const std::string& mesh,
                                     const std::optional<std::string>& ply) {
  nlohmann::ordered_json out;
  out["mesh"] = mesh;
  out["grasp"] = a.grasp_id;
  out["friction"] = a.model.friction;
  out["cone_edges"] = a.model.cone_edges;
  out["cone"] = std::string(toString(a.options.cone));
  out["angular_tolerance"] = a.options.angular_tolerance;
  if (a.gws != GwsNorm::kL1) out["gws"] = std::string(toString(a.gws));
  if (!a.snapped.empty()) out["snapped"] = snappedJson(a.snapped);
  if (!a.forceClosure()) {
    out["status"] = std::string(toString(a.status));
    out["force_closure"] = false;
    out["message"] = a.message;
    out["ply"] = nullptr;
    return out;
  }
  const DisturbanceSurface& surface = *a.surface;
  const DisturbanceCones& cones = object.disturbanceCones(a.model, a.options);
  const std::size_t n = surface.values.size();
  out["status"] = "ok";
  out["force_closure"] = true;
  out["directions"] = n;
  out["icosphere_level"] = a.level;
  out["admitted_directions"] = n - surface.unadmitted;
  out["unadmitted_directions"] = surface.unadmitted;
  out["unbounded_directions"] = surface.unbounded;
  out["triangles"] = surface.sphere.triangles.rows();
  out["triangles_written"] = surface.complete_triangles.size();
  out["closed"] = surface.closed();
  out["volume"] = surface.volume;
  out["min"] = extreme(surface, surface.min_direction, cones);
  out["max"] = extreme(surface, surface.max_direction, cones);
  out["q1"] = a.quality.q1;
  out["q_ows"] = a.quality.qows;
  const int d = cones.coneEdges();
  const OwsEdgeCheck& check = a.check;
  out["ows_edge_check"] = {
      {"directions", check.directions},
      {"q_ows_own_edges", check.qows},
      {"min_intensity", check.min_intensity},
      {"ratio", check.min_intensity / check.qows},
      {"lower_bound",
       a.options.cone == AdmissibleCone::kPolyhedral ? nlohmann::json(check.lower_bound) : nlohmann::json(nullptr)},
      {"holds", a.check_holds},
      {"direction", toJson(cones.edges().row(check.direction).transpose())},
      {"edge_of_vertex", cones.meshVertex(check.direction / d)},
      {"limiting_vertex", cones.meshVertex(check.vertex)},
      {"vertices_searched", check.vertices_searched},
      {"pairs_evaluated", check.pairs_evaluated},
  };
  out["limiting_disturbance"] = limitingDisturbanceJson(a.limit);
  out["gws_facets"] = a.gws_facets;
  out["ply"] = ply ? nlohmann::json(*ply) : nlohmann::json(nullptr);
  out["time_ms"] = {{"hull_and_bounds", a.setup_ms}, {"surface", a.surface_ms}, {"ows_edge_check", a.check_ms}};
  return out;
}

}  // namespace graspq
