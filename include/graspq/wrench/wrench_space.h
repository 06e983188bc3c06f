/// @file
/// @brief Contacts and the point sets of the grasp wrench space (GWS) and object wrench space
/// (OWS), DESIGN.md section 1, "Wrenches".
#pragma once

#include <span>
#include <vector>

#include "graspq/mesh/mass_properties.h"
#include "graspq/types.h"
#include "graspq/wrench/friction_cone.h"

namespace graspq {

/// A point contact with friction.
struct Contact {
  Eigen::Vector3d position;  ///< on the object surface, object frame
  Eigen::Vector3d normal;    ///< outward unit surface normal
};

/// @throws InputError if a coordinate is not finite or a normal has (near) zero length
/// (|n| < 1e-12); `what` prefixes the message (for example a grasp id).
void validateContact(const Contact& contact, const std::string& what);

/// The wrench w = [f ; (p - c) x f / torque_scale] of the force f applied at p.
inline Wrench wrenchOf(const Eigen::Vector3d& force, const Eigen::Vector3d& point,
                       const Eigen::Vector3d& center, double torque_scale) {
  Wrench w;
  w.head<3>() = force;
  w.tail<3>() = (point - center).cross(force) / torque_scale;
  return w;
}

/// The GWS points of a grasp: the d edge wrenches of each of the n contacts (n*d rows, contact
/// by contact, edge j of contact i in row i*d + j). Normals are normalized here.
/// Torques are divided by `torque_scale` (rho for Q1; any value for Q_OWS, which is invariant).
WrenchPoints graspWrenchPoints(std::span<const Contact> contacts, const Eigen::Vector3d& center,
                               const FrictionModel& model, double torque_scale);

/// The OWS points of an object: at every mesh vertex a with a usable vertex normal n_a, the d
/// edge wrenches of the cone around -n_a (m*d rows, vertex by vertex). Built once per object and
/// friction model, reused by every grasp.
WrenchPoints objectWrenchPoints(const TriangleMesh& mesh, const MeshProperties& properties,
                                const FrictionModel& model, double torque_scale);

/// The arms of those OWS points, one row per vertex of objectWrenchPoints (same order):
/// (vertex - centre of mass) / torque_scale, so that each OWS point is (f, arm x f).
Points3 objectWrenchArms(const TriangleMesh& mesh, const MeshProperties& properties, double torque_scale);

}  // namespace graspq
