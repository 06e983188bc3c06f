/// @file
/// @brief Linearized Coulomb friction cones (docs/design.md section 1, "Friction cone").
#pragma once

#include <Eigen/Dense>
#include <span>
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

/// The friction model of a contact: Coulomb coefficient and cone discretisation.
struct FrictionModel {
  double friction = 0.5;  ///< mu > 0, dimensionless
  int cone_edges = 8;     ///< d >= 3
  ConeConvention convention = ConeConvention::kUnitEdges;
};

/// The bounds every front end applies (command line, grasp lines, Python; docs/inputs.md).
inline constexpr double kMaxFriction = 1e6;
inline constexpr int kMinConeEdges = 3;
inline constexpr int kMaxConeEdges = 4096;

/// @throws InputError unless mu is in (0, kMaxFriction] and d in [kMinConeEdges, kMaxConeEdges].
void validateFrictionModel(const FrictionModel& model);

/// The tangent basis (t1, t2) of docs/design.md for a unit cone axis u: k is the index of the
/// smallest |u_k| (first on ties), e its unit axis, t1 = normalize(e - (e.u) u), t2 = u x t1.
void tangentBasis(const Eigen::Vector3d& axis, Eigen::Vector3d& t1, Eigen::Vector3d& t2);

/// The d edge forces of the cone at a contact with outward unit normal `outward_normal`; the cone
/// axis is u = -n (forces push into the object), th_j = 2 pi j / d, j = 0..d-1. Rows are edges.
/// The normal must have unit length (callers normalize; this is not re-checked).
Points3 frictionConeEdges(const Eigen::Vector3d& outward_normal, const FrictionModel& model);

}  // namespace graspq
