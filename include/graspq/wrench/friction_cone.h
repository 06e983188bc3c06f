/// @file
/// @brief Linearized Coulomb friction cones (docs/design.md section 1, "Friction cone").
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "graspq/names.h"
#include "graspq/types.h"

namespace graspq {

/// How cone edge vectors are scaled.
enum class ConeConvention {
  /// f_j = normalize(u + mu (cos th_j t1 + sin th_j t2)): unit forces, as in Liu and Carpin's OWS paper (CASE 2015).
  /// graspq's default and the convention of every reference value.
  kUnitEdges,
  /// f_j = u + mu (cos th_j t1 + sin th_j t2): unit normal component, as GraspIt! and Dex-Net.
  kUnitNormalComponent,
};

/// "unit-edges", "unit-normal".
std::span<const NamedValue<ConeConvention>> coneConventionNames();
std::string_view toString(ConeConvention convention);
/// @throws InputError naming the known conventions.
ConeConvention parseConeConvention(std::string_view name);

/// What a contact transmits (docs/design.md section 1, "Contact models").
enum class ContactModel {
  /// Point contact with Coulomb friction: the d edges of the linearised cone (d GWS points).
  kHard,
  /// Soft finger: the hard contact plus a torsional moment tau about the contact normal with
  /// |tau| <= gamma f_n (gamma = FrictionModel::torsional_friction, a length): each cone edge
  /// f_j gives the two GWS points [f_j ; (p - c) x f_j +- gamma (f_j . u) u] (2 d points).
  kSoft,
  /// Frictionless point contact: the unit normal force u = -n only (1 GWS point); mu is unused
  /// by it and may be 0.
  kFrictionless,
};

/// The bounds every front end applies (command line, grasp lines, Python; docs/inputs.md).
inline constexpr double kMaxFriction = 1e6;
inline constexpr int kMinConeEdges = 3;
inline constexpr int kMaxConeEdges = 4096;

/// "hard", "soft", "frictionless".
std::span<const NamedValue<ContactModel>> contactModelNames();
std::string_view toString(ContactModel model);
/// @throws InputError naming the known contact models.
ContactModel parseContactModel(std::string_view name);

/// The friction model of a contact: Coulomb coefficient, cone discretisation and the contact
/// model of the grasp's contacts (each contact may override it: Contact::model).
struct FrictionModel {
  double friction = 0.5;  ///< mu > 0, dimensionless (>= 0 for frictionless contacts)
  int cone_edges = 8;     ///< d >= 3
  ConeConvention convention = ConeConvention::kUnitEdges;
  /// The contact model of every contact that does not set its own. Only the grasp wrench space
  /// depends on it: the object wrench space (disturbances) is built from mu, d and the convention.
  ContactModel contact = ContactModel::kHard;
  /// gamma >= 0 of soft contacts, a length in the mesh's unit: |tau_n| <= gamma f_n. Its torque
  /// is divided by the torque scale like every other torque. Not set: the object's default,
  /// kDefaultTorsionalFrictionOfRho times its rho (torsionalFriction()), which GraspedObject
  /// resolves before it builds a grasp wrench space; the default is thus independent of the mesh's
  /// unit, as every other default is.
  std::optional<double> torsional_friction = std::nullopt;
  /// gamma / rho when torsional_friction is not set.
  static constexpr double kDefaultTorsionalFrictionOfRho = 0.01;
};

/// gamma of `model` for an object of radius `rho`: its own, or kDefaultTorsionalFrictionOfRho rho.
inline double torsionalFriction(const FrictionModel& model, double rho) {
  return model.torsional_friction.value_or(FrictionModel::kDefaultTorsionalFrictionOfRho * rho);
}

/// `model` with its torsional friction set (torsionalFriction(model, rho)).
inline FrictionModel withTorsionalFriction(FrictionModel model, double rho) {
  model.torsional_friction = torsionalFriction(model, rho);
  return model;
}

/// @throws InputError unless d is in [kMinConeEdges, kMaxConeEdges], gamma is finite and >= 0,
/// and mu is in (0, kMaxFriction] (or [0, kMaxFriction] when `contact` is frictionless: mu is
/// then unused by the grasp's contacts).
void validateFrictionModel(const FrictionModel& model);

/// @throws InputError unless mu > 0 when `contact` (a contact's own model) uses friction: a
/// hard or soft contact with mu = 0 (allowed for a frictionless grasp) names `what`.
void validateContactFriction(const FrictionModel& model, ContactModel contact, const std::string& what);

/// The tangent basis (t1, t2) of docs/design.md for a unit cone axis u: k is the index of the
/// smallest |u_k| (first on ties), e its unit axis, t1 = normalize(e - (e.u) u), t2 = u x t1.
void tangentBasis(const Eigen::Vector3d& axis, Eigen::Vector3d& t1, Eigen::Vector3d& t2);

/// The d edge forces of the cone at a contact with outward unit normal `outward_normal`; the cone
/// axis is u = -n (forces push into the object), th_j = 2 pi j / d, j = 0..d-1. Rows are edges.
/// The normal must have unit length (callers normalize; this is not re-checked).
Points3 frictionConeEdges(const Eigen::Vector3d& outward_normal, const FrictionModel& model);

}  // namespace graspq
