// The evaluation side of the bindings, shared by evaluation_bindings.cpp and
// analysis_bindings.cpp: the Python GraspedObject and the Quality record, thin over the library's
// evaluation layer (graspq/grasp/evaluation.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "graspq/grasp/evaluation.h"

namespace graspq::python {

/// One evaluated grasp (graspq.Quality): the library's evaluation and the metrics selected.
struct QualityResult {
  GraspEvaluation evaluation;
  MetricSelection metrics;
  bool has_model = true;  ///< false for the metrics of raw wrench points (no friction model)
  const GraspQuality& quality() const { return evaluation.quality; }
  /// The `graspq eval` record (without friction and cone_edges when there is no model).
  nlohmann::ordered_json record() const;
};

/// A grasp from positions and normals (N x 3 each; normals None: every contact is snapped to the
/// surface when evaluated), checked with the library's messages.
GraspSpec makeGrasp(const py::handle& positions, const py::handle& normals, const std::string& id,
                    std::optional<double> friction, std::optional<int> cone_edges,
                    const std::optional<std::string>& contact_model = std::nullopt,
                    std::optional<double> torsional_friction = std::nullopt,
                    const py::handle& contact_models = py::none());
/// The grasp of a call taking `grasp_or_positions, normals=None`: a Grasp (then normals must be
/// None), or positions and normals N x 3 (normals None: every contact is snapped when evaluated).
GraspSpec graspArgument(const py::handle& grasp_or_positions, const py::handle& normals, const std::string& id);
/// Checks a grasp's contacts (positions of the contacts to snap, positions and normals of the others).
void validateGrasp(const GraspSpec& grasp, const std::string& at);

/// The EvaluationOptions of `graspq eval`'s flags, validated (validateEvaluationOptions).
EvaluationOptions makeEvaluationOptions(const std::string& method, const py::handle& metrics, double friction,
                                        int cone_edges, std::optional<double> torque_scale,
                                        const std::string& cone_convention, const py::handle& task_wrenches,
                                        const std::string& ows_vertices, std::size_t memory_budget_mib,
                                        const std::string& ows_model, const std::optional<std::string>& contact_model = std::nullopt,
                                        std::optional<double> torsional_friction = std::nullopt,
                                        const py::handle& wrench = py::none(), const py::handle& gravity = py::none(),
                                        std::optional<double> mass = std::nullopt, const std::string& gws = "l1");

/// graspq.GraspedObject: a GraspedObject (not movable: it owns mutexes) with where it came from
/// and the warnings the library reports about it.
class PyGraspedObject {
 public:
  PyGraspedObject(std::unique_ptr<const GraspedObject> object, std::string source, std::string format,
                  std::vector<std::string> warnings)
      : object_(std::move(object)), source_(std::move(source)), format_(std::move(format)), warnings_(std::move(warnings)) {}

  const GraspedObject& object() const { return *object_; }
  const std::string& source() const { return source_; }
  const std::string& format() const { return format_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// One grasp, timed like `graspq eval` (set-up excluded). Call without the GIL.
  QualityResult evaluate(const GraspSpec& grasp, const EvaluationOptions& options,
                         const ContactCheckOptions& check = {}) const;
  /// Many grasps in a task arena of `threads` threads (0: automatic), in input order. The first
  /// failing grasp's error (in input order) is raised. Call without the GIL.
  std::vector<QualityResult> evaluateBatch(const std::vector<GraspSpec>& grasps, const EvaluationOptions& options,
                                           int threads, const ContactCheckOptions& check = {}) const;

 private:
  std::unique_ptr<const GraspedObject> object_;
  std::string source_;
  std::string format_;
  std::vector<std::string> warnings_;
};

}  // namespace graspq::python
