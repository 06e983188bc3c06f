/// @file
/// @brief An object to grasp: its mesh, its mass properties (docs/design.md section 1) and the
/// structures built on it (object wrench spaces, their indices, disturbance cones, the surface
/// locator), each built once and shared by every grasp and every thread.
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
#include "graspq/metrics/disturbance_surface.h"
#include "graspq/metrics/grasp_quality.h"
#include "graspq/metrics/linf_quality.h"
#include "graspq/names.h"
#include "graspq/wrench/object_wrench_space.h"
#include "graspq/wrench/ows_model.h"
#include "graspq/wrench/wrench_space.h"

namespace graspq {

/// Which OWS points the `paper` method associates with facets.
enum class OwsVertices {
  kAll,   ///< every OWS point (exact: a point inside CH(OWS) leaves later than some vertex)
  kHull,  ///< V(CH(OWS)) by qhull, as in the paper (refused beyond memory_budget_bytes)
};

/// "all", "hull".
std::span<const NamedValue<OwsVertices>> owsVerticesNames();
std::string_view toString(OwsVertices vertices);
/// @throws InputError naming the known values.
OwsVertices parseOwsVertices(std::string_view name);

/// The default bounds on one grasp's work (EvaluationOptions; docs/inputs.md): far above what
/// ordinary grasps need (4 contacts at d = 8 make 32 points; brute's full hull of 4 contacts at
/// d = 32 has about 34,000 facets, support builds a few hundred).
inline constexpr std::size_t kDefaultMaxPoints = 65535;
inline constexpr std::size_t kDefaultMaxFacets = 200000;

/// How grasps are evaluated.
struct EvaluationOptions {
  Method method = Method::kSupport;  ///< see methodNames()
  MetricSelection metrics;           ///< which metrics (a subset of methodMetrics(method))
  /// The friction model of the grasp (mu, d, convention). A grasp file's own "friction" and
  /// "cone_edges" are applied by resolveGraspOptions() (grasp/evaluation.h).
  FrictionModel friction;
  /// Torques are divided by this for Q1 (and, harmlessly, for every other metric, which is
  /// invariant). Default: the object's rho.
  std::optional<double> torque_scale;
  /// The task wrench space for metric qtws (rows [f; torque about the centre of mass], torques
  /// not yet scaled), or null.
  std::shared_ptr<const WrenchPoints> task_wrenches;
  /// The wrench w [f; torque about the centre of mass], torques not yet scaled, for metric
  /// resistance (the largest t with -t w in the GWS), or unset.
  std::optional<Wrench> resistance_wrench;
  /// Which disturbance wrenches make up the OWS (docs/ows-model.md): the vertex model of Liu and
  /// Carpin (the default: the reference values are computed with it), or the face model, which
  /// does not depend on how flat faces are tessellated.
  OwsModel ows_model = OwsModel::kVertex;
  /// The friction coefficient of the OWS's disturbance cones when it differs from the contacts'
  /// (robust quality perturbs the contacts' friction, not the disturbances': docs/robust.md);
  /// unset: friction.friction.
  std::optional<double> ows_friction;
  OwsVertices ows_vertices = OwsVertices::kAll;
  /// The norm of the contact forces that bounds the GWS (metrics/linf_quality.h): l1, the hull
  /// of the contacts' wrenches (the default), or linf, GraspIt!'s L-infinity GWS (methods support
  /// and brute; brute and the volume enumerate at most kLinfEnumerationLimit points).
  GwsNorm gws = GwsNorm::kL1;
  /// For the OWS points (owsBytesBound()) and for CH(OWS) with kHull.
  std::size_t memory_budget_bytes = std::size_t{8} << 30;
  BruteForceOptions brute;  ///< tolerances of the reference method (shared by all)
  /// Bounds on one grasp's work. A grasp past one is not evaluated further: its status is
  /// kLimitExceeded or kTimeLimit, its message says which limit and how to raise it, and the
  /// other grasps of a batch go on (docs/inputs.md).
  /// GWS points (contacts x cone edges), checked before anything is built. The partial-hull
  /// methods take at most 65,535 points: above that (with a raised limit) they fall back to
  /// qhull's full hull within the same limits.
  std::size_t max_points = kDefaultMaxPoints;
  /// Hull facets created: by the partial hull (checked at each expansion) or by qhull (checked
  /// each time qhull has created about 1,000 more facets).
  std::size_t max_facets = kDefaultMaxFacets;
  /// Per-grasp time limit in milliseconds from the start of evaluate(); 0: none. Checked at each
  /// partial-hull expansion, every ~1,000 facets qhull creates and every 2,048 OWS points of
  /// brute's support function.
  double time_limit_ms = 0.0;
  /// The contact model of a jaw grasp's contacts when its grasp line names none (grasp/jaw.h,
  /// resolveGraspOptions()); a front end whose user names a model sets it here too.
  ContactModel jaw_contact_model = ContactModel::kSoft;
};

/// The options of `method` with every metric it computes (qtws only with task wrenches).
EvaluationOptions defaultEvaluationOptions(Method method = Method::kSupport);

/// @throws InputError for a metric the method does not compute, no metric, qtws without task
/// wrenches, resistance without a non-zero finite wrench, an empty task wrench space, a bad
/// friction model (validateFrictionModel: mu in (0, 1e6], d in [3, 4096]), a torque scale <= 0,
/// max_points or max_facets 0, or a time limit that is negative or not finite. The messages name
/// the parameters ("task wrenches"), not the flags of a front end. Every front end (command line,
/// grasp lines, Python) validates through this function.
void validateEvaluationOptions(const EvaluationOptions& options);

/// An object with everything grasp evaluation needs from it. Thread-safe: every structure is
/// built on first use under a lock and then only read.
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
  /// The length of the diagonal of the bounding box of the vertices (0 without vertices),
  /// computed once: the scale of the contact check's default distance tolerance.
  double boundingBoxDiagonal() const { return bounding_box_diagonal_; }

  /// The torque scale of `options`: its own, or rho.
  double torqueScale(const EvaluationOptions& options) const {
    return options.torque_scale.value_or(properties_.rho);
  }

  /// The OWS for a friction model with torques divided by `torque_scale`; built once per
  /// (mu, d, convention, torque_scale, OWS model) and cached.
  const ObjectWrenchSpace& objectWrenchSpace(const FrictionModel& model, double torque_scale,
                                             OwsModel ows_model = OwsModel::kVertex) const;
  /// An upper bound on the bytes of the OWS points of (model, OWS model), known before it is
  /// built: 48 bytes (6 doubles) per point, d points per vertex (vertex model) or per triangle
  /// corner (face model). evaluate() refuses a grasp whose OWS would exceed
  /// EvaluationOptions::memory_budget_bytes (QualityStatus::kLimitExceeded), and prepare() does
  /// not build it.
  std::size_t owsBytesBound(const FrictionModel& model, OwsModel ows_model) const;
  /// Its points.
  const WrenchPoints& objectWrenchPoints(const FrictionModel& model, double torque_scale,
                                         OwsModel ows_model = OwsModel::kVertex) const {
    return objectWrenchSpace(model, torque_scale, ows_model).points();
  }

  /// The per-vertex friction cones of the disturbance-surface computations, built once per
  /// (friction model, cone, angular tolerance) and cached.
  const DisturbanceCones& disturbanceCones(const FrictionModel& model, const DisturbanceOptions& options) const;

  /// Closest points and ray casts on the surface (an AABB tree), built on first use, once.
  const SurfaceLocator& surfaceLocator() const;

  /// Builds what `options` needs from the object (the OWS, its support index, its ellipsoid,
  /// CH(OWS)), so that evaluate() then times only the grasp. Idempotent and thread-safe.
  void prepare(const EvaluationOptions& options) const;

  /// Quality of a grasp with `contacts` by the method, metrics and friction model of `options`.
  /// Numerical outcomes are statuses; invalid contacts or options throw InputError.
  GraspQuality evaluate(std::span<const Contact> contacts, const EvaluationOptions& options) const;

 private:
  TriangleMesh mesh_;
  OrientationReport orientation_;
  MeshProperties properties_;
  double bounding_box_diagonal_ = 0.0;
  using OwsKey = std::tuple<double, int, int, double, int>;
  mutable std::mutex ows_mutex_;
  mutable std::map<OwsKey, std::unique_ptr<ObjectWrenchSpace>> ows_;
  // (mu, d, convention, contact model, gamma, cone, angular tolerance): the cones keep the
  // model, and DisturbanceResistance builds the grasp's wrench space from it.
  using ConesKey = std::tuple<double, int, int, int, double, int, double>;
  mutable std::mutex cones_mutex_;
  mutable std::map<ConesKey, std::unique_ptr<const DisturbanceCones>> cones_;
  mutable std::once_flag locator_once_;
  mutable std::unique_ptr<const SurfaceLocator> locator_;
};

}  // namespace graspq
