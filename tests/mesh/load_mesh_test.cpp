#include "graspq/mesh/load_mesh.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "graspq/mesh/mass_properties.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

class TempFiles : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& content) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("graspq-load-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

/// The message of the InputError that `f` throws, or "" if it throws none.
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

using OffReader = TempFiles;

TEST_F(OffReader, ReadsColoursCommentsPolygonsAndCountsOnTheHeaderLine) {
  const auto path = write("quad.off",
                          "COFF 5 2 0 # counts on the header line\n"
                          "# a comment line\n"
                          "0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n1 1 0 1 2 3 4\n0 1 0 0 0 0 0\n"
                          "0.5 0.5 1 0 0 0 0\n"
                          "4 0 1 2 3 9 9 9\n"
                          "3 0 1 4\n");
  const LoadedMesh loaded = loadMesh(path);
  EXPECT_EQ(loaded.format, "off");
  EXPECT_EQ(loaded.mesh.vertices.rows(), 5);
  EXPECT_EQ(loaded.mesh.triangles.rows(), 3);  // the quad fans into 2
  EXPECT_TRUE(loaded.warnings.empty());
}

TEST_F(OffReader, KeepsFullDoublePrecision) {
  const auto path = write("p.off", "OFF\n3 1 0\n0.12345678901234567 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const LoadedMesh loaded = loadMesh(path);
  EXPECT_EQ(loaded.mesh.vertices(0, 0), 0.12345678901234567);
}

TEST_F(OffReader, JoinsDuplicateVertices) {
  // Two triangles that share an edge through duplicated vertex records.
  const auto path = write("dup.off", "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 3 5 4\n");
  const LoadedMesh loaded = loadMesh(path);
  EXPECT_EQ(loaded.mesh.vertices.rows(), 4);
  const MeshProperties p = computeMeshProperties(loaded.mesh);
  EXPECT_EQ(p.boundary_edges, 4u);  // the shared edge is interior
}

TEST_F(OffReader, ErrorsNameFileLineAndProblem) {
  const std::map<std::string, std::string> cases = {
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "bad.off:6: face 0: vertex index 7 out of range [0, 3)"},
      {"OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "bad.off:4: vertex 1: 'zero' is not a number"},
      {"OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "bad.off:4: vertex 1: coordinate 'nan' is not finite"},
      {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "header announces 3 vertices and 2 faces but the file holds only 4"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "bad.off:6: face 0 has 2 corners; a face needs at least 3"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", "face 0 announces 4 corners but lists 3"},
      {"OFF\nthree 1 0\n", "bad.off:2: expected the counts"},
      {"", "bad.off: file is empty"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", "every triangle of the mesh has zero area"},
      {"4OFF\n", "only 3-D OFF is supported"},
  };
  for (const auto& [content, expected] : cases) {
    const auto path = write("bad.off", content);
    const std::string message = errorOf([&] { loadMesh(path); });
    EXPECT_NE(message.find(expected), std::string::npos) << "got: " << message << "\nexpected: " << expected;
    EXPECT_NE(message.find("bad.off"), std::string::npos) << message;
  }
  EXPECT_NE(errorOf([&] { loadMesh(dir_ / "missing.off"); }).find("no such file"), std::string::npos);
}

std::string binaryStl(const TriangleMesh& mesh, const std::string& header) {
  std::string data(80, '\0');
  std::memcpy(data.data(), header.data(), std::min<std::size_t>(80, header.size()));
  const auto count = static_cast<std::uint32_t>(mesh.triangles.rows());
  data.append(reinterpret_cast<const char*>(&count), 4);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
                          c = mesh.vertices.row(mesh.triangles(t, 2));
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized().cast<float>();
    float values[12] = {n.x(), n.y(), n.z()};
    for (int k = 0; k < 3; ++k) {
      values[3 + k] = static_cast<float>(a[k]);
      values[6 + k] = static_cast<float>(b[k]);
      values[9 + k] = static_cast<float>(c[k]);
    }
    data.append(reinterpret_cast<const char*>(values), sizeof values);
    data.append(2, '\0');
  }
  return data;
}

std::string asciiStl(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(17);
  out << "solid shape\n";
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
                          c = mesh.vertices.row(mesh.triangles(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    out << " facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n  outer loop\n";
    for (const Eigen::Vector3d& p : {a, b, c}) out << "   vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid shape\n";
  return out.str();
}

using StlReader = TempFiles;

TEST_F(StlReader, BinaryAndAsciiRoundTripWithJoinedVertices) {
  const TriangleMesh mesh = testing::box(1.0, 0.5, 0.25, 2);  // coordinates exact in float
  const LoadedMesh binary = loadMesh(write("box.stl", binaryStl(mesh, "graspq test box")));
  const LoadedMesh ascii = loadMesh(write("box-ascii.stl", asciiStl(mesh)));
  EXPECT_EQ(binary.format, "stl-binary");
  EXPECT_EQ(ascii.format, "stl-ascii");
  for (const LoadedMesh* loaded : {&binary, &ascii}) {
    EXPECT_EQ(loaded->mesh.vertices.rows(), mesh.vertices.rows());
    EXPECT_EQ(loaded->mesh.triangles.rows(), mesh.triangles.rows());
    const MeshProperties p = computeMeshProperties(loaded->mesh);
    EXPECT_TRUE(p.closed);
    EXPECT_NEAR(p.volume, 1.0, 1e-12);
  }
}

TEST_F(StlReader, StrictRulesAreWarningsWhenLenient) {
  const TriangleMesh mesh = testing::box(1.0, 1.0, 1.0, 1);
  const auto path = write("solid-header.stl", binaryStl(mesh, "solid but binary"));
  EXPECT_NE(errorOf([&] { loadMesh(path); }).find("header starts with 'solid'"), std::string::npos);
  const LoadedMesh lenient = loadMesh(path, MeshLoadOptions{.strict_stl = false});
  ASSERT_EQ(lenient.warnings.size(), 1u);
  EXPECT_EQ(lenient.mesh.triangles.rows(), 12);
}

using AssimpReader = TempFiles;

TEST_F(AssimpReader, ReadsObjAndPlyPolygons) {
  // A unit cube, quads in OBJ (1-based, with a group and a comment) and in ASCII PLY.
  const std::string vertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n";
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  std::string obj = "# cube\ng cube\n", ply = "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\n"
                                                "property float y\nproperty float z\nelement face 6\n"
                                                "property list uchar int vertex_indices\nend_header\n" + vertices;
  std::istringstream lines(vertices);
  for (std::string line; std::getline(lines, line);) obj += "v " + line + "\n";
  for (const auto& q : quads) {
    obj += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " + std::to_string(q[2] + 1) + " " +
           std::to_string(q[3] + 1) + "\n";
    ply += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
           std::to_string(q[3]) + "\n";
  }
  for (const auto& [name, content] : {std::pair{"cube.obj", obj}, std::pair{"cube.ply", ply}}) {
    SCOPED_TRACE(name);
    const LoadedMesh loaded = loadMesh(write(name, content));
    EXPECT_EQ(loaded.mesh.vertices.rows(), 8);
    EXPECT_EQ(loaded.mesh.triangles.rows(), 12);
    const MeshProperties p = computeMeshProperties(loaded.mesh);
    EXPECT_TRUE(p.closed);
    EXPECT_NEAR(p.volume, 1.0, 1e-12);
    EXPECT_LT((p.center_of_mass - Eigen::Vector3d::Constant(0.5)).norm(), 1e-12);
    ASSERT_FALSE(loaded.warnings.empty());
    EXPECT_NE(loaded.warnings.front().find("single precision"), std::string::npos);
  }
  EXPECT_NE(errorOf([&] { loadMesh(write("junk.obj", "this is not a mesh\n")); }).find("junk.obj"), std::string::npos);
  EXPECT_NE(errorOf([&] { loadMesh(write("empty.ply", "")); }).find("file is empty"), std::string::npos);
}

// Every file of data/bad-inputs is refused with a message that names the file and says what
// is wrong; the two that are valid STL of an open surface load, and say they are open.
TEST(BadInputs, EveryFileGetsAClearErrorOrAnOpenMeshWarning) {
  const std::map<std::string, std::string> expected = {
      {"empty.stl", "file is empty"},
      {"fourVertices.ascii.stl", "facet 1 has more than 3 vertices"},
      {"incorrectFaceCounter.bin.stl", "header announces 66 triangles"},
      {"missingEndsolid.ascii.stl", "file ends before 'endsolid'"},
      {"missingNormal.ascii.stl", "'facet normal' needs 3 numbers, found 'outer'"},
      {"notANumberNormal.ascii.stl", "facet 2: facet normal is not finite"},
      {"quad.ascii.stl", "facet 1 has more than 3 vertices"},
      {"solidNameMismatch.ascii.stl", "'endsolid anything but tetrahedron' does not match 'solid tetrahedron'"},
      {"twoVertices.ascii.stl", "facet 1 has only 2 vertices"},
      {"wrongHeader.bin.stl", "header starts with 'solid'"},
      {"wrongNormal.ascii.stl", "facet 4: facet normal points against the vertex winding"},
      {"wrongNormals.ascii.stl", "facet 1: facet normal is zero"},
  };
  const std::set<std::string> open_surfaces = {"missingFace.ascii.stl", "singleFace.ascii.stl"};
  int seen = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::dataDir() / "bad-inputs")) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    ++seen;
    if (open_surfaces.contains(name)) {
      const LoadedMesh loaded = loadMesh(entry.path());
      EXPECT_FALSE(computeMeshProperties(loaded.mesh).closed);
      continue;
    }
    ASSERT_TRUE(expected.contains(name)) << "a bad input this test does not know: add it";
    const std::string message = errorOf([&] { loadMesh(entry.path()); });
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_NE(message.find(expected.at(name)), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
  }
  EXPECT_EQ(seen, 14);
}

TEST(DataMeshes, AllLoadWithExpectedCounts) {
  const LoadedMesh bunny = loadMesh(testing::dataDir() / "meshes" / "bunny-70k.stl");
  EXPECT_EQ(bunny.mesh.triangles.rows(), 69451);
  EXPECT_EQ(bunny.mesh.vertices.rows(), 34834);
  const LoadedMesh elephant = loadMesh(testing::dataDir() / "meshes" / "elephant.off");
  EXPECT_EQ(elephant.mesh.vertices.rows(), 2775);
  EXPECT_EQ(elephant.mesh.triangles.rows(), 5558);
}

}  // namespace
}  // namespace graspq
