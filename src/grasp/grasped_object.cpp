#include "graspq/grasp/grasped_object.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace graspq {

std::span<const std::string_view> availableMethods() {
  static constexpr std::array<std::string_view, 1> kMethods{"brute"};
  return kMethods;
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
  if (!options.metrics.q1 && !options.metrics.qows) throw InputError("no metric selected");
}

GraspedObject::GraspedObject(TriangleMesh mesh) : mesh_(std::move(mesh)), properties_(computeMeshProperties(mesh_)) {}

const ObjectWrenchSpace& GraspedObject::objectWrenchSpace(const FrictionModel& model, double torque_scale) const {
  const OwsKey key{model.friction, model.cone_edges, static_cast<int>(model.convention), torque_scale};
  std::lock_guard lock(ows_mutex_);
  auto& slot = ows_[key];
  if (!slot) {
    slot = std::make_unique<ObjectWrenchSpace>(graspq::objectWrenchPoints(mesh_, properties_, model, torque_scale));
  }
  return *slot;
}

GraspQuality GraspedObject::evaluate(std::span<const Contact> contacts, const FrictionModel& model,
                                     const EvaluationOptions& options) const {
  validateFrictionModel(model);
  if (contacts.empty()) throw InputError("a grasp needs at least 1 contact");
  for (std::size_t i = 0; i < contacts.size(); ++i) validateContact(contacts[i], "contact " + std::to_string(i));
  const double torque_scale = options.torque_scale.value_or(properties_.rho);
  const WrenchPoints gws = graspWrenchPoints(contacts, properties_.center_of_mass, model, torque_scale);
  static const WrenchPoints kNoPoints(0, 6);
  const WrenchPoints& ows = options.metrics.qows ? objectWrenchPoints(model, torque_scale) : kNoPoints;
  return bruteForceQuality(gws, ows, options.metrics, options.brute);
}

}  // namespace graspq
