// Meshes generated in code: shapes whose properties are known in closed form (the real meshes are
// in data/meshes).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "graspq/mesh/triangle_mesh.h"
#include "graspq/wrench/wrench_space.h"

namespace graspq::testing {

/// An icosphere: the icosahedron subdivided `subdivisions` times, projected on the sphere.
TriangleMesh icosphere(int subdivisions, double radius = 1.0);
/// An axis-aligned ellipsoid with semi-axes (a, b, c), from an icosphere.
TriangleMesh ellipsoid(int subdivisions, double a, double b, double c);
/// A box [-a,a] x [-b,b] x [-c,c], each face split into n x n squares (2 triangles each). With
/// `diagonals`, each square is cut along a diagonal drawn from it (the same surface, triangulated
/// otherwise); without, always along the same one.
TriangleMesh box(double a, double b, double c, int n, std::mt19937_64* diagonals = nullptr);
/// The box [-1,1]^3 with each face split into 2 x 2 squares, without its top face (z = 1): an
/// open mesh whose boundary is the top rim (8 edges).
TriangleMesh openBox();
/// The same mesh rigidly moved: x -> R x + t.
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);
/// A uniformly random rotation.
Eigen::Matrix3d randomRotation(std::mt19937_64& random);
/// A wrench direction uniform on the unit sphere of R^6.
Wrench randomDirection(std::mt19937_64& random);
/// `n` contacts sampled uniformly by area on the mesh surface with face normals.
std::vector<Contact> randomContacts(const TriangleMesh& mesh, int n, std::mt19937_64& random);
/// Writes a mesh as OFF (for tests of the file readers and the CLI).
void writeOff(const TriangleMesh& mesh, const std::string& path);

}  // namespace graspq::testing
