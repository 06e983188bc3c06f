#include "graspq/grasp/evaluation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include "graspq/grasp/jaw.h"
#include "graspq/grasp/quality_record.h"
#include "../common.h"

namespace graspq {

using detail::formatNumber;
using detail::vectorText;

std::vector<std::string> objectWarnings(const GraspedObject& object, const std::string& source) {
  std::vector<std::string> warnings;
  for (const std::string& w : object.orientation().warnings) warnings.push_back(source + ": " + w);
  const MeshProperties& p = object.properties();
  if (!p.closed) {
    warnings.push_back(source + ": mesh is open (" + std::to_string(p.boundary_edges) + " boundary and " +
                       std::to_string(p.nonmanifold_edges) +
                       " non-manifold edges): centre of mass taken as the area centroid, volume not meaningful");
  } else if (p.center_is_area_centroid) {
    warnings.push_back(source + ": closed mesh encloses no volume: centre of mass taken as the area centroid");
  }
  const Eigen::Index skipped = object.mesh().vertices.rows() - static_cast<Eigen::Index>(p.normal_vertices.size());
  if (skipped > 0) {
    warnings.push_back(source + ": " + std::to_string(skipped) +
                       " vertices have a zero normal and are skipped in the object wrench space");
  }
  return warnings;
}

LoadedObject loadObject(const std::filesystem::path& path, const MeshLoadOptions& options) {
  LoadedMesh loaded = loadMesh(path, options);
  LoadedObject out;
  out.source = path.string();
  out.format = loaded.format;
  out.warnings = std::move(loaded.warnings);
  out.object = std::make_unique<const GraspedObject>(std::move(loaded.mesh));
  for (std::string& w : objectWarnings(*out.object, out.source)) out.warnings.push_back(std::move(w));
  return out;
}

EvaluationOptions resolveGraspOptions(const GraspSpec& grasp, const EvaluationOptions& defaults) {
  EvaluationOptions options = defaults;
  if (grasp.friction) options.friction.friction = *grasp.friction;
  if (grasp.cone_edges) options.friction.cone_edges = *grasp.cone_edges;
  if (grasp.jaw) options.friction.contact = defaults.jaw_contact_model;
  if (grasp.contact_model) options.friction.contact = *grasp.contact_model;
  if (grasp.torsional_friction) options.friction.torsional_friction = *grasp.torsional_friction;
  return options;
}

EvaluationOptions resolveGraspOptions(const GraspSpec& grasp, const EvaluationOptions& defaults,
                                      const GraspedObject& object) {
  EvaluationOptions options = resolveGraspOptions(grasp, defaults);
  options.friction = withTorsionalFriction(options.friction, object.properties().rho);
  return options;
}

std::vector<SnapRecord> snapGrasp(GraspSpec& grasp, const GraspedObject& object) {
  std::vector<SnapRecord> out;
  if (grasp.contacts_without_normal.empty()) return out;
  for (const SnappedContact& s : snapContactsWithoutNormal(grasp, object.surfaceLocator())) {
    const Contact& c = grasp.contacts[s.contact];
    out.push_back({s.contact, s.distance, c.position, c.normal});
  }
  return out;
}

double defaultDistanceTolerance(const GraspedObject& object) { return 0.01 * object.boundingBoxDiagonal(); }

Wrench weightWrench(const Eigen::Vector3d& gravity, double mass) {
  if (!(std::isfinite(mass) && mass > 0.0)) throw InputError("the mass must be finite and > 0, got " + formatNumber(mass));
  if (!gravity.allFinite() || gravity.isZero(0.0)) {
    throw InputError("gravity must be finite and not zero, got (" + formatNumber(gravity.x()) + ", " +
                     formatNumber(gravity.y()) + ", " + formatNumber(gravity.z()) + ")");
  }
  Wrench w = Wrench::Zero();  // at the centre of mass: no torque about it
  w.head<3>() = mass * gravity;
  return w;
}

void validateContactCheckOptions(const ContactCheckOptions& options) {
  if (!(options.normal_tolerance_deg >= 0.0 && options.normal_tolerance_deg <= 90.0)) {
    throw InputError("the normal tolerance must be in [0, 90] degrees, got " + formatNumber(options.normal_tolerance_deg));
  }
  if (options.distance_tolerance && !(*options.distance_tolerance >= 0.0 && std::isfinite(*options.distance_tolerance))) {
    throw InputError("the distance tolerance must be finite and >= 0, got " + formatNumber(*options.distance_tolerance));
  }
}

namespace {

constexpr double kRadiansToDegrees = 180.0 / 3.14159265358979323846;

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {  // unit vectors
  return kRadiansToDegrees * std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The angle between unit `n` and the nearest direction of the great-circle arc from unit a to
/// unit b (the shorter one; a and b not opposite).
double angleToArcDeg(const Eigen::Vector3d& n, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double ends = std::min(angleDeg(n, a), angleDeg(n, b));
  const Eigen::Vector3d axis = a.cross(b);
  if (axis.norm() < 1e-12) return ends;
  const Eigen::Vector3d in_plane = n - axis * (axis.dot(n) / axis.squaredNorm());
  if (in_plane.norm() < 1e-15) return ends;
  const Eigen::Vector3d u = in_plane.normalized();
  if (a.cross(u).dot(axis) < 0.0 || u.cross(b).dot(axis) < 0.0) return ends;  // outside the arc
  return std::min(ends, angleDeg(n, u));
}

/// The check with the bounding-box diagonal of the object already known.
struct ResolvedCheck {
  bool enabled = true;
  double normal_tolerance_deg = 30.0;
  double distance_tolerance = 0.0;
  double radius = 0.0;  // triangles within this of a closest point meet there
};

ResolvedCheck resolveCheck(const GraspedObject& object, const ContactCheckOptions& options) {
  validateContactCheckOptions(options);
  const double tolerance = defaultDistanceTolerance(object);
  return {options.enabled, options.normal_tolerance_deg, options.distance_tolerance.value_or(tolerance),
          1e-7 * tolerance};
}

std::string angleText(double degrees) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", degrees);
  return buffer;
}

std::vector<std::string> checkContacts(const GraspedObject& object, const GraspSpec& grasp, const ResolvedCheck& check) {
  std::vector<std::string> warnings;
  if (!check.enabled) return warnings;
  const SurfaceLocator* locator = nullptr;
  std::size_t next_without = 0;
  const auto& without = grasp.contacts_without_normal;
  for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
    if (next_without < without.size() && without[next_without] == i) {
      ++next_without;  // snapped: its distance is checked after snapping
      continue;
    }
    if (locator == nullptr) locator = &object.surfaceLocator();
    const Contact& c = grasp.contacts[i];
    // The messages are built only when there is something to say.
    const auto at = [i] { return "contact " + std::to_string(i); };
    const ClosestPoint closest = locator->closest(c.position);
    const double length = c.normal.norm();
    if (!(length > 0.0) || !c.normal.allFinite()) throw InputError(at() + ": contact normal has zero length");
    const Eigen::Vector3d n = c.normal / length;
    // The angle checked is the smallest to the faces meeting at the closest point and to the arcs
    // between their normals. Its own face is among them (at distance 0), so within the tolerance
    // of that face the contact passes whatever the others are, and they need not be found: the
    // common case, and a third of the check's cost.
    double angle = angleDeg(n, closest.point.normal);
    Eigen::Vector3d nearest = closest.point.normal;
    if (angle > check.normal_tolerance_deg) {
      std::vector<SurfacePoint> faces = locator->trianglesNear(closest.point.position, check.radius);
      if (faces.empty()) faces.push_back(closest.point);
      angle = 180.0;
      for (std::size_t a = 0; a < faces.size(); ++a) {
        const double to_face = angleDeg(n, faces[a].normal);
        if (to_face < angle) {
          angle = to_face;
          nearest = faces[a].normal;
        }
        for (std::size_t b = a + 1; b < faces.size(); ++b) angle = std::min(angle, angleToArcDeg(n, faces[a].normal, faces[b].normal));
      }
      if (angle > 90.0) {
        throw InputError(at() + ": normal " + vectorText(c.normal) + " points into the object: " + angleText(angle) +
                         " degrees from the outward surface normal " + vectorText(nearest) +
                         " at the closest surface point " + vectorText(closest.point.position) + " (more than 90)");
      }
    }
    const auto where = [&] { return "grasp " + grasp.id + ": " + at() + ": "; };
    if (angle > check.normal_tolerance_deg) {
      warnings.push_back(where() + "normal is " + angleText(angle) + " degrees from the surface normal " +
                         vectorText(nearest) + " at the closest surface point (normal tolerance " +
                         formatNumber(check.normal_tolerance_deg) + " degrees)");
    }
    if (closest.distance > check.distance_tolerance) {
      warnings.push_back(where() + "position is " + formatNumber(closest.distance) +
                         " from the surface (distance tolerance " + formatNumber(check.distance_tolerance) + ")");
    }
  }
  return warnings;
}

GraspEvaluation evaluateChecked(const GraspedObject& object, const GraspSpec& grasp, const EvaluationOptions& defaults,
                                const ResolvedCheck& check) {
  GraspEvaluation out;
  out.id = grasp.id;
  out.warnings = grasp.warnings;
  const EvaluationOptions options = resolveGraspOptions(grasp, defaults, object);
  out.model = options.friction;
  out.ows_model = options.ows_model;
  out.gws = options.gws;
  for (std::string& w : checkContacts(object, grasp, check)) out.warnings.push_back(std::move(w));  // not timed
  object.prepare(options);  // object set-up, not timed
  if (grasp.jaw) {
    out.jaw = grasp.jaw;
    const JawClosure closure = closeJaws(object.surfaceLocator(), *grasp.jaw);  // not timed, as snapping
    if (!closure.ok()) {
      out.quality.status = closure.status;
      out.quality.method = options.method;
      out.quality.message = closure.message;
      return out;
    }
    out.contacts.assign(closure.contacts.begin(), closure.contacts.end());
    const auto start = std::chrono::steady_clock::now();
    out.quality = object.evaluate(out.contacts, options);
    out.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    return out;
  }
  GraspSpec snapped = grasp;
  out.snapped = snapGrasp(snapped, object);  // not timed either
  if (check.enabled) {
    for (std::string& w : snapWarnings(grasp.id, out.snapped, check.distance_tolerance)) out.warnings.push_back(std::move(w));
  }
  out.contacts = std::move(snapped.contacts);
  const auto start = std::chrono::steady_clock::now();
  out.quality = object.evaluate(out.contacts, options);
  out.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

std::vector<std::string> snapWarnings(const std::string& id, std::span<const SnapRecord> snapped,
                                      double distance_tolerance) {
  std::vector<std::string> warnings;
  for (const SnapRecord& s : snapped) {
    if (s.distance <= distance_tolerance) continue;
    warnings.push_back("grasp " + id + ": contact " + std::to_string(s.contact) + ": given without a normal, moved " +
                       formatNumber(s.distance) + " onto the surface (distance tolerance " +
                       formatNumber(distance_tolerance) + ")");
  }
  return warnings;
}

std::vector<std::string> checkGivenContacts(const GraspedObject& object, const GraspSpec& grasp,
                                            const ContactCheckOptions& options) {
  return checkContacts(object, grasp, resolveCheck(object, options));
}

GraspEvaluation evaluateGrasp(const GraspedObject& object, const GraspSpec& grasp, const EvaluationOptions& defaults,
                              const ContactCheckOptions& check) {
  return evaluateChecked(object, grasp, defaults, resolveCheck(object, check));
}

std::vector<GraspEvaluation> evaluateGrasps(const GraspedObject& object, std::span<const GraspSpec> grasps,
                                            const EvaluationOptions& defaults, int threads,
                                            const ContactCheckOptions& check_options) {
  if (threads < 0) throw InputError("threads must be >= 0 (0: every core), got " + std::to_string(threads));
  validateEvaluationOptions(defaults);
  const ResolvedCheck check = resolveCheck(object, check_options);
  // The surface locator, before the parallel loop, when a contact will need it.
  const bool locate = std::any_of(grasps.begin(), grasps.end(), [&](const GraspSpec& g) {
    return g.jaw || !g.contacts_without_normal.empty() || (check.enabled && !g.contacts.empty());
  });
  if (locate) object.surfaceLocator();
  // Object set-up for every friction model of the batch, once, before the parallel loop: the
  // loop then only reads the shared structures.
  std::set<std::tuple<double, int, int>> models;
  for (const GraspSpec& grasp : grasps) {
    const EvaluationOptions options = resolveGraspOptions(grasp, defaults);
    // (the contact model changes validity, mu = 0 being valid for frictionless grasps only)
    if (!models.emplace(options.friction.friction, options.friction.cone_edges, static_cast<int>(options.friction.contact))
             .second) {
      continue;
    }
    try {
      validateFrictionModel(options.friction);
      object.prepare(options);
    } catch (const InputError&) {
      // Reported by that grasp's own evaluation.
    }
  }
  std::vector<GraspEvaluation> results(grasps.size());
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grasps.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) {
                          try {
                            results[i] = evaluateChecked(object, grasps[i], defaults, check);
                          } catch (const InputError& e) {
                            results[i] = GraspEvaluation{};
                            results[i].id = grasps[i].id;
                            results[i].warnings = grasps[i].warnings;
                            results[i].model = resolveGraspOptions(grasps[i], defaults, object).friction;
                            results[i].error = "grasp " + grasps[i].id + ": " + e.what();
                          }
                        }
                      });
  });
  return results;
}

std::mt19937_64 sampleGenerator(std::uint64_t seed, std::size_t index) {
  const std::uint64_t i = index;
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i >> 32)};
  return std::mt19937_64(sequence);
}

std::vector<Contact> sampleUniformGrasp(const SurfaceSampler& sampler, int contacts, std::uint64_t seed,
                                        std::size_t index) {
  std::mt19937_64 random = sampleGenerator(seed, index);
  std::vector<Contact> out;
  out.reserve(static_cast<std::size_t>(std::max(contacts, 0)));
  for (int i = 0; i < contacts; ++i) {
    const SurfacePoint p = sampler.sample(random);
    out.push_back({p.position, p.normal});
  }
  return out;
}

nlohmann::ordered_json toJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::ordered_json snappedJson(std::span<const SnapRecord> snapped) {
  nlohmann::ordered_json moved = nlohmann::ordered_json::array();
  for (const SnapRecord& s : snapped) {
    moved.push_back({{"contact", s.contact},
                     {"distance", s.distance},
                     {"position", toJson(s.position)},
                     {"normal", toJson(s.normal)}});
  }
  return moved;
}

nlohmann::ordered_json contactsJson(std::span<const Contact> contacts) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Contact& c : contacts) out.push_back({{"position", toJson(c.position)}, {"normal", toJson(c.normal)}});
  return out;
}

nlohmann::ordered_json surfaceReportInModel(const nlohmann::ordered_json& report, const GraspedObject& object,
                                           std::span<const Contact> contacts, const FrictionModel& model,
                                           OwsModel ows_model, GwsNorm gws) {
  if (ows_model == OwsModel::kVertex || !report.contains("q_ows")) return report;
  EvaluationOptions options;  // Q1 and Q_OWS by the support method, as eval
  options.friction = model;
  options.ows_model = ows_model;
  options.gws = gws;
  const GraspQuality quality = object.evaluate(contacts, options);
  nlohmann::ordered_json out;
  for (auto it = report.begin(); it != report.end(); ++it) {
    out[it.key()] = it.value();
    if (it.key() == "q_ows") {
      out["q_ows"] = quality.qows;
      out["ows_model"] = std::string(toString(ows_model));
    }
  }
  return out;
}

nlohmann::ordered_json errorRecord(const std::string& id, const std::string& message) {
  nlohmann::ordered_json record;
  record["id"] = id;
  record["status"] = "error";
  record["message"] = message;
  return record;
}

nlohmann::ordered_json evaluationRecord(const GraspEvaluation& evaluation, const MetricSelection& metrics) {
  if (!evaluation.ok()) {
    nlohmann::ordered_json record = errorRecord(evaluation.id, evaluation.error);
    if (!evaluation.warnings.empty()) record["warnings"] = evaluation.warnings;
    return record;
  }
  nlohmann::ordered_json record =
      qualityRecord(evaluation.id, evaluation.quality, metrics, evaluation.model, evaluation.time_us);
  // The contact model when it is not hard: the grasp's, and each contact's when any sets its own.
  bool own_models = false, soft = evaluation.model.contact == ContactModel::kSoft;
  for (const Contact& c : evaluation.contacts) {
    own_models = own_models || c.model.has_value();
    soft = soft || c.model == ContactModel::kSoft;
  }
  // (always for a jaw grasp, whose default is soft: so that its record reads back the same)
  if (evaluation.model.contact != ContactModel::kHard || own_models || evaluation.jaw) {
    record["contact_model"] = std::string(toString(evaluation.model.contact));
  }
  if (own_models) {
    nlohmann::ordered_json models = nlohmann::ordered_json::array();
    for (const Contact& c : evaluation.contacts) models.push_back(std::string(toString(contactModelOf(c, evaluation.model))));
    record["contact_models"] = models;
  }
  if (soft && evaluation.model.torsional_friction) record["torsional_friction"] = *evaluation.model.torsional_friction;
  if (evaluation.ows_model != OwsModel::kVertex && (metrics.qows || metrics.qellipsoid)) {
    record["ows_model"] = std::string(toString(evaluation.ows_model));
  }
  if (evaluation.gws != GwsNorm::kL1) record["gws"] = std::string(toString(evaluation.gws));
  if (!evaluation.snapped.empty()) record["snapped"] = snappedJson(evaluation.snapped);
  if (evaluation.jaw) {
    const JawSpec& jaw = *evaluation.jaw;
    record["jaw"] = {{"center", toJson(jaw.center)}, {"axis", toJson(jaw.axis)}, {"width", jaw.width},
                     {"approach", toJson(jaw.approach)}};
    record["jaw_contacts"] = contactsJson(evaluation.contacts);
  }
  if (!evaluation.warnings.empty()) record["warnings"] = evaluation.warnings;
  return record;
}

}  // namespace graspq
