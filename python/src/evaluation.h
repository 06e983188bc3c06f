// The evaluation side of the bindings, shared by evaluation_bindings.cpp and
// analysis_bindings.cpp: the Python GraspedObject and the Quality record.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"

namespace graspq::python {

/// One evaluated grasp: what qualityRecord() turns into a `graspq eval` JSON record.
struct QualityResult {
  std::string id;
  GraspQuality quality;
  MetricSelection metrics;
  std::optional<FrictionModel> model;  ///< absent for the metrics of raw wrench points
  double time_us = 0.0;
  nlohmann::ordered_json record() const;
};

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

 private:
  std::unique_ptr<GraspedObject> object_;
  std::string source_;
  std::string format_;
  std::vector<std::string> warnings_;
};

}  // namespace graspq::python
