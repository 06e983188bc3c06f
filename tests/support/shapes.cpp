#include "support/shapes.h"

#include <fstream>
#include <iomanip>
#include <map>

#include "graspq/mesh/mass_properties.h"
#include "graspq/mesh/surface_sampling.h"

namespace graspq::testing {

TriangleMesh icosphere(int subdivisions, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      return midpoint[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& [a, b, c] : f) {
      const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    f.swap(next);
  }
  TriangleMesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) mesh.vertices.row(static_cast<Eigen::Index>(i)) = radius * v[i].transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) mesh.triangles.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return mesh;
}

TriangleMesh ellipsoid(int subdivisions, double a, double b, double c) {
  TriangleMesh mesh = icosphere(subdivisions, 1.0);
  mesh.vertices.col(0) *= a;
  mesh.vertices.col(1) *= b;
  mesh.vertices.col(2) *= c;
  return mesh;
}

TriangleMesh box(double a, double b, double c, int n) {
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
          // u x w = axis direction: counter-clockwise seen from outside when side = +1.
          if (side > 0) {
            builder.addPolygon(std::array{p00, p10, p11});
            builder.addPolygon(std::array{p00, p11, p01});
          } else {
            builder.addPolygon(std::array{p00, p11, p10});
            builder.addPolygon(std::array{p00, p01, p11});
          }
        }
      }
    }
  }
  return builder.build();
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
