#include "cli_common.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace graspq::cli {

nlohmann::json toJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void warn(const std::string& message) { std::cerr << "graspq: warning: " << message << "\n"; }

/// Loads the mesh, prints the loader's warnings and the open-mesh warning of DESIGN.md.
std::unique_ptr<const GraspedObject> loadObject(const MeshArguments& arguments) {
  LoadedMesh loaded = loadMesh(arguments.mesh, MeshLoadOptions{.strict_stl = !arguments.lenient_stl});
  for (const std::string& w : loaded.warnings) warn(w);
  auto owned = std::make_unique<const GraspedObject>(std::move(loaded.mesh));
  const GraspedObject& object = *owned;
  const MeshProperties& p = object.properties();
  for (const std::string& w : object.orientation().warnings) warn(arguments.mesh + ": " + w);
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

}  // namespace graspq::cli
