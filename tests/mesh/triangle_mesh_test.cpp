#include "graspq/mesh/triangle_mesh.h"

#include <gtest/gtest.h>

#include <array>

namespace graspq {
namespace {

TEST(MeshBuilder, JoinsIdenticalCoordinatesExactly) {
  MeshBuilder builder;
  const int a = builder.addVertex(0, 0, 0);
  EXPECT_EQ(builder.addVertex(0, 0, 0), a);
  EXPECT_EQ(builder.addVertex(-0.0, 0.0, -0.0), a);  // -0.0 == 0.0
  EXPECT_NE(builder.addVertex(0, 0, 1e-300), a);    // no tolerance
  EXPECT_NE(builder.addVertex(0, 0, std::nextafter(0.0, 1.0)), a);
}

TEST(MeshBuilder, FanTriangulatesPolygonsAndDropsUnusedVertices) {
  MeshBuilder builder;
  std::array<int, 5> pentagon{};
  builder.addVertex(9, 9, 9);  // never used by a polygon
  for (int i = 0; i < 5; ++i) pentagon[static_cast<std::size_t>(i)] = builder.addVertex(std::cos(i * 1.2566), std::sin(i * 1.2566), 0);
  builder.addPolygon(pentagon);
  const TriangleMesh mesh = builder.build();
  ASSERT_EQ(mesh.vertices.rows(), 5);
  ASSERT_EQ(mesh.triangles.rows(), 3);
  // (v0, v1, v2), (v0, v2, v3), (v0, v3, v4) in the renumbered indices.
  EXPECT_EQ(mesh.triangles.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(mesh.triangles.row(2), Eigen::RowVector3i(0, 3, 4));
  EXPECT_DOUBLE_EQ(mesh.vertices(0, 0), 1.0);
}

TEST(MeshBuilder, RejectsNonFiniteCoordinatesAndShortPolygons) {
  MeshBuilder builder;
  EXPECT_THROW(builder.addVertex(std::nan(""), 0, 0), InputError);
  EXPECT_THROW(builder.addVertex(0, INFINITY, 0), InputError);
  const std::array<int, 2> segment{0, 0};
  EXPECT_THROW(builder.addPolygon(segment), InputError);
}

TEST(ValidateMesh, NamesTheProblem) {
  TriangleMesh empty;
  empty.vertices.resize(0, 3);
  empty.triangles.resize(0, 3);
  try {
    validateMesh(empty, "x.off");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "x.off: mesh has no triangles");
  }
  TriangleMesh flat;
  flat.vertices.resize(3, 3);
  flat.vertices << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  flat.triangles.resize(1, 3);
  flat.triangles << 0, 1, 2;
  EXPECT_THROW(validateMesh(flat, "flat"), InputError);
  TriangleMesh out_of_range = flat;
  out_of_range.vertices(2, 1) = 1.0;
  EXPECT_NO_THROW(validateMesh(out_of_range, "ok"));
  out_of_range.triangles(0, 2) = 7;
  EXPECT_THROW(validateMesh(out_of_range, "range"), InputError);
}

}  // namespace
}  // namespace graspq
