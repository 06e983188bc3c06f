#include "commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/evaluation.h"
#include "graspq/grasp/task_wrench_file.h"

namespace graspq::cli {

int runInfo(const InfoArguments& arguments) {
  if (arguments.cone_edges < 3) throw InputError("a friction cone needs at least 3 edges, got " + std::to_string(arguments.cone_edges));
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;
  const MeshProperties& p = object.properties();
  const OrientationReport& o = object.orientation();
  // Self-intersections only here (about 0.3 s for 70k triangles): nothing else depends on them.
  const bool self_intersecting = orientMesh(object.mesh(), {.check_self_intersections = true}).report.self_intersecting;
  nlohmann::json out = {
      {"mesh", arguments.mesh.mesh},
      {"vertices", object.mesh().vertices.rows()},
      {"triangles", object.mesh().triangles.rows()},
      {"closed", p.closed},
      {"boundary_edges", p.boundary_edges},
      {"nonmanifold_edges", p.nonmanifold_edges},
      {"degenerate_triangles", p.degenerate_triangles},
      {"orientation_flipped", p.orientation_flipped},
      {"reoriented_triangles", o.reoriented_triangles},
      {"orientable", o.orientable},
      {"incompatible_edges", o.incompatible_edges},
      {"nonmanifold_vertices", o.nonmanifold_vertices},
      {"components", o.components},
      {"closed_components", o.closed_components},
      {"self_intersecting", self_intersecting},
      {"area", p.area},
      {"volume", p.closed ? nlohmann::json(p.volume) : nlohmann::json(nullptr)},
      {"area_centroid", toJson(p.area_centroid)},
      {"center_of_mass", toJson(p.center_of_mass)},
      {"center_of_mass_is_area_centroid", p.center_is_area_centroid},
      {"rho", p.rho},
      {"ows_vertices", p.normal_vertices.size()},
      {"cone_edges", arguments.cone_edges},
      {"ows_points", p.normal_vertices.size() * static_cast<std::size_t>(arguments.cone_edges)},
  };
  std::cout << out.dump(2) << "\n";
  return 0;
}

int runEval(const EvalArguments& arguments) {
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
  options.memory_budget_bytes = arguments.memory_budget_mib << 20;
  options.friction.friction = arguments.friction;
  options.friction.cone_edges = arguments.cone_edges;
  options.friction.convention = parseConeConvention(arguments.cone_convention);
  options.friction.contact = parseContactModel(arguments.contact_model);
  options.friction.torsional_friction = arguments.torsional_friction;
  options.torque_scale = arguments.torque_scale;
  if (!arguments.wrench.empty()) {
    options.resistance_wrench = Wrench(Eigen::Map<const Wrench>(arguments.wrench.data()));
  } else if (!arguments.gravity.empty()) {
    if (!(arguments.mass && std::isfinite(*arguments.mass) && *arguments.mass > 0.0)) {
      throw InputError("--mass must be finite and > 0");
    }
    Wrench w = Wrench::Zero();  // the weight acts at the centre of mass: no torque about it
    w.head<3>() = *arguments.mass * Eigen::Vector3d(arguments.gravity[0], arguments.gravity[1], arguments.gravity[2]);
    options.resistance_wrench = w;
  }
  if (options.metrics.resistance && !options.resistance_wrench) {
    throw InputError("metric resistance needs a wrench to resist (--wrench, or --gravity with --mass)");
  }
  if (arguments.threads < 1) throw InputError("--threads must be >= 1, got " + std::to_string(arguments.threads));
  validateEvaluationOptions(options);
  const std::vector<GraspLine> lines = readGraspFile(arguments.grasps);  // before the mesh: fail fast
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;

  std::vector<GraspSpec> grasps;
  for (const GraspLine& line : lines) {
    if (line.grasp) grasps.push_back(*line.grasp);
  }
  const std::vector<GraspEvaluation> evaluations = evaluateGrasps(object, grasps, options, arguments.threads);

  const bool table = arguments.format == "table";
  std::vector<std::string> header = {"id", "fc"};
  for (const NamedValue<Metric>& metric : metricNames()) {
    if (options.metrics.has(metric.value)) header.emplace_back(metric.name);
  }
  header.insert(header.end(), {"mu", "d", "status", "facets", "time_us"});
  std::vector<std::vector<std::string>> rows = {header};
  std::size_t ok = 0, not_closure = 0, failed = 0, errors = 0, next = 0;
  double total_us = 0.0;
  for (const GraspLine& line : lines) {
    nlohmann::ordered_json record;
    std::string status;
    if (!line.grasp) {
      record = errorRecord(line.id, line.error);
      ++errors;
      warn(line.error);
    } else {
      const GraspEvaluation& evaluation = evaluations[next++];
      record = evaluationRecord(evaluation, options.metrics);
      if (!evaluation.ok()) {
        ++errors;
        warn(evaluation.error);
      } else {
        total_us += evaluation.time_us;
        switch (evaluation.quality.status) {
          case QualityStatus::kOk: ++ok; break;
          case QualityStatus::kNotForceClosure: ++not_closure; break;
          default: ++failed; break;
        }
      }
    }
    status = record["status"].get<std::string>();
    if (table) {
      auto value = [&](std::string_view key) {
        return record.contains(key) ? formatValue(record[std::string(key)].get<double>()) : std::string("-");
      };
      const std::string fc = record.contains("force_closure") ? (record["force_closure"].get<bool>() ? "yes" : "no") : "-";
      std::vector<std::string> row = {line.id, fc};
      for (const NamedValue<Metric>& metric : metricNames()) {
        if (options.metrics.has(metric.value)) row.push_back(value(metric.name));
      }
      row.insert(row.end(), {value("friction"), value("cone_edges"), status, value("facets_built"), value("time_us")});
      rows.push_back(row);
    } else {
      std::cout << record.dump() << "\n";
    }
  }
  if (table) printTable(rows);
  std::cout.flush();
  std::cerr << "graspq: " << lines.size() << " grasps: " << ok << " force closure, " << not_closure
            << " not force closure, " << failed << " numerical failures, " << errors << " malformed; method "
            << toString(options.method) << ", " << formatValue(total_us / 1000.0)
            << " ms in metrics (object set-up excluded)\n";
  return errors > 0 ? 2 : 0;
}

}  // namespace graspq::cli
