/// @file
/// @brief The JSON record of one evaluated grasp, as `graspq eval` writes it (and `plan`, `bench`
/// and the Python bindings): one format everywhere.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "graspq/metrics/grasp_quality.h"
#include "graspq/wrench/friction_cone.h"

namespace graspq {

/// {"id", "force_closure", <each selected metric>, "method", "status", "time_us", "facets_built",
///  "full_hull_facets", "friction", "cone_edges", ["message"]} in that order.
nlohmann::ordered_json qualityRecord(const std::string& id, const GraspQuality& quality, const MetricSelection& metrics,
                                     const FrictionModel& model, double time_us);

}  // namespace graspq
