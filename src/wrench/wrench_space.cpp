#include "graspq/wrench/wrench_space.h"

#include <array>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_set>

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

namespace {
constexpr std::array<NamedValue<OwsModel>, 2> kOwsModelNames{{
    {OwsModel::kVertex, "vertex"},
    {OwsModel::kFace, "face"},
}};
}  // namespace

std::span<const NamedValue<OwsModel>> owsModelNames() { return kOwsModelNames; }
std::string_view toString(OwsModel model) { return nameOf(owsModelNames(), model); }
OwsModel parseOwsModel(std::string_view name) { return parseName(owsModelNames(), name, "OWS model"); }

namespace {

// A face-model group: a corner and its triangle's normal rounded to multiples of 2^-40.
struct GroupKey {
  int vertex;
  std::int64_t normal[3];
  bool operator==(const GroupKey& other) const {
    return vertex == other.vertex && normal[0] == other.normal[0] && normal[1] == other.normal[1] &&
           normal[2] == other.normal[2];
  }
};

struct GroupKeyHash {
  std::size_t operator()(const GroupKey& key) const noexcept {
    std::uint64_t h = static_cast<std::uint64_t>(key.vertex) * 0x9e3779b97f4a7c15ULL;
    for (std::int64_t q : key.normal) h = (h ^ static_cast<std::uint64_t>(q)) * 0x100000001b3ULL + (h >> 29);
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

OwsSamples objectWrenchSamples(const TriangleMesh& mesh, const MeshProperties& properties, OwsModel ows_model) {
  OwsSamples samples;
  if (ows_model == OwsModel::kVertex) {
    samples.vertices = properties.normal_vertices;
    samples.normals = properties.vertex_normals(properties.normal_vertices, Eigen::all);
    return samples;
  }
  const Triangles& triangles = properties.oriented_triangles;
  std::vector<Eigen::Vector3d> normals;
  normals.reserve(static_cast<std::size_t>(3 * triangles.rows()));
  samples.vertices.reserve(normals.capacity());
  std::unordered_set<GroupKey, GroupKeyHash> seen;
  seen.reserve(normals.capacity());
  constexpr double kGrid = 1099511627776.0;  // 2^40
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(triangles(t, 0)), b = mesh.vertices.row(triangles(t, 1)),
                          c = mesh.vertices.row(triangles(t, 2));
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() == 0.0) continue;  // zero area (the MeshProperties rule): no normal
    const Eigen::Vector3d n = cross.normalized();
    for (int k = 0; k < 3; ++k) {
      const int v = triangles(t, k);
      const GroupKey key{v, {std::llround(n.x() * kGrid), std::llround(n.y() * kGrid), std::llround(n.z() * kGrid)}};
      if (!seen.insert(key).second) continue;
      samples.vertices.push_back(v);
      normals.push_back(n);
    }
  }
  samples.normals.resize(static_cast<Eigen::Index>(normals.size()), 3);
  for (std::size_t k = 0; k < normals.size(); ++k) samples.normals.row(static_cast<Eigen::Index>(k)) = normals[k].transpose();
  return samples;
}

WrenchPoints objectWrenchPoints(const TriangleMesh& mesh, const MeshProperties& properties,
                                const FrictionModel& model, double torque_scale, OwsModel ows_model) {
  const OwsSamples samples = objectWrenchSamples(mesh, properties, ows_model);
  const int d = model.cone_edges;
  const std::size_t count = samples.vertices.size();
  WrenchPoints points(static_cast<Eigen::Index>(count) * d, 6);
  // Samples are independent: built in parallel (the result does not depend on the thread count).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1024), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t k = range.begin(); k < range.end(); ++k) {
      // A disturbance pushes on the surface: the cone around -n, i.e. the contact cone of a
      // contact whose outward normal is n.
      const Points3 edges = frictionConeEdges(samples.normals.row(static_cast<Eigen::Index>(k)).transpose(), model);
      const Eigen::Vector3d point = mesh.vertices.row(samples.vertices[k]).transpose();
      for (int j = 0; j < d; ++j) {
        points.row(static_cast<Eigen::Index>(k) * d + j) =
            wrenchOf(edges.row(j).transpose(), point, properties.center_of_mass, torque_scale).transpose();
      }
    }
  });
  return points;
}

Points3 objectWrenchArms(const TriangleMesh& mesh, const MeshProperties& properties, double torque_scale,
                         OwsModel ows_model) {
  const OwsSamples samples = objectWrenchSamples(mesh, properties, ows_model);
  Points3 arms(static_cast<Eigen::Index>(samples.vertices.size()), 3);
  Eigen::Index row = 0;
  for (int v : samples.vertices) {
    // The same expression as wrenchOf, so that arm x f reproduces the torque to the last bits.
    arms.row(row++) = (mesh.vertices.row(v).transpose() - properties.center_of_mass) / torque_scale;
  }
  return arms;
}

}  // namespace graspq
