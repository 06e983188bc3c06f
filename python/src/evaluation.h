// The evaluation side of the bindings, shared by evaluation_bindings.cpp and
// analysis_bindings.cpp: the Python GraspedObject and the Quality record.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/metrics/disturbance_surface.h"

namespace graspq::python {

/// A contact given without a normal, moved to the closest surface point (snapContactsWithoutNormal).
struct SnapRecord {
  std::size_t contact = 0;
  double distance = 0.0;
  Eigen::Vector3d position, normal;  ///< where it went, and that triangle's outward normal
};

/// Snaps the grasp's contacts without a normal (not timed, as `graspq eval` does); returns what moved.
std::vector<SnapRecord> snapGrasp(GraspSpec& grasp, const GraspedObject& object);
/// The "snapped" array of the CLI's records.
nlohmann::ordered_json snappedJson(const std::vector<SnapRecord>& snapped);

/// One evaluated grasp: what qualityRecord() turns into a `graspq eval` JSON record.
struct QualityResult {
  std::string id;
  GraspQuality quality;
  MetricSelection metrics;
  std::optional<FrictionModel> model;  ///< absent for the metrics of raw wrench points
  double time_us = 0.0;
  std::vector<SnapRecord> snapped;     ///< the record's "snapped", when contacts were snapped
  nlohmann::ordered_json record() const;
};

/// A grasp from positions and normals (N x 3 each; normals None: every contact is snapped to the
/// surface when evaluated), checked with the library's messages.
GraspSpec makeGrasp(const py::handle& positions, const py::handle& normals, const std::string& id,
                    std::optional<double> friction, std::optional<int> cone_edges);
/// The grasp of a call taking `grasp_or_positions, normals=None`: a Grasp (then normals must be
/// None), or positions and normals N x 3 (normals None: every contact is snapped when evaluated).
GraspSpec graspArgument(const py::handle& grasp_or_positions, const py::handle& normals, const std::string& id);
/// Checks a grasp's contacts (positions of the contacts to snap, positions and normals of the others).
void validateGrasp(const GraspSpec& grasp, const std::string& at);

/// The EvaluationOptions of `graspq eval`'s flags, validated (validateEvaluationOptions).
EvaluationOptions makeEvaluationOptions(const std::string& method, const py::handle& metrics, double friction,
                                        int cone_edges, std::optional<double> torque_scale,
                                        const std::string& cone_convention, const py::handle& task_wrenches,
                                        const std::string& ows_vertices, std::size_t memory_budget_mib);

/// graspq.GraspedObject: a GraspedObject (not movable: it owns mutexes) with where it came from
/// and the warnings the CLI would print about it.
class PyGraspedObject {
 public:
  PyGraspedObject(TriangleMesh mesh, std::string source, std::string format, std::vector<std::string> warnings);

  const GraspedObject& object() const { return *object_; }
  const std::string& source() const { return source_; }
  const std::string& format() const { return format_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// The grasp's friction model: the options' with the grasp's own mu and d.
  static FrictionModel modelFor(const GraspSpec& grasp, const EvaluationOptions& options);
  double torqueScale(const EvaluationOptions& options) const;
  /// Builds what the method needs from the object (as `graspq eval` does before timing).
  void prepare(const FrictionModel& model, const EvaluationOptions& options) const;
  /// One grasp, timed like `graspq eval` (set-up excluded). Call without the GIL.
  QualityResult evaluate(const GraspSpec& grasp, const EvaluationOptions& options) const;
  /// Many grasps in a task arena of `threads` threads (0: automatic), in input order. The first
  /// failing grasp's exception (in input order) is rethrown. Call without the GIL.
  std::vector<QualityResult> evaluateBatch(const std::vector<GraspSpec>& grasps, const EvaluationOptions& options,
                                           int threads) const;
  /// The friction cones of the disturbance computations for (model, options), built once and cached.
  const DisturbanceCones& disturbanceCones(const FrictionModel& model, const DisturbanceOptions& options) const;

 private:
  std::unique_ptr<GraspedObject> object_;
  std::string source_;
  std::string format_;
  std::vector<std::string> warnings_;
  using ConesKey = std::tuple<double, int, int, double>;
  mutable std::mutex cones_mutex_;
  mutable std::map<ConesKey, std::unique_ptr<const DisturbanceCones>> cones_;
};

}  // namespace graspq::python
