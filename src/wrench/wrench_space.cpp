#include "graspq/wrench/wrench_space.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace graspq {

void validateContact(const Contact& contact, const std::string& what) {
  if (!contact.position.allFinite()) throw InputError(what + ": contact position is not finite");
  if (!contact.normal.allFinite()) throw InputError(what + ": contact normal is not finite");
  if (contact.normal.norm() < 1e-12) throw InputError(what + ": contact normal has zero length");
}

WrenchPoints graspWrenchPoints(std::span<const Contact> contacts, const Eigen::Vector3d& center,
                               const FrictionModel& model, double torque_scale) {
  const int d = model.cone_edges;
  WrenchPoints points(static_cast<Eigen::Index>(contacts.size()) * d, 6);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Points3 edges = frictionConeEdges(contacts[i].normal.normalized(), model);
    for (int j = 0; j < d; ++j) {
      points.row(static_cast<Eigen::Index>(i) * d + j) =
          wrenchOf(edges.row(j).transpose(), contacts[i].position, center, torque_scale).transpose();
    }
  }
  return points;
}

WrenchPoints objectWrenchPoints(const TriangleMesh& mesh, const MeshProperties& properties,
                                const FrictionModel& model, double torque_scale) {
  const int d = model.cone_edges;
  const std::size_t count = properties.normal_vertices.size();
  WrenchPoints points(static_cast<Eigen::Index>(count) * d, 6);
  // Vertices are independent: built in parallel (the result does not depend on the thread count).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1024), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t k = range.begin(); k < range.end(); ++k) {
      const int v = properties.normal_vertices[k];
      // A disturbance pushes on the surface: the cone around -n_a, i.e. the contact cone of a
      // contact whose outward normal is n_a.
      const Points3 edges = frictionConeEdges(properties.vertex_normals.row(v).transpose(), model);
      const Eigen::Vector3d point = mesh.vertices.row(v).transpose();
      for (int j = 0; j < d; ++j) {
        points.row(static_cast<Eigen::Index>(k) * d + j) =
            wrenchOf(edges.row(j).transpose(), point, properties.center_of_mass, torque_scale).transpose();
      }
    }
  });
  return points;
}

Points3 objectWrenchArms(const TriangleMesh& mesh, const MeshProperties& properties, double torque_scale) {
  Points3 arms(static_cast<Eigen::Index>(properties.normal_vertices.size()), 3);
  Eigen::Index row = 0;
  for (int v : properties.normal_vertices) {
    // The same expression as wrenchOf, so that arm x f reproduces the torque to the last bits.
    arms.row(row++) = (mesh.vertices.row(v).transpose() - properties.center_of_mass) / torque_scale;
  }
  return arms;
}

}  // namespace graspq
