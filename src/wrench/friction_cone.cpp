#include "graspq/wrench/friction_cone.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace graspq {

namespace {
constexpr std::array<NamedValue<ConeConvention>, 2> kConventionNames{{
    {ConeConvention::kUnitEdges, "unit-edges"},
    {ConeConvention::kUnitNormalComponent, "unit-normal"},
}};
constexpr std::array<NamedValue<ContactModel>, 3> kContactModelNames{{
    {ContactModel::kHard, "hard"},
    {ContactModel::kSoft, "soft"},
    {ContactModel::kFrictionless, "frictionless"},
}};
}  // namespace

std::span<const NamedValue<ContactModel>> contactModelNames() { return kContactModelNames; }
std::string_view toString(ContactModel model) { return nameOf(contactModelNames(), model); }
ContactModel parseContactModel(std::string_view name) { return parseName(contactModelNames(), name, "contact model"); }

std::span<const NamedValue<ConeConvention>> coneConventionNames() { return kConventionNames; }
std::string_view toString(ConeConvention convention) { return nameOf(coneConventionNames(), convention); }
ConeConvention parseConeConvention(std::string_view name) {
  return parseName(coneConventionNames(), name, "cone convention");
}

void validateFrictionModel(const FrictionModel& model) {
  // formatted only for a message: every evaluation validates its model
  const auto shown = [&model] {
    std::ostringstream os;
    os << model.friction;
    return os.str();
  };
  if (model.contact == ContactModel::kFrictionless) {
    if (!(model.friction >= 0.0 && model.friction <= kMaxFriction)) {
      throw InputError("friction coefficient must be finite and >= 0, at most 1e6, got " + shown());
    }
  } else if (!(model.friction > 0.0 && model.friction <= kMaxFriction)) {
    throw InputError("friction coefficient must be finite and > 0, at most 1e6, got " + shown() +
                     " (0 is valid with frictionless contacts only)");
  }
  if (const std::optional<double> gamma = model.torsional_friction; gamma && !(std::isfinite(*gamma) && *gamma >= 0.0)) {
    throw InputError("torsional friction must be finite and >= 0, got " + std::to_string(*gamma));
  }
  if (model.cone_edges < kMinConeEdges) {
    throw InputError("a friction cone needs at least 3 edges, got " + std::to_string(model.cone_edges));
  }
  if (model.cone_edges > kMaxConeEdges) {
    throw InputError("friction cone edges must be in [3, 4096], got " + std::to_string(model.cone_edges));
  }
}

void validateContactFriction(const FrictionModel& model, ContactModel contact, const std::string& what) {
  if (contact != ContactModel::kFrictionless && !(model.friction > 0.0)) {
    throw InputError(what + ": a " + std::string(toString(contact)) +
                     " contact needs a friction coefficient > 0 (friction 0 is valid for frictionless contacts only)");
  }
}

void tangentBasis(const Eigen::Vector3d& axis, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  int k = 0;  // index of the smallest |u_k|, first on ties
  for (int i = 1; i < 3; ++i) {
    if (std::abs(axis[i]) < std::abs(axis[k])) k = i;
  }
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
  t1 = (e - e.dot(axis) * axis).normalized();
  t2 = axis.cross(t1);
}

namespace {

// (cos theta_j, sin theta_j), theta_j = 2 pi j / d: the same for every contact of a grasp and
// every grasp of a run, so computed once a thread per d (the same expressions, the same bits).
const std::vector<std::array<double, 2>>& coneAngles(int d) {
  thread_local std::vector<std::array<double, 2>> angles;
  const auto count = static_cast<std::size_t>(std::max(d, 0));
  if (angles.size() != count) {
    angles.resize(count);
    for (int j = 0; j < d; ++j) {
      const double theta = 2.0 * std::numbers::pi * j / d;
      angles[static_cast<std::size_t>(j)] = {std::cos(theta), std::sin(theta)};
    }
  }
  return angles;
}

}  // namespace

Points3 frictionConeEdges(const Eigen::Vector3d& outward_normal, const FrictionModel& model) {
  const Eigen::Vector3d u = -outward_normal;
  Eigen::Vector3d t1, t2;
  tangentBasis(u, t1, t2);
  Points3 edges(model.cone_edges, 3);
  const std::vector<std::array<double, 2>>& angles = coneAngles(model.cone_edges);
  for (int j = 0; j < model.cone_edges; ++j) {
    const auto [cos_theta, sin_theta] = angles[static_cast<std::size_t>(j)];
    const Eigen::Vector3d f = u + model.friction * (cos_theta * t1 + sin_theta * t2);
    edges.row(j) = (model.convention == ConeConvention::kUnitEdges ? f.normalized() : f).transpose();
  }
  return edges;
}

}  // namespace graspq
