// `graspq info` and the mesh warnings on meshes that needed orienting.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "support/cli.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

class OrientationCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::cliPath().empty()) GTEST_SKIP() << "graspq executable not built (GRASPQ_BUILD_APPS=OFF)";
  }
  std::string write(const TriangleMesh& mesh, const std::string& name) {
    const auto path = std::filesystem::temp_directory_path() / ("graspq-orientation-" + std::to_string(getpid()) + "-" + name + ".off");
    testing::writeOff(mesh, path.string());
    paths_.push_back(path);
    return path.string();
  }
  void TearDown() override {
    for (const auto& p : paths_) std::filesystem::remove(p);
  }
  std::vector<std::filesystem::path> paths_;
};

TEST_F(OrientationCli, InfoReportsReorientedTriangles) {
  TriangleMesh box = testing::box(30.0, 20.0, 15.0, 1);
  for (Eigen::Index t = 0; t < box.triangles.rows(); t += 3) std::swap(box.triangles(t, 1), box.triangles(t, 2));
  const std::string path = write(box, "mixed-box");
  const testing::CliRun run = testing::runCli("info --mesh " + path);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json info = nlohmann::json::parse(run.out);
  EXPECT_NEAR(info["volume"].get<double>(), 72000.0, 1e-9);
  EXPECT_NEAR(info["rho"].get<double>(), 39.05, 0.005);
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(info["center_of_mass"][k].get<double>()), 1e-12);
  EXPECT_EQ(info["reoriented_triangles"], 4);
  EXPECT_EQ(info["orientation_flipped"], false);
  EXPECT_EQ(info["orientable"], true);
  EXPECT_EQ(info["components"], 1);
  EXPECT_EQ(info["closed_components"], 1);
  EXPECT_EQ(info["nonmanifold_vertices"], 0);
  EXPECT_EQ(info["incompatible_edges"], 0);
  EXPECT_EQ(info["self_intersecting"], false);
  // One warning, with the count.
  EXPECT_EQ(run.err, "graspq: warning: " + path + ": 4 of 12 triangles were reoriented to agree with their neighbours (mixed winding)\n");
}

TEST_F(OrientationCli, InwardMeshIsFlippedWithoutAWarning) {
  TriangleMesh box = testing::box(30.0, 20.0, 15.0, 2);
  box.triangles.col(1).swap(box.triangles.col(2));
  const testing::CliRun run = testing::runCli("info --mesh " + write(box, "inward-box"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json info = nlohmann::json::parse(run.out);
  EXPECT_EQ(info["orientation_flipped"], true);
  EXPECT_EQ(info["reoriented_triangles"], 0);
  EXPECT_NEAR(info["volume"].get<double>(), 72000.0, 1e-9);
  EXPECT_TRUE(run.err.empty()) << run.err;
}

TEST_F(OrientationCli, OverlappingBoxesAreSelfIntersecting) {
  const TriangleMesh a = testing::box(1.0, 1.0, 1.0, 1);
  TriangleMesh both;
  both.vertices.resize(2 * a.vertices.rows(), 3);
  both.vertices << a.vertices, (a.vertices.array() + 0.5).matrix();
  both.triangles.resize(2 * a.triangles.rows(), 3);
  both.triangles << a.triangles, (a.triangles.array() + static_cast<int>(a.vertices.rows())).matrix();
  const testing::CliRun run = testing::runCli("info --mesh " + write(both, "overlapping"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["self_intersecting"], true);
  EXPECT_EQ(nlohmann::json::parse(run.out)["components"], 2);
}

}  // namespace
}  // namespace graspq
