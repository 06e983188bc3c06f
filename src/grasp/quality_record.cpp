#include "graspq/grasp/quality_record.h"

namespace graspq {

nlohmann::ordered_json qualityRecord(const std::string& id, const GraspQuality& quality, const MetricSelection& metrics,
                                     const FrictionModel& model, double time_us) {
  nlohmann::ordered_json record;
  record["id"] = id;
  record["force_closure"] = quality.force_closure;
  if (metrics.q1) record["q1"] = quality.q1;
  if (metrics.qows) record["qows"] = quality.qows;
  if (metrics.qellipsoid) record["qellipsoid"] = quality.qellipsoid;
  if (metrics.qtws) record["qtws"] = quality.qtws;
  if (metrics.msv) record["msv"] = quality.msv;
  if (metrics.isotropy) record["isotropy"] = quality.isotropy;
  if (metrics.resistance) record["resistance"] = quality.resistance;
  if (metrics.volume) record["volume"] = quality.volume;
  record["method"] = std::string(toString(quality.method));
  record["status"] = std::string(toString(quality.status));
  record["time_us"] = time_us;
  record["facets_built"] = quality.facets_built;
  record["full_hull_facets"] = quality.full_hull_facets;
  record["friction"] = model.friction;
  record["cone_edges"] = model.cone_edges;
  if (!quality.message.empty()) record["message"] = quality.message;
  return record;
}

}  // namespace graspq
