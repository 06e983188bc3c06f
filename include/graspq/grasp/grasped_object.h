/// @file
/// @brief An object to grasp: its mesh, its DESIGN.md mass properties and its object wrench
/// spaces, built once and shared by every grasp (and every thread).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <tuple>

#include "graspq/mesh/closest_point.h"
#include "graspq/mesh/mass_properties.h"
#include "graspq/mesh/orientation.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/metrics/grasp_quality.h"
#include "graspq/wrench/object_wrench_space.h"
#include "graspq/wrench/wrench_space.h"

namespace graspq {

/// Which OWS points the `paper` method associates with facets.
enum class OwsVertices {
  kAll,   ///< every OWS point (exact: a point inside CH(OWS) leaves later than some vertex)
  kHull,  ///< V(CH(OWS)) by qhull, as in the paper (refused beyond memory_budget_bytes)
};

/// How grasps are evaluated.
struct EvaluationOptions {
  FrictionModel friction;             ///< default friction model (a grasp may override mu and d)
  MetricSelection metrics;            ///< which metrics (see methodMetrics())
  std::string method = "support";     ///< see availableMethods()
  /// Torques are divided by this for Q1 (and, harmlessly, for every other metric, which is
  /// invariant). Default: the object's rho.
  std::optional<double> torque_scale;
  /// The task wrench space for metric qtws (rows [f; torque about the centre of mass], torques
  /// not yet scaled), or null.
  std::shared_ptr<const WrenchPoints> task_wrenches;
  OwsVertices ows_vertices = OwsVertices::kAll;
  std::size_t memory_budget_bytes = std::size_t{8} << 30;  ///< for CH(OWS) with kHull
  BruteForceOptions brute;            ///< tolerances of the reference method (shared by all)
};

/// The method names `evaluate` accepts, fastest exact method first.
std::span<const std::string_view> availableMethods();

/// The metrics a method can compute.
MetricSelection methodMetrics(std::string_view method);

/// @throws InputError for an unknown method, a metric the method does not compute, qtws without
/// task wrenches, a bad friction model or a torque scale <= 0.
void validateEvaluationOptions(const EvaluationOptions& options);

/// An object with everything grasp evaluation needs from it. Thread-safe: OWS sets are built on
/// first use under a lock and then only read.
class GraspedObject {
 public:
  /// Orients the mesh (orientMesh) and computes its properties from the oriented mesh.
  explicit GraspedObject(TriangleMesh mesh);

  /// The mesh as given, with the triangles that disagreed with their neighbours reversed
  /// (orientation().reoriented_triangles of them); properties().oriented_triangles face outward.
  const TriangleMesh& mesh() const { return mesh_; }
  const MeshProperties& properties() const { return properties_; }
  /// What orienting the mesh found and did, with its warnings.
  const OrientationReport& orientation() const { return orientation_; }

  /// The OWS for a friction model with torques divided by `torque_scale`; built once per
  /// (mu, d, convention, torque_scale) and cached.
  const ObjectWrenchSpace& objectWrenchSpace(const FrictionModel& model, double torque_scale) const;
  /// Its points.
  const WrenchPoints& objectWrenchPoints(const FrictionModel& model, double torque_scale) const {
    return objectWrenchSpace(model, torque_scale).points();
  }

  /// Closest points and ray casts on the surface (an AABB tree), built on first use, once.
  const SurfaceLocator& surfaceLocator() const;

  /// Quality of a grasp with `contacts` under `model` (the grasp's own mu and d), by the method of
  /// `options`. Numerical outcomes are statuses; invalid contacts throw InputError.
  GraspQuality evaluate(std::span<const Contact> contacts, const FrictionModel& model,
                        const EvaluationOptions& options) const;

 private:
  TriangleMesh mesh_;
  OrientationReport orientation_;
  MeshProperties properties_;
  using OwsKey = std::tuple<double, int, int, double>;
  mutable std::mutex ows_mutex_;
  mutable std::map<OwsKey, std::unique_ptr<ObjectWrenchSpace>> ows_;
  mutable std::once_flag locator_once_;
  mutable std::unique_ptr<const SurfaceLocator> locator_;
};

}  // namespace graspq
