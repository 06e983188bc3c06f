/// @file
/// @brief Contacts and the point sets of the grasp wrench space (GWS) and object wrench space
/// (OWS), docs/design.md section 1, "Wrenches".
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "graspq/mesh/mass_properties.h"
#include "graspq/types.h"
#include "graspq/wrench/friction_cone.h"
#include "graspq/wrench/ows_model.h"

namespace graspq {

/// A contact on the object surface.
struct Contact {
  Eigen::Vector3d position;  ///< on the object surface, object frame
  Eigen::Vector3d normal;    ///< outward unit surface normal
  /// Its own contact model; unset: the grasp's (FrictionModel::contact).
  std::optional<ContactModel> model = std::nullopt;
};

/// The contact model of `contact` under the grasp's friction model.
inline ContactModel contactModelOf(const Contact& contact, const FrictionModel& model) {
  return contact.model.value_or(model.contact);
}

/// How many GWS points a contact of `contact_model` makes: d (hard), 2 d (soft), 1 (frictionless).
int contactWrenchCount(ContactModel contact_model, int cone_edges);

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

/// The GWS points of a grasp, contact by contact, contactWrenchCount() rows each
/// (docs/design.md section 1, "Contact models"): for a hard contact the d edge wrenches (edge j
/// of the contact's first row + j); for a soft one, edge j gives rows 2j and 2j+1, the wrench of
/// f_j with the torsional moment +gamma (f_j . u) u and -gamma (f_j . u) u added to its torque;
/// for a frictionless one the single wrench of the unit normal force u = -n. With every contact
/// hard: n*d rows, edge j of contact i in row i*d + j. Normals are normalized here.
/// Torques are divided by `torque_scale` (rho for Q1; any value for Q_OWS, which is invariant).
/// @throws InputError for a hard or soft contact when mu = 0 (validateContactFriction), and for
/// a soft one when `model` has no torsional friction (withTorsionalFriction() sets the default).
WrenchPoints graspWrenchPoints(std::span<const Contact> contacts, const Eigen::Vector3d& center,
                               const FrictionModel& model, double torque_scale);

/// Where the OWS points of an object sit and which outward unit normal their cones take: one
/// sample per group of d OWS points (objectWrenchPoints), in the same order.
/// - kVertex: every vertex v of properties.normal_vertices with its vertex normal n_v.
/// - kFace: for each triangle of properties.oriented_triangles with (b-a) x (c-a) != 0, in order,
///   its corners a, b, c with the unit normal normalize((b-a) x (c-a)). A (corner, normal) group
///   already present (a coplanar neighbour at the same corner: normals whose coordinates round to
///   the same multiple of 2^-40, about 1e-12) is left out: it would repeat the same d wrenches up
///   to rounding, and a point already in the set cannot change its hull. A sliver whose corners
///   are collinear in exact arithmetic but whose rounded cross product is not zero is kept, with
///   the normal rounding gives it (the vertex model weighs it by its ~0 area instead).
struct OwsSamples {
  std::vector<int> vertices;  ///< the mesh vertex of each sample
  Points3 normals;            ///< its outward unit normal, one row per sample
};
OwsSamples objectWrenchSamples(const TriangleMesh& mesh, const MeshProperties& properties, OwsModel ows_model);

/// The OWS points of an object: at every sample (p, n) of objectWrenchSamples, the d edge wrenches
/// of the cone around -n (the contact cone of a contact at p with outward normal n), torques
/// about the centre of mass divided by `torque_scale`; d consecutive rows per sample, edge j of
/// sample k in row k*d + j. kVertex (the default) is docs/design.md's OWS: m*d points for m vertices.
/// Built once per object and friction model, reused by every grasp.
WrenchPoints objectWrenchPoints(const TriangleMesh& mesh, const MeshProperties& properties,
                                const FrictionModel& model, double torque_scale,
                                OwsModel ows_model = OwsModel::kVertex);

/// The arms of those OWS points, one row per sample of objectWrenchSamples (same order):
/// (position - centre of mass) / torque_scale, so that each OWS point is (f, arm x f). A vertex
/// is the position of several samples in the face model: its arm repeats, once per group.
Points3 objectWrenchArms(const TriangleMesh& mesh, const MeshProperties& properties, double torque_scale,
                         OwsModel ows_model = OwsModel::kVertex);

}  // namespace graspq
