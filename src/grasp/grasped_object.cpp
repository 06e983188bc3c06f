#include "graspq/grasp/grasped_object.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "graspq/metrics/ows_support.h"
#include "graspq/metrics/paper_method.h"
#include "graspq/metrics/support_method.h"

namespace graspq {

std::span<const std::string_view> availableMethods() {
  static constexpr std::array<std::string_view, 6> kMethods{"support", "pqh", "paper", "brute", "ellipsoid-qhull",
                                                            "ellipsoid-partial"};
  return kMethods;
}

MetricSelection methodMetrics(std::string_view method) {
  if (method == "brute" || method == "support") return {.q1 = true, .qows = true, .qellipsoid = false, .qtws = true};
  if (method == "pqh") return {.q1 = true, .qows = false, .qellipsoid = false, .qtws = false};
  if (method == "paper") return {.q1 = false, .qows = true, .qellipsoid = false, .qtws = false};
  if (method == "ellipsoid-qhull") return {.q1 = true, .qows = false, .qellipsoid = true, .qtws = false};
  if (method == "ellipsoid-partial") return {.q1 = false, .qows = false, .qellipsoid = true, .qtws = false};
  return {false, false, false, false};
}

void validateEvaluationOptions(const EvaluationOptions& options) {
  validateFrictionModel(options.friction);
  const auto methods = availableMethods();
  if (std::find(methods.begin(), methods.end(), options.method) == methods.end()) {
    std::string known;
    for (std::string_view m : methods) known += (known.empty() ? "" : ", ") + std::string(m);
    throw InputError("unknown method '" + options.method + "' (available: " + known + ")");
  }
  if (options.torque_scale && !(std::isfinite(*options.torque_scale) && *options.torque_scale > 0.0)) {
    throw InputError("torque scale must be finite and > 0");
  }
  const MetricSelection& m = options.metrics;
  if (!m.q1 && !m.qows && !m.qellipsoid && !m.qtws) throw InputError("no metric selected");
  const MetricSelection can = methodMetrics(options.method);
  const std::pair<bool, bool> asked[] = {{m.q1, can.q1}, {m.qows, can.qows}, {m.qellipsoid, can.qellipsoid}, {m.qtws, can.qtws}};
  const char* names[] = {"q1", "qows", "qellipsoid", "qtws"};
  for (int i = 0; i < 4; ++i) {
    if (asked[i].first && !asked[i].second) {
      std::string list;
      for (int k = 0; k < 4; ++k) {
        if (asked[k].second) list += (list.empty() ? "" : ", ") + std::string(names[k]);
      }
      throw InputError("method '" + options.method + "' does not compute " + names[i] + " (it computes " + list + ")");
    }
  }
  if (m.qtws && !options.task_wrenches) throw InputError("metric qtws needs a task wrench space (--tws FILE)");
  if (options.task_wrenches && options.task_wrenches->rows() == 0) throw InputError("the task wrench space is empty");
}

GraspedObject::GraspedObject(TriangleMesh mesh) {
  OrientedMesh oriented = orientMesh(mesh);
  mesh_ = std::move(oriented.mesh);
  orientation_ = std::move(oriented.report);
  properties_ = computeMeshProperties(mesh_);
}

const ObjectWrenchSpace& GraspedObject::objectWrenchSpace(const FrictionModel& model, double torque_scale) const {
  const OwsKey key{model.friction, model.cone_edges, static_cast<int>(model.convention), torque_scale};
  std::lock_guard lock(ows_mutex_);
  auto& slot = ows_[key];
  if (!slot) {
    WrenchPoints points = graspq::objectWrenchPoints(mesh_, properties_, model, torque_scale);
    if (model.convention == ConeConvention::kUnitEdges) {
      // Unit forces: the surface index's cone bounds apply (SurfaceSupportIndex).
      slot = std::make_unique<ObjectWrenchSpace>(std::move(points), model.cone_edges,
                                                 graspq::objectWrenchArms(mesh_, properties_, torque_scale));
    } else {
      // Edges longer than 1 (unit normal component): the generic 6-D index, exact but slower.
      slot = std::make_unique<ObjectWrenchSpace>(std::move(points));
    }
  }
  return *slot;
}

const SurfaceLocator& GraspedObject::surfaceLocator() const {
  std::call_once(locator_once_, [this] { locator_ = std::make_unique<const SurfaceLocator>(mesh_, properties_); });
  return *locator_;
}

GraspQuality GraspedObject::evaluate(std::span<const Contact> contacts, const FrictionModel& model,
                                     const EvaluationOptions& options) const {
  validateEvaluationOptions(options);  // a metric the method cannot compute, qtws without a TWS, ...
  validateFrictionModel(model);
  if (contacts.empty()) throw InputError("a grasp needs at least 1 contact");
  for (std::size_t i = 0; i < contacts.size(); ++i) validateContact(contacts[i], "contact " + std::to_string(i));
  const double torque_scale = options.torque_scale.value_or(properties_.rho);
  const WrenchPoints gws = graspWrenchPoints(contacts, properties_.center_of_mass, model, torque_scale);
  const MetricSelection& metrics = options.metrics;
  const bool needs_ows = metrics.qows || metrics.qellipsoid;
  const ObjectWrenchSpace* ows = needs_ows ? &objectWrenchSpace(model, torque_scale) : nullptr;
  if (ows != nullptr && ows->empty()) {
    GraspQuality result;
    result.method = options.method;
    result.status = QualityStatus::kDegenerateInput;
    result.message = "the object wrench space is empty (no vertex has a usable normal)";
    return result;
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
  const std::string& method = options.method;

  GraspQuality result;
  if (method == "brute") {
    static const WrenchPoints kNoPoints(0, 6);
    result = bruteForceQuality(gws, metrics.qows ? ows->points() : kNoPoints, metrics, options.brute);
    if (metrics.qtws && result.force_closure) {
      const GraspQuality t = bruteForceQuality(gws, tws, {.q1 = false, .qows = true}, options.brute);
      result.qtws = t.qows;
    }
  } else if (method == "pqh") {
    result = partialHullQ1(gws, partial);
  } else if (method == "support") {
    std::optional<IndexedPointSupport> ows_support;
    if (metrics.qows) ows_support.emplace(ows->supportIndex());
    result = supportMethodQuality(gws, ows_support ? &*ows_support : nullptr, metrics, partial);
    if (metrics.qtws && result.force_closure) {
      const PointSetSupport tws_support(tws);
      const GraspQuality t = supportQuality(gws, tws_support, partial);
      result.qtws = t.qows;
      result.facets_built += t.facets_built;
    }
  } else if (method == "paper") {
    const WrenchPoints& vertices =
        options.ows_vertices == OwsVertices::kHull ? ows->hullVertexPoints(options.memory_budget_bytes) : ows->points();
    result = paperQows(gws, vertices, partial);
  } else if (method == "ellipsoid-qhull" || method == "ellipsoid-partial") {
    const OriginEllipsoid& ellipsoid = ows->enclosingEllipsoid();
    if (!ellipsoid.valid()) {
      result.method = method;
      result.status = QualityStatus::kDegenerateInput;
      result.message = "no enclosing ellipsoid of the OWS: " + ellipsoid.message;
      return result;
    }
    if (method == "ellipsoid-qhull") {
      const EllipsoidQuality e = ellipsoidQualityFullHull(gws, ellipsoid, options.brute);
      result = e.quality;
      result.qellipsoid = e.qellipsoid;
    } else {
      const EllipsoidSupport support(ellipsoid.shape);
      result = supportQuality(gws, support, partial);
      result.qellipsoid = result.qows;
      result.qows = 0.0;
    }
  }
  result.method = method;
  if (!metrics.q1) result.q1 = 0.0;
  return result;
}

}  // namespace graspq
