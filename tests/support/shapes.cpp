#include "support/shapes.h"

#include <array>
#include <fstream>
#include <iomanip>
#include <map>
#include <utility>

#include "graspq/mesh/mass_properties.h"
#include "graspq/mesh/surface_sampling.h"
#include "graspq/metrics/disturbance_surface.h"

namespace graspq::testing {

TriangleMesh icosphere(int subdivisions, double radius) {
  // The library's icosphere (the disturbance surface's directions), scaled.
  const IcosphereDirections sphere = icosphereDirections(subdivisions);
  TriangleMesh mesh;
  mesh.vertices = radius * sphere.directions;
  mesh.triangles = sphere.triangles;
  return mesh;
}

TriangleMesh ellipsoid(int subdivisions, double a, double b, double c) {
  TriangleMesh mesh = icosphere(subdivisions, 1.0);
  mesh.vertices.col(0) *= a;
  mesh.vertices.col(1) *= b;
  mesh.vertices.col(2) *= c;
  return mesh;
}

TriangleMesh box(double a, double b, double c, int n, std::mt19937_64* diagonals) {
  std::bernoulli_distribution other(0.5);
  MeshBuilder builder;
  const Eigen::Vector3d half(a, b, c);
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      auto corner = [&](int i, int j) {
        Eigen::Vector3d p;
        p[axis] = side * half[axis];
        p[u] = half[u] * (-1.0 + 2.0 * i / n);
        p[w] = half[w] * (-1.0 + 2.0 * j / n);
        return builder.addVertex(p.x(), p.y(), p.z());
      };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const int p00 = corner(i, j), p10 = corner(i + 1, j), p11 = corner(i + 1, j + 1), p01 = corner(i, j + 1);
          using Triangle = std::array<int, 3>;
          std::array<Triangle, 2> pair = diagonals != nullptr && other(*diagonals)
                                             ? std::array<Triangle, 2>{{{p00, p10, p01}, {p10, p11, p01}}}
                                             : std::array<Triangle, 2>{{{p00, p10, p11}, {p00, p11, p01}}};
          for (Triangle& t : pair) {
            // u x w = axis direction: counter-clockwise seen from outside when side = +1.
            if (side < 0) std::swap(t[1], t[2]);
            builder.addPolygon(t);
          }
        }
      }
    }
  }
  return builder.build();
}

TriangleMesh openBox() {
  const TriangleMesh closed = box(1, 1, 1, 2);
  std::vector<int> keep;
  for (Eigen::Index t = 0; t < closed.triangles.rows(); ++t) {
    bool top = true;
    for (int k = 0; k < 3; ++k) top = top && closed.vertices(closed.triangles(t, k), 2) == 1.0;
    if (!top) keep.push_back(static_cast<int>(t));
  }
  TriangleMesh open = closed;
  open.triangles = closed.triangles(keep, Eigen::all);
  return open;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  TriangleMesh out = mesh;
  out.vertices = (mesh.vertices * rotation.transpose()).rowwise() + translation.transpose();
  return out;
}

Eigen::Matrix3d randomRotation(std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(random), normal(random), normal(random), normal(random));
  return q.normalized().toRotationMatrix();
}

Wrench randomDirection(std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  Wrench n;
  for (int k = 0; k < 6; ++k) n[k] = normal(random);
  return n.normalized();
}

std::vector<Contact> randomContacts(const TriangleMesh& mesh, int n, std::mt19937_64& random) {
  const MeshProperties properties = computeMeshProperties(mesh);
  const SurfaceSampler sampler(mesh, properties);
  std::vector<Contact> contacts;
  for (int i = 0; i < n; ++i) {
    const SurfacePoint p = sampler.sample(random);
    contacts.push_back({p.position, p.normal});
  }
  return contacts;
}

void writeOff(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path);
  out << "OFF\n" << mesh.vertices.rows() << " " << mesh.triangles.rows() << " 0\n" << std::setprecision(17);
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    out << mesh.vertices(v, 0) << " " << mesh.vertices(v, 1) << " " << mesh.vertices(v, 2) << "\n";
  }
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    out << "3 " << mesh.triangles(t, 0) << " " << mesh.triangles(t, 1) << " " << mesh.triangles(t, 2) << "\n";
  }
}

}  // namespace graspq::testing
