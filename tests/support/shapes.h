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
/// A box [-a,a] x [-b,b] x [-c,c], each face split into n x n squares (2 triangles each).
TriangleMesh box(double a, double b, double c, int n);
/// The same mesh rigidly moved: x -> R x + t.
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);
/// A uniformly random rotation.
Eigen::Matrix3d randomRotation(std::mt19937_64& random);
/// `n` contacts sampled uniformly by area on the mesh surface with face normals.
std::vector<Contact> randomContacts(const TriangleMesh& mesh, int n, std::mt19937_64& random);
/// Writes a mesh as OFF (for tests of the file readers and the CLI).
void writeOff(const TriangleMesh& mesh, const std::string& path);

}  // namespace graspq::testing
