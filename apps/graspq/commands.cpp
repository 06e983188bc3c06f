#include "commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/quality_record.h"
#include "graspq/grasp/task_wrench_file.h"

namespace graspq::cli {
namespace {

nlohmann::json toJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void warn(const std::string& message) { std::cerr << "graspq: warning: " << message << "\n"; }

/// Loads the mesh, prints the loader's warnings and the open-mesh warning of DESIGN.md.
std::unique_ptr<const GraspedObject> loadObject(const MeshArguments& arguments) {
  LoadedMesh loaded = loadMesh(arguments.mesh, MeshLoadOptions{.strict_stl = !arguments.lenient_stl});
  for (const std::string& w : loaded.warnings) warn(w);
  auto owned = std::make_unique<const GraspedObject>(std::move(loaded.mesh));
  const GraspedObject& object = *owned;
  const MeshProperties& p = object.properties();
  if (!p.closed) {
    warn(arguments.mesh + ": mesh is open (" + std::to_string(p.boundary_edges) + " boundary and " +
         std::to_string(p.nonmanifold_edges) +
         " non-manifold edges): centre of mass taken as the area centroid, volume not meaningful");
  } else if (p.center_is_area_centroid) {
    warn(arguments.mesh + ": closed mesh encloses no volume: centre of mass taken as the area centroid");
  }
  if (p.normal_vertices.size() < static_cast<std::size_t>(object.mesh().vertices.rows())) {
    warn(arguments.mesh + ": " + std::to_string(object.mesh().vertices.rows() - static_cast<Eigen::Index>(p.normal_vertices.size())) +
         " vertices have a zero normal and are skipped in the object wrench space");
  }
  return owned;
}

MetricSelection parseMetrics(const std::string& text) {
  MetricSelection selection{false, false, false, false};
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    if (name == "q1") {
      selection.q1 = true;
    } else if (name == "qows") {
      selection.qows = true;
    } else if (name == "qellipsoid") {
      selection.qellipsoid = true;
    } else if (name == "qtws") {
      selection.qtws = true;
    } else {
      throw InputError("unknown metric '" + name + "' in --metric (available: q1, qows, qellipsoid, qtws)");
    }
  }
  return selection;
}

std::string formatValue(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

bool record_has(const MetricSelection& m, std::string_view metric) {
  return (metric == "q1" && m.q1) || (metric == "qows" && m.qows) || (metric == "qellipsoid" && m.qellipsoid) ||
         (metric == "qtws" && m.qtws);
}

/// Builds what the method needs from the object (OWS, its index, ellipsoid, CH(OWS)) before the
/// grasp is timed: object set-up is reported apart.
void prepareObject(const GraspedObject& object, const FrictionModel& model, double torque_scale,
                   const EvaluationOptions& options) {
  const MetricSelection& m = options.metrics;
  if (!m.qows && !m.qellipsoid) return;
  const ObjectWrenchSpace& ows = object.objectWrenchSpace(model, torque_scale);
  if (ows.empty()) return;
  if (options.method == "support" && m.qows) ows.supportIndex();
  if (m.qellipsoid) ows.enclosingEllipsoid();
  if (options.method == "paper" && options.ows_vertices == OwsVertices::kHull) ows.hullVertices(options.memory_budget_bytes);
}

/// Prints rows as left-aligned columns, the first row as the header, with a rule under it.
void printTable(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::string line;
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      line += rows[r][c] + std::string(widths[c] - rows[r][c].size() + (c + 1 < rows[r].size() ? 2 : 0), ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::cout << line << "\n";
    if (r == 0) std::cout << std::string(line.size(), '-') << "\n";
  }
}

}  // namespace

int runInfo(const InfoArguments& arguments) {
  if (arguments.cone_edges < 3) throw InputError("a friction cone needs at least 3 edges, got " + std::to_string(arguments.cone_edges));
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;
  const MeshProperties& p = object.properties();
  nlohmann::json out = {
      {"mesh", arguments.mesh.mesh},
      {"vertices", object.mesh().vertices.rows()},
      {"triangles", object.mesh().triangles.rows()},
      {"closed", p.closed},
      {"boundary_edges", p.boundary_edges},
      {"nonmanifold_edges", p.nonmanifold_edges},
      {"degenerate_triangles", p.degenerate_triangles},
      {"orientation_flipped", p.orientation_flipped},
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
  options.method = arguments.method;
  if (arguments.metrics.empty()) {
    options.metrics = methodMetrics(options.method);
    options.metrics.qtws = options.metrics.qtws && !arguments.tws.empty();
  } else {
    options.metrics = parseMetrics(arguments.metrics);
  }
  if (!arguments.tws.empty()) {
    options.task_wrenches = std::make_shared<const WrenchPoints>(readTaskWrenchFile(arguments.tws));
  }
  options.ows_vertices = arguments.ows_vertices == "hull" ? OwsVertices::kHull : OwsVertices::kAll;
  options.memory_budget_bytes = arguments.memory_budget_mib << 20;
  options.friction.friction = arguments.friction;
  options.friction.cone_edges = arguments.cone_edges;
  options.friction.convention =
      arguments.cone_convention == "unit-normal" ? ConeConvention::kUnitNormalComponent : ConeConvention::kUnitEdges;
  options.torque_scale = arguments.torque_scale;
  validateEvaluationOptions(options);
  const std::vector<GraspLine> lines = readGraspFile(arguments.grasps);  // before the mesh: fail fast
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;
  const double torque_scale = options.torque_scale.value_or(object.properties().rho);

  const bool table = arguments.format == "table";
  std::vector<std::string> header = {"id", "fc"};
  for (const char* metric : {"q1", "qows", "qellipsoid", "qtws"}) {
    if (record_has(options.metrics, metric)) header.push_back(metric);
  }
  header.insert(header.end(), {"mu", "d", "status", "facets", "time_us"});
  std::vector<std::vector<std::string>> rows = {header};
  std::size_t ok = 0, not_closure = 0, failed = 0, errors = 0;
  double total_us = 0.0;
  for (const GraspLine& line : lines) {
    nlohmann::ordered_json record;
    std::string status;
    if (!line.grasp) {
      status = "error";
      record["id"] = line.id;
      record["status"] = status;
      record["message"] = line.error;
      ++errors;
      warn(line.error);
    } else {
      FrictionModel model = options.friction;
      if (line.grasp->friction) model.friction = *line.grasp->friction;
      if (line.grasp->cone_edges) model.cone_edges = *line.grasp->cone_edges;
      prepareObject(object, model, torque_scale, options);  // object set-up, not timed
      const auto start = std::chrono::steady_clock::now();
      const GraspQuality quality = object.evaluate(line.grasp->contacts, model, options);
      const double time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
      total_us += time_us;
      status = std::string(toString(quality.status));
      record = qualityRecord(line.id, quality, options.metrics, model, time_us);
      switch (quality.status) {
        case QualityStatus::kOk: ++ok; break;
        case QualityStatus::kNotForceClosure: ++not_closure; break;
        default: ++failed; break;
      }
    }
    if (table) {
      auto value = [&](const char* key) { return record.contains(key) ? formatValue(record[key].get<double>()) : std::string("-"); };
      const std::string fc = record.contains("force_closure") ? (record["force_closure"].get<bool>() ? "yes" : "no") : "-";
      std::vector<std::string> row = {line.id, fc};
      for (const char* metric : {"q1", "qows", "qellipsoid", "qtws"}) {
        if (record_has(options.metrics, metric)) row.push_back(value(metric));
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
            << options.method << ", " << formatValue(total_us / 1000.0) << " ms in metrics (object set-up excluded)\n";
  return errors > 0 ? 2 : 0;
}

}  // namespace graspq::cli
