#include "graspq/mesh/mass_properties.h"

#include <gtest/gtest.h>

#include <numbers>
#include <set>

#include "graspq/mesh/load_mesh.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using testing::box;
using testing::icosphere;
using testing::openBox;

TEST(MassProperties, BoxIsExact) {
  const TriangleMesh mesh = testing::transformed(box(1.0, 2.0, 3.0, 3), Eigen::Matrix3d::Identity(), Eigen::Vector3d(5, -1, 2));
  const MeshProperties p = computeMeshProperties(mesh);
  EXPECT_TRUE(p.closed);
  EXPECT_FALSE(p.orientation_flipped);
  EXPECT_NEAR(p.volume, 48.0, 1e-12);
  EXPECT_NEAR(p.area, 2 * (2 * 4 + 2 * 6 + 4 * 6), 1e-12);
  EXPECT_LT((p.center_of_mass - Eigen::Vector3d(5, -1, 2)).norm(), 1e-13);
  EXPECT_NEAR(p.rho, std::sqrt(1.0 + 4.0 + 9.0), 1e-13);
  EXPECT_EQ(p.normal_vertices.size(), static_cast<std::size_t>(mesh.vertices.rows()));
  // A corner's area-weighted normal, and a face-interior vertex's normal.
  for (int v : p.normal_vertices) {
    const Eigen::Vector3d x = mesh.vertices.row(v).transpose() - Eigen::Vector3d(5, -1, 2);
    const Eigen::Vector3d n = p.vertex_normals.row(v).transpose();
    EXPECT_NEAR(n.norm(), 1.0, 1e-14);
    EXPECT_GT(n.dot(x), 0.0) << "outward";
    if (std::abs(x.x()) < 0.99 && std::abs(x.y()) < 1.99 && std::abs(x.z() - 3.0) < 1e-12) {
      EXPECT_LT((n - Eigen::Vector3d::UnitZ()).norm(), 1e-14);
    }
  }
}

TEST(MassProperties, InwardOrientationIsFlipped) {
  TriangleMesh mesh = icosphere(2, 2.0);
  mesh.triangles.col(1).swap(mesh.triangles.col(2));
  const MeshProperties p = computeMeshProperties(mesh);
  EXPECT_TRUE(p.orientation_flipped);
  EXPECT_TRUE(p.closed);
  EXPECT_GT(p.volume, 0.9 * 4.0 / 3.0 * std::numbers::pi * 8.0);
  for (int v : p.normal_vertices) {
    EXPECT_GT(p.vertex_normals.row(v).dot(mesh.vertices.row(v)), 0.0);
  }
  // Flipping is exactly the same as the outward mesh.
  const MeshProperties q = computeMeshProperties(icosphere(2, 2.0));
  EXPECT_LT((p.vertex_normals - q.vertex_normals).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((p.center_of_mass - q.center_of_mass).norm(), 1e-15);
}

TEST(MassProperties, OpenMeshUsesAreaCentroid) {
  // A box without its top: the volume centroid is undefined; c = g.
  const TriangleMesh open = openBox();
  const MeshProperties p = computeMeshProperties(open);
  EXPECT_FALSE(p.closed);
  EXPECT_EQ(p.boundary_edges, 8u);  // the top rim, 2 x 4 segments
  EXPECT_TRUE(p.center_is_area_centroid);
  EXPECT_LT((p.center_of_mass - p.area_centroid).norm(), 1e-15);
  // Five unit-area-4 faces: the area centroid is below the centre, at z = -4/20 = -0.2.
  EXPECT_NEAR(p.area_centroid.z(), -0.2, 1e-14);
}

TEST(MassProperties, RigidMotionMovesCentreAndKeepsRho) {
  std::mt19937_64 random(7);
  const TriangleMesh mesh = testing::ellipsoid(2, 1.0, 0.5, 0.3);
  const Eigen::Matrix3d r = testing::randomRotation(random);
  const Eigen::Vector3d t(0.3, -2.0, 1.5);
  const MeshProperties p = computeMeshProperties(mesh);
  const MeshProperties q = computeMeshProperties(testing::transformed(mesh, r, t));
  EXPECT_LT((q.center_of_mass - (r * p.center_of_mass + t)).norm(), 1e-12);
  EXPECT_NEAR(q.rho, p.rho, 1e-12);
  EXPECT_NEAR(q.volume, p.volume, 1e-12);
}

// The open meshes of data/meshes (data/README.md); everything else there is closed.
TEST(MassProperties, DataMeshesClosedness) {
  const std::set<std::string> open = {"mesh_with_border.off", "mushroom.off", "pig.off", "cylinder.off",
                                      "degtri_sliding.off", "bunny-70k.stl"};
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::dataDir() / "meshes")) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const LoadedMesh loaded = loadMesh(entry.path());
    const MeshProperties p = computeMeshProperties(loaded.mesh);
    EXPECT_EQ(p.closed, !open.contains(name));
    EXPECT_GT(p.rho, 0.0);
    EXPECT_TRUE(p.center_of_mass.allFinite());
    EXPECT_FALSE(p.normal_vertices.empty());
    ++count;
  }
  EXPECT_GE(count, 23);
}

}  // namespace
}  // namespace graspq
