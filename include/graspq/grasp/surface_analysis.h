/// @file
/// @brief One grasp's disturbance-force surface with its checks (docs/analysis.md): what
/// `graspq surface` and graspq.GraspedObject.disturbance_surface compute, and the JSON report
/// both print.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspq/grasp/evaluation.h"
#include "graspq/metrics/disturbance_surface.h"

namespace graspq {

/// "polyhedral", "circular".
std::span<const NamedValue<AdmissibleCone>> admissibleConeNames();
/// @throws InputError naming the known cones.
AdmissibleCone parseAdmissibleCone(std::string_view name);

/// What to compute.
struct SurfaceAnalysisOptions {
  std::size_t directions = 2562;  ///< icosphere vertices: 12, 42, 162, 642, 2562, 10242 or 40962
  DisturbanceOptions disturbance;
  FrictionModel friction;  ///< the default friction model (a grasp's own mu and d override it)
  /// The contact model of a jaw grasp without its own (EvaluationOptions::jaw_contact_model).
  ContactModel jaw_contact_model = ContactModel::kSoft;
  /// The GWS norm of the surface, its check and of Q1 and Q_OWS (linf: the hull of the
  /// enumerated sums, metrics/linf_quality.h).
  GwsNorm gws = GwsNorm::kL1;
};

/// The surface of one grasp and everything the report says about it.
struct SurfaceAnalysis {
  std::string grasp_id;
  FrictionModel model;               ///< the grasp's resolved friction model
  DisturbanceOptions options;
  GwsNorm gws = GwsNorm::kL1;        ///< the options' GWS norm
  int level = 0;                     ///< icosphere level of the directions
  std::vector<SnapRecord> snapped;   ///< contacts moved onto the surface first
  std::vector<Contact> contacts;     ///< as analysed (after snapping)
  /// Q1 and Q_OWS by the support method, independently of the full hull used for the surface.
  GraspQuality quality;
  /// The full hull's verdict: kOk means force closure and the fields below are set.
  QualityStatus status = QualityStatus::kOk;
  std::string message;
  std::optional<DisturbanceSurface> surface;
  OwsEdgeCheck check;
  LimitingDisturbance limit;
  std::size_t gws_facets = 0;
  bool check_holds = false;          ///< the Q_OWS check at the OWS edge directions (docs/analysis.md)
  double setup_ms = 0.0, surface_ms = 0.0, check_ms = 0.0;
  std::vector<std::string> warnings;  ///< disagreements worth telling (boundary cases, a failed check)
  bool forceClosure() const { return status == QualityStatus::kOk; }
};

/// Snaps, evaluates (support), builds the full hull, the surface I(u) over the icosphere, the
/// Q_OWS check and the limiting disturbance. The cones come from object.disturbanceCones().
/// @throws InputError for invalid options or contacts.
SurfaceAnalysis analyzeDisturbanceSurface(const GraspedObject& object, GraspSpec grasp,
                                          const SurfaceAnalysisOptions& options);

/// The limiting disturbance as JSON: {"intensity", "vertex", "position", "direction", "force",
/// "torque", "facet_offset"}.
nlohmann::ordered_json limitingDisturbanceJson(const LimitingDisturbance& limit);

/// The JSON report of `graspq surface` (`ply`: the PLY file written, or null).
nlohmann::ordered_json surfaceReport(const SurfaceAnalysis& analysis, const GraspedObject& object,
                                     const std::string& mesh, const std::optional<std::string>& ply);

}  // namespace graspq
