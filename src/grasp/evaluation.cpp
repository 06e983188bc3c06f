#include "graspq/grasp/evaluation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <set>
#include <tuple>

#include "graspq/grasp/quality_record.h"

namespace graspq {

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
  if (grasp.contact_model) options.friction.contact = *grasp.contact_model;
  if (grasp.torsional_friction) options.friction.torsional_friction = *grasp.torsional_friction;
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

GraspEvaluation evaluateGrasp(const GraspedObject& object, const GraspSpec& grasp, const EvaluationOptions& defaults) {
  GraspEvaluation out;
  out.id = grasp.id;
  const EvaluationOptions options = resolveGraspOptions(grasp, defaults);
  out.model = options.friction;
  out.ows_model = options.ows_model;
  object.prepare(options);  // object set-up, not timed
  GraspSpec snapped = grasp;
  out.snapped = snapGrasp(snapped, object);  // not timed either
  out.contacts = std::move(snapped.contacts);
  const auto start = std::chrono::steady_clock::now();
  out.quality = object.evaluate(out.contacts, options);
  out.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<GraspEvaluation> evaluateGrasps(const GraspedObject& object, std::span<const GraspSpec> grasps,
                                            const EvaluationOptions& defaults, int threads) {
  if (threads < 0) throw InputError("threads must be >= 0 (0: every core), got " + std::to_string(threads));
  validateEvaluationOptions(defaults);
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
                            results[i] = evaluateGrasp(object, grasps[i], defaults);
                          } catch (const InputError& e) {
                            results[i].id = grasps[i].id;
                            results[i].model = resolveGraspOptions(grasps[i], defaults).friction;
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

nlohmann::ordered_json errorRecord(const std::string& id, const std::string& message) {
  nlohmann::ordered_json record;
  record["id"] = id;
  record["status"] = "error";
  record["message"] = message;
  return record;
}

nlohmann::ordered_json evaluationRecord(const GraspEvaluation& evaluation, const MetricSelection& metrics) {
  if (!evaluation.ok()) return errorRecord(evaluation.id, evaluation.error);
  nlohmann::ordered_json record =
      qualityRecord(evaluation.id, evaluation.quality, metrics, evaluation.model, evaluation.time_us);
  // The contact model when it is not hard: the grasp's, and each contact's when any sets its own.
  bool own_models = false, soft = evaluation.model.contact == ContactModel::kSoft;
  for (const Contact& c : evaluation.contacts) {
    own_models = own_models || c.model.has_value();
    soft = soft || c.model == ContactModel::kSoft;
  }
  if (evaluation.model.contact != ContactModel::kHard || own_models) {
    record["contact_model"] = std::string(toString(evaluation.model.contact));
  }
  if (own_models) {
    nlohmann::ordered_json models = nlohmann::ordered_json::array();
    for (const Contact& c : evaluation.contacts) models.push_back(std::string(toString(contactModelOf(c, evaluation.model))));
    record["contact_models"] = models;
  }
  if (soft) record["torsional_friction"] = evaluation.model.torsional_friction;
  if (evaluation.ows_model != OwsModel::kVertex && (metrics.qows || metrics.qellipsoid)) {
    record["ows_model"] = std::string(toString(evaluation.ows_model));
  }
  if (!evaluation.snapped.empty()) record["snapped"] = snappedJson(evaluation.snapped);
  return record;
}

}  // namespace graspq
