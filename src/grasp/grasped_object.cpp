#include "graspq/grasp/grasped_object.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "graspq/metrics/ellipsoid.h"
#include "graspq/metrics/force_closure.h"
#include "graspq/metrics/grasp_matrix.h"
#include "graspq/metrics/gws_volume.h"
#include "graspq/metrics/ows_support.h"
#include "graspq/metrics/paper_method.h"
#include "graspq/metrics/support_method.h"

namespace graspq {
namespace {

constexpr std::array<NamedValue<OwsVertices>, 2> kOwsVerticesNames{{
    {OwsVertices::kAll, "all"},
    {OwsVertices::kHull, "hull"},
}};

GraspQuality degenerate(Method method, std::string message) {
  GraspQuality result;
  result.method = method;
  result.status = QualityStatus::kDegenerateInput;
  result.message = std::move(message);
  return result;
}

/// The partial-hull method's qhull counterpart, for a GWS too large for the partial hull.
Method qhullCounterpart(Method method) {
  switch (method) {
    case Method::kSupport:
    case Method::kPqh:
    case Method::kPaper: return Method::kBrute;
    case Method::kEllipsoidPartial: return Method::kEllipsoidQhull;
    case Method::kBrute:
    case Method::kEllipsoidQhull: return method;
  }
  return method;
}

enum class Limit { kPoints, kFacets, kTime };

/// What a limited grasp's message adds: the limit in force and how to raise it.
std::string howToRaise(Limit limit, const EvaluationOptions& options) {
  std::ostringstream os;
  switch (limit) {
    case Limit::kPoints:
      os << " (max_points = " << options.max_points << "; raise it with --max-points, or max_points= in Python)";
      break;
    case Limit::kFacets:
      os << " (max_facets = " << options.max_facets << "; raise it with --max-facets, or max_facets= in Python)";
      break;
    case Limit::kTime:
      os << " (time_limit_ms = " << options.time_limit_ms
         << "; raise it with --time-limit-ms, or time_limit_ms= in Python)";
      break;
  }
  return os.str();
}

/// The GWS rows of each contact (graspWrenchPoints() order).
std::vector<int> contactGroupSizes(std::span<const Contact> contacts, const FrictionModel& model) {
  std::vector<int> sizes;
  sizes.reserve(contacts.size());
  for (const Contact& c : contacts) sizes.push_back(contactWrenchCount(contactModelOf(c, model), model.cone_edges));
  return sizes;
}

/// The metrics of the L-infinity GWS (metrics/linf_quality.h): Q1, Q_OWS, Q_TWS and resistance
/// by the implicit hull (support) or by enumeration and qhull (brute); volume, msv and isotropy
/// are left to the caller.
GraspQuality evaluateLinf(std::span<const Contact> contacts, const WrenchPoints& gws, const ObjectWrenchSpace* ows,
                          const WrenchPoints& tws, const EvaluationOptions& options,
                          const SupportMethodOptions& partial, const BruteForceOptions& brute, double torque_scale) {
  const MetricSelection& metrics = options.metrics;
  const std::vector<int> sizes = contactGroupSizes(contacts, options.friction);
  WrenchPoints opposed(metrics.resistance ? 1 : 0, 6);
  if (metrics.resistance) {
    opposed.row(0) = -options.resistance_wrench->transpose();
    opposed.rightCols<3>() /= torque_scale;
  }
  if (options.method == Method::kBrute) {
    static const WrenchPoints kNoPoints(0, 6);
    return linfBruteQuality(gws, sizes, metrics.qows ? ows->points() : kNoPoints, tws, opposed, metrics, brute);
  }
  std::optional<IndexedPointSupport> ows_support;
  std::optional<PointSetSupport> tws_support, resist_support;
  LinfDisturbances k;
  if (metrics.qows) k.ows = &ows_support.emplace(ows->supportIndex());
  if (metrics.qtws) k.tws = &tws_support.emplace(tws);
  if (metrics.resistance) k.resist = &resist_support.emplace(opposed);
  return linfSupportQuality(gws, sizes, k, metrics.q1, partial);
}

}  // namespace

std::span<const NamedValue<OwsVertices>> owsVerticesNames() { return kOwsVerticesNames; }
std::string_view toString(OwsVertices vertices) { return nameOf(owsVerticesNames(), vertices); }
OwsVertices parseOwsVertices(std::string_view name) { return parseName(owsVerticesNames(), name, "OWS vertex set"); }

EvaluationOptions defaultEvaluationOptions(Method method) {
  EvaluationOptions options;
  options.method = method;
  options.metrics = methodMetrics(method);
  options.metrics.qtws = false;  // only with task wrenches
  return options;
}

void validateEvaluationOptions(const EvaluationOptions& options) {
  validateFrictionModel(options.friction);
  if (options.torque_scale && !(std::isfinite(*options.torque_scale) && *options.torque_scale > 0.0)) {
    throw InputError("torque scale must be finite and > 0");
  }
  const MetricSelection& asked = options.metrics;
  if (asked.empty()) throw InputError("no metric selected");
  if (options.ows_friction && !(std::isfinite(*options.ows_friction) && *options.ows_friction >= 0.0)) {
    throw InputError("the friction of the object wrench space must be finite and >= 0");
  }
  MetricSelection can = methodMetrics(options.method);
  for (const NamedValue<Metric>& metric : metricNames()) {
    if (methodOptionalMetrics(options.method).has(metric.value)) can.set(metric.value);
  }
  for (const NamedValue<Metric>& metric : metricNames()) {
    if (asked.has(metric.value) && !can.has(metric.value)) {
      throw InputError("method '" + std::string(toString(options.method)) + "' does not compute " +
                       std::string(metric.name) + " (it computes " + metricList(can, ", ") + ")");
    }
  }
  if (asked.qtws && !options.task_wrenches) throw InputError("metric qtws needs a task wrench space");
  if (options.task_wrenches && options.task_wrenches->rows() == 0) throw InputError("the task wrench space is empty");
  if (options.max_points == 0) throw InputError("max_points must be >= 1");
  if (options.max_facets == 0) throw InputError("max_facets must be >= 1");
  if (!(std::isfinite(options.time_limit_ms) && options.time_limit_ms >= 0.0)) {
    throw InputError("the time limit must be finite and >= 0 ms (0: none)");
  }
  if (options.gws == GwsNorm::kLinf && options.method != Method::kSupport && options.method != Method::kBrute) {
    throw InputError("the L-infinity GWS (gws linf) is computed by methods support and brute, not '" +
                     std::string(toString(options.method)) + "'");
  }
  if (asked.resistance && !options.resistance_wrench) throw InputError("metric resistance needs a wrench to resist");
  if (options.resistance_wrench &&
      (!options.resistance_wrench->allFinite() || options.resistance_wrench->isZero(0.0))) {
    throw InputError("the wrench to resist must be finite and non-zero");
  }
}

GraspedObject::GraspedObject(TriangleMesh mesh) {
  OrientedMesh oriented = orientMesh(mesh);
  mesh_ = std::move(oriented.mesh);
  orientation_ = std::move(oriented.report);
  properties_ = computeMeshProperties(mesh_);
  const Points3& v = mesh_.vertices;
  if (v.rows() > 0) bounding_box_diagonal_ = (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm();
}

const ObjectWrenchSpace& GraspedObject::objectWrenchSpace(const FrictionModel& model, double torque_scale,
                                                          OwsModel ows_model) const {
  const OwsKey key{model.friction, model.cone_edges, static_cast<int>(model.convention), torque_scale,
                   static_cast<int>(ows_model)};
  std::lock_guard lock(ows_mutex_);
  auto& slot = ows_[key];
  if (!slot) {
    WrenchPoints points = graspq::objectWrenchPoints(mesh_, properties_, model, torque_scale, ows_model);
    if (model.convention == ConeConvention::kUnitEdges) {
      // Unit forces: the surface index's cone bounds apply (SurfaceSupportIndex); its points come
      // in groups of d sharing an arm, in both OWS models.
      slot = std::make_unique<ObjectWrenchSpace>(
          std::move(points), model.cone_edges, graspq::objectWrenchArms(mesh_, properties_, torque_scale, ows_model));
    } else {
      // Edges longer than 1 (unit normal component): the generic 6-D index, exact but slower.
      slot = std::make_unique<ObjectWrenchSpace>(std::move(points));
    }
  }
  return *slot;
}

const DisturbanceCones& GraspedObject::disturbanceCones(const FrictionModel& model,
                                                        const DisturbanceOptions& options) const {
  const ConesKey key{model.friction, model.cone_edges, static_cast<int>(model.convention),
                     static_cast<int>(model.contact), torsionalFriction(model, properties_.rho), static_cast<int>(options.cone),
                     options.angular_tolerance};
  std::lock_guard lock(cones_mutex_);
  auto& slot = cones_[key];
  if (!slot) slot = std::make_unique<const DisturbanceCones>(mesh_, properties_, model, options);
  return *slot;
}

const SurfaceLocator& GraspedObject::surfaceLocator() const {
  std::call_once(locator_once_, [this] { locator_ = std::make_unique<const SurfaceLocator>(mesh_, properties_); });
  return *locator_;
}

std::size_t GraspedObject::owsBytesBound(const FrictionModel& model, OwsModel ows_model) const {
  const std::size_t places = ows_model == OwsModel::kFace ? 3 * static_cast<std::size_t>(mesh_.triangles.rows())
                                                          : static_cast<std::size_t>(mesh_.vertices.rows());
  return places * static_cast<std::size_t>(std::max(model.cone_edges, 0)) * 6 * sizeof(double);
}

namespace {

/// The friction model of the OWS: the contacts', with EvaluationOptions::ows_friction when set.
FrictionModel owsFrictionModel(const EvaluationOptions& options) {
  FrictionModel model = options.friction;
  if (options.ows_friction) model.friction = *options.ows_friction;
  return model;
}

}  // namespace

void GraspedObject::prepare(const EvaluationOptions& options) const {
  const MetricSelection& m = options.metrics;
  if (!m.qows && !m.qellipsoid) return;
  const FrictionModel ows_model = owsFrictionModel(options);
  if (owsBytesBound(ows_model, options.ows_model) > options.memory_budget_bytes) return;  // evaluate() says so
  const ObjectWrenchSpace& ows = objectWrenchSpace(ows_model, torqueScale(options), options.ows_model);
  if (ows.empty()) return;
  if (options.method == Method::kSupport && m.qows) ows.supportIndex();
  if (m.qellipsoid) ows.enclosingEllipsoid();
  if (options.method == Method::kPaper && options.ows_vertices == OwsVertices::kHull) {
    ows.hullVertices(options.memory_budget_bytes);
  }
}

GraspQuality GraspedObject::evaluate(std::span<const Contact> contacts, const EvaluationOptions& options) const {
  validateEvaluationOptions(options);  // a metric the method cannot compute, qtws without a TWS, ...
  if (contacts.empty()) throw InputError("a grasp needs at least 1 contact");
  for (std::size_t i = 0; i < contacts.size(); ++i) validateContact(contacts[i], "contact " + std::to_string(i));
  const FrictionModel model = withTorsionalFriction(options.friction, properties_.rho);
  const auto start = std::chrono::steady_clock::now();
  const Deadline deadline =
      options.time_limit_ms > 0.0
          ? start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double, std::milli>(std::min(options.time_limit_ms, 1e12)))
          : kNoDeadline;
  // Work limits, before anything is built (the count cannot overflow: d <= 4096): d points per
  // hard contact, 2 d per soft one, 1 per frictionless one.
  std::size_t points = 0;
  for (const Contact& c : contacts) {
    points += static_cast<std::size_t>(contactWrenchCount(contactModelOf(c, model), model.cone_edges));
  }
  if (points > options.max_points) {
    GraspQuality limited;
    limited.method = options.method;
    limited.status = QualityStatus::kLimitExceeded;
    limited.message = "the grasp wrench space would have " + std::to_string(points) + " points (" +
                      std::to_string(contacts.size()) + " contacts, " + std::to_string(model.cone_edges) +
                      " cone edges), more than max_points" + howToRaise(Limit::kPoints, options);
    return limited;
  }
  const double torque_scale = torqueScale(options);
  const WrenchPoints gws = graspWrenchPoints(contacts, properties_.center_of_mass, model, torque_scale);
  const MetricSelection& metrics = options.metrics;
  const Method method = options.method;
  const bool needs_ows = metrics.qows || metrics.qellipsoid;
  if (needs_ows) {
    if (const std::size_t bytes = owsBytesBound(owsFrictionModel(options), options.ows_model);
        bytes > options.memory_budget_bytes) {
      GraspQuality limited;
      limited.method = method;
      limited.status = QualityStatus::kLimitExceeded;
      std::ostringstream os;
      os << "the object wrench space would take up to " << (bytes >> 20) << " MiB (" << model.cone_edges
         << " cone edges at each " << (options.ows_model == OwsModel::kFace ? "triangle corner" : "vertex")
         << "), more than the memory budget of " << (options.memory_budget_bytes >> 20)
         << " MiB; lower the cone edges, or raise it with --memory-budget (memory_budget_mib= in Python)";
      limited.message = os.str();
      return limited;
    }
  }
  const ObjectWrenchSpace* ows =
      needs_ows ? &objectWrenchSpace(owsFrictionModel(options), torque_scale, options.ows_model) : nullptr;
  if (ows != nullptr && ows->empty()) {
    return degenerate(method, "the object wrench space is empty (no vertex has a usable normal)");
  }
  // The task wrenches in the torque scaling of the GWS.
  WrenchPoints tws;
  if (metrics.qtws) {
    tws = *options.task_wrenches;
    tws.rightCols<3>() /= torque_scale;
  }
  SupportMethodOptions partial;
  partial.force_closure_tolerance = options.brute.force_closure_tolerance;
  partial.rank_tolerance = options.brute.hull.rank_tolerance;
  partial.hull.max_facets_built = options.max_facets;
  partial.hull.deadline = deadline;
  BruteForceOptions brute = options.brute;
  brute.hull.max_facets = options.max_facets;
  brute.hull.deadline = deadline;
  // Beyond the partial hull's 65,535 points (max_points raised): qhull's full hull, within the
  // same limits, for the same exact values.
  const Method engine =
      points > PartialHull::kMaxPoints && options.gws == GwsNorm::kL1 ? qhullCounterpart(method) : method;

  GraspQuality result;
  if (options.gws == GwsNorm::kLinf) {
    result = evaluateLinf(contacts, gws, ows, tws, options, partial, brute, torque_scale);
  } else switch (engine) {
    case Method::kBrute: {
      static const WrenchPoints kNoPoints(0, 6);
      result = bruteForceQuality(gws, metrics.qows ? ows->points() : kNoPoints, metrics, brute);
      if (metrics.qtws && result.force_closure) {
        const GraspQuality t = bruteForceQuality(gws, tws, MetricSelection::only(Metric::kQows), brute);
        if (t.status != QualityStatus::kOk) {
          result = t;
        } else {
          result.qtws = t.qows;
        }
      }
      break;
    }
    case Method::kPqh:
      result = partialHullQ1(gws, partial);
      break;
    case Method::kSupport: {
      std::optional<IndexedPointSupport> ows_support;
      if (metrics.qows) ows_support.emplace(ows->supportIndex());
      result = supportMethodQuality(gws, ows_support ? &*ows_support : nullptr, metrics, partial);
      if (metrics.qtws && result.force_closure) {
        const PointSetSupport tws_support(tws);
        const GraspQuality t = supportQuality(gws, tws_support, Metric::kQtws, partial);
        if (isWorkLimit(t.status)) {
          result.status = t.status;
          result.message = "Q_TWS: " + t.message;
        }
        result.qtws = t.qtws;
        result.facets_built += t.facets_built;
      }
      break;
    }
    case Method::kPaper: {
      if (options.ows_vertices == OwsVertices::kAll) {
        result = paperQows(gws, ows->points(), partial);
        break;
      }
      const OwsHullVertices& vertices = ows->hullVertices(options.memory_budget_bytes);
      if (!vertices.ok()) {
        result.status = QualityStatus::kNumericalFailure;
        result.message = "CH(OWS) by qhull failed: " + vertices.message;
        break;
      }
      result = paperQows(gws, vertices.points, partial);
      break;
    }
    case Method::kEllipsoidQhull:
    case Method::kEllipsoidPartial: {
      const OriginEllipsoid& ellipsoid = ows->enclosingEllipsoid();
      if (!ellipsoid.valid()) return degenerate(method, "no enclosing ellipsoid of the OWS: " + ellipsoid.message);
      if (engine == Method::kEllipsoidQhull) {
        result = ellipsoidQualityFullHull(gws, ellipsoid, brute);
      } else {
        result = supportQuality(gws, EllipsoidSupport(ellipsoid.shape), Metric::kQellipsoid, partial);
      }
      break;
    }
  }
  if (metrics.resistance && result.force_closure && result.status == QualityStatus::kOk &&
      options.gws == GwsNorm::kL1) {
    // A ray from the origin along -w to the GWS boundary: Q_K of the one-point set K = {-w}.
    WrenchPoints opposed(1, 6);
    opposed.row(0) = -options.resistance_wrench->transpose();
    opposed.rightCols<3>() /= torque_scale;
    if (method == Method::kBrute) {
      result.resistance = bruteForceQuality(gws, opposed, MetricSelection::only(Metric::kQows), options.brute).qows;
    } else {
      const PointSetSupport support(opposed);
      const GraspQuality r = supportQuality(gws, support, Metric::kQtws, partial);
      result.resistance = r.qtws;
      result.facets_built += r.facets_built;
    }
  }
  if (metrics.volume) {
    const GwsVolume v = options.gws == GwsNorm::kLinf
                            ? gwsVolume(linfGwsPoints(gws, contactGroupSizes(contacts, model)), options.brute.hull)
                            : gwsVolume(gws, options.brute.hull);
    if (v.status == ConvexHullStatus::kQhullError) {
      result.status = QualityStatus::kNumericalFailure;
      result.message = "GWS volume by qhull failed: " + v.message;
    }
    result.volume = v.volume;
  }
  if (metrics.msv || metrics.isotropy) {
    const GraspMatrixSingularValues s = graspMatrixSingularValues(gws);
    result.msv = s.smallest;
    result.isotropy = s.largest > 0.0 ? s.smallest / s.largest : 0.0;
  }
  result.method = method;
  if (!metrics.q1) result.q1 = 0.0;
  if (isWorkLimit(result.status)) {
    result.force_closure = false;
    result.q1 = result.qows = result.qellipsoid = result.qtws = 0.0;
    result.message +=
        howToRaise(result.status == QualityStatus::kTimeLimit ? Limit::kTime : Limit::kFacets, options);
  }
  if (engine != method) {
    result.message = "the GWS has " + std::to_string(points) + " points, more than the partial hull's " +
                     std::to_string(PartialHull::kMaxPoints) + ": computed by qhull's full hull (method " +
                     std::string(toString(engine)) + ")" + (result.message.empty() ? "" : "; " + result.message);
  }
  return result;
}

}  // namespace graspq
