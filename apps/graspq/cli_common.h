// Helpers every graspq subcommand shares: loading an object with its warnings, metric lists,
// number formatting, tables, and the object set-up that is done before any grasp is timed.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "graspq/grasp/grasped_object.h"

namespace graspq::cli {

nlohmann::json toJson(const Eigen::Vector3d& v);

/// Prints "graspq: warning: <message>" on stderr.
void warn(const std::string& message);

/// Loads the mesh, prints the loader's warnings and the open-mesh warning of DESIGN.md.
std::unique_ptr<const GraspedObject> loadObject(const MeshArguments& arguments);

/// "q1,qows" -> a selection. @throws InputError naming an unknown metric.
MetricSelection parseMetrics(const std::string& text);

/// %.6g
std::string formatValue(double value);

/// Whether `metric` ("q1", "qows", "qellipsoid", "qtws") is selected.
bool record_has(const MetricSelection& m, std::string_view metric);

/// Builds what the method needs from the object (OWS, its index, ellipsoid, CH(OWS)) before the
/// grasp is timed: object set-up is reported apart.
void prepareObject(const GraspedObject& object, const FrictionModel& model, double torque_scale,
                   const EvaluationOptions& options);

/// Prints rows as left-aligned columns, the first row as the header, with a rule under it.
void printTable(const std::vector<std::vector<std::string>>& rows);

}  // namespace graspq::cli
