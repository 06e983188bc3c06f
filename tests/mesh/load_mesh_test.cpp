#include "graspq/mesh/load_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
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
      {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "header announces 3 vertices and 2 faces but the file holds only 1"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "bad.off:6: face 0: vertex index -1 out of range [0, 3)"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "bad.off:6: face 0: vertex index 3 out of range [0, 3)"},
      // The face count overflowed vertices + faces and read past the end of the lines (a crash).
      {"OFF\n3 9223372036854775807 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "too few for that many records"},
      {"OFF\n9223372036854775807 9223372036854775807 0\n0 0 0\n", "too few for that many records"},
      {"OFF\n3 99999999999999999999 0\n", "bad.off:2: expected the counts"},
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

/// `mesh` as binary STL with every stored normal zero, as CAD exporters write it.
std::string zeroNormals(std::string stl) {
  for (std::size_t t = 0; 84 + 50 * t < stl.size(); ++t) std::memset(stl.data() + 84 + 50 * t, 0, 12);
  return stl;
}

TEST_F(StlReader, CadBinaryWithSolidHeaderAndZeroNormalsLoadsWithOneWarning) {
  // 4,800 triangles, a header that starts with "solid" and no stored normals.
  const TriangleMesh mesh = testing::box(1.0, 1.0, 1.0, 20);
  ASSERT_EQ(mesh.triangles.rows(), 4800);
  const auto path = write("cad.stl", zeroNormals(binaryStl(mesh, "solid part exported by CAD")));
  const LoadedMesh loaded = loadMesh(path);  // strict: no flag needed
  EXPECT_EQ(loaded.format, "stl-binary");
  EXPECT_EQ(loaded.mesh.triangles.rows(), 4800);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("4800 facets have a zero stored normal"), std::string::npos) << loaded.warnings[0];
  EXPECT_NE(loaded.warnings[0].find("first: triangle 0 (byte 84)"), std::string::npos) << loaded.warnings[0];
  // With normals, the same file loads silently.
  EXPECT_TRUE(loadMesh(write("cad2.stl", binaryStl(mesh, "solid part"))).warnings.empty());
}

TEST_F(StlReader, NormalsAgainstTheWindingAreAnErrorUnlessLenientThenOneWarning) {
  TriangleMesh mesh = testing::box(1.0, 1.0, 1.0, 2);
  std::string stl = binaryStl(mesh, "box");
  for (std::size_t t = 0; t < 5; ++t) {  // the first five stored normals reversed
    float n[3];
    std::memcpy(n, stl.data() + 84 + 50 * t, 12);
    for (float& x : n) x = -x;
    std::memcpy(stl.data() + 84 + 50 * t, n, 12);
  }
  const auto path = write("reversed.stl", stl);
  const std::string message = errorOf([&] { loadMesh(path); });
  EXPECT_NE(message.find("reversed.stl: triangle 0 (byte 84): facet normal points against the vertex winding"),
            std::string::npos) << message;
  EXPECT_NE(message.find("(lenient STL reading accepts it)"), std::string::npos) << message;
  const LoadedMesh lenient = loadMesh(path, MeshLoadOptions{.strict_stl = false});
  ASSERT_EQ(lenient.warnings.size(), 1u);
  EXPECT_NE(lenient.warnings[0].find("5 facets have a stored normal against the vertex winding"), std::string::npos)
      << lenient.warnings[0];
}

TEST_F(StlReader, SizeDecidesBinaryAndMismatchesAreClearErrors) {
  const TriangleMesh mesh = testing::box(1.0, 1.0, 1.0, 1);
  const std::string stl = binaryStl(mesh, "solid");
  // Truncated, or with bytes left over: the header's count does not match the size.
  for (const std::string& data : {stl.substr(0, stl.size() - 7), stl + "xx"}) {
    const std::string message = errorOf([&] { loadMesh(write("cut.stl", data)); });
    EXPECT_NE(message.find("cut.stl: binary STL header announces 12 triangles (684 bytes) but the file has"),
              std::string::npos) << message;
    EXPECT_NE(message.find("starts with 'solid' but is not ASCII text"), std::string::npos) << message;
  }
  EXPECT_NE(errorOf([&] { loadMesh(write("short.stl", "abc")); }).find("not an STL file: 3 bytes"), std::string::npos);
  // Upper-case keywords, as some exporters write them.
  std::string upper = asciiStl(mesh);
  std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
  EXPECT_EQ(loadMesh(write("upper.stl", upper)).mesh.triangles.rows(), 12);
}

/// A PLY file of `mesh` with `format` "ascii", "binary_little_endian" or "binary_big_endian",
/// vertex coordinates of `type` ("float" or "double") among other properties, in another order.
std::string plyFile(const TriangleMesh& mesh, const std::string& format, const std::string& type) {
  std::ostringstream out;
  out << "ply\nformat " << format << " 1.0\ncomment graspq test\nelement vertex " << mesh.vertices.rows()
      << "\nproperty uchar red\nproperty " << type << " z\nproperty " << type << " x\nproperty float confidence\n"
      << "property " << type << " y\nelement face " << mesh.triangles.rows()
      << "\nproperty list uint int vertex_indices\nproperty uchar flags\nend_header\n";
  const bool big = format == "binary_big_endian";
  auto put = [&](auto value) {
    char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    if (big) std::reverse(bytes, bytes + sizeof value);
    out.write(bytes, sizeof value);
  };
  out.precision(17);
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    const double x = mesh.vertices(v, 0), y = mesh.vertices(v, 1), z = mesh.vertices(v, 2);
    if (format == "ascii") {
      out << "7 " << z << " " << x << " 0.5 " << y << "\n";
    } else if (type == "float") {
      put(std::uint8_t{7});
      put(static_cast<float>(z));
      put(static_cast<float>(x));
      put(0.5f);
      put(static_cast<float>(y));
    } else {
      put(std::uint8_t{7});
      put(z);
      put(x);
      put(0.5f);
      put(y);
    }
  }
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (format == "ascii") {
      out << "3 " << mesh.triangles(t, 0) << " " << mesh.triangles(t, 1) << " " << mesh.triangles(t, 2) << " 0\n";
    } else {
      put(std::uint32_t{3});
      for (int k = 0; k < 3; ++k) put(static_cast<std::int32_t>(mesh.triangles(t, k)));
      put(std::uint8_t{0});
    }
  }
  return out.str();
}

std::string objFile(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(17);
  out << "# graspq test\nmtllib none.mtl\no shape\n";
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    out << "v " << mesh.vertices(v, 0) << " " << mesh.vertices(v, 1) << " " << mesh.vertices(v, 2) << "\n";
  }
  out << "vn 0 0 1\nvt 0 0\ns off\n";
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    out << "f " << mesh.triangles(t, 0) + 1 << "/1/1 " << mesh.triangles(t, 1) + 1 << "//1 " << mesh.triangles(t, 2) + 1
        << "\n";
  }
  return out.str();
}

using ObjPlyReaders = TempFiles;

// OBJ and PLY copies of a real OFF mesh, in double precision, give the volume of the original to
// 1e-12 (relative) and the same vertices; float PLY gives the float-rounded mesh.
TEST_F(ObjPlyReaders, CopiesOfARealOffMeshGiveItsVolume) {
  const LoadedMesh original = loadMesh(testing::sourceDir() / "data" / "meshes" / "elephant.off");
  const MeshProperties expected = computeMeshProperties(original.mesh);
  ASSERT_GT(expected.volume, 0.0);
  const std::vector<std::pair<std::string, std::string>> copies = {
      {"elephant.obj", objFile(original.mesh)},
      {"elephant-ascii.ply", plyFile(original.mesh, "ascii", "double")},
      {"elephant-le.ply", plyFile(original.mesh, "binary_little_endian", "double")},
      {"elephant-be.ply", plyFile(original.mesh, "binary_big_endian", "double")},
      {"elephant-ascii-float.ply", plyFile(original.mesh, "ascii", "float")},  // ASCII is read as written
  };
  for (const auto& [name, content] : copies) {
    SCOPED_TRACE(name);
    const LoadedMesh copy = loadMesh(write(name, content));
    EXPECT_TRUE(copy.warnings.empty()) << copy.warnings.front();
    EXPECT_EQ(copy.mesh.vertices, original.mesh.vertices);
    EXPECT_EQ(copy.mesh.triangles, original.mesh.triangles);
    EXPECT_NEAR(computeMeshProperties(copy.mesh).volume, expected.volume, 1e-12 * expected.volume);
  }
  const LoadedMesh as_float = loadMesh(write("elephant-float.ply", plyFile(original.mesh, "binary_big_endian", "float")));
  EXPECT_EQ(as_float.format, "ply-binary");
  EXPECT_NEAR(computeMeshProperties(as_float.mesh).volume, expected.volume, 1e-5 * expected.volume);
}

TEST_F(ObjPlyReaders, ReadPolygonsGroupsRelativeIndicesAndTristrips) {
  // A unit cube, quads in OBJ (1-based, with a group, a comment, relative indices and a continued
  // line) and in ASCII PLY; and a tetrahedron as a PLY triangle strip.
  const std::string obj = "# cube\ng cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                          "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf -6 -5 -1 -2\nf 2 3 \\\n 7 6\nf 1 5 8 4\nl 1 2\n";
  const LoadedMesh cube = loadMesh(write("cube.obj", obj));
  EXPECT_EQ(cube.format, "obj");
  EXPECT_EQ(cube.mesh.triangles.rows(), 12);
  const MeshProperties p = computeMeshProperties(cube.mesh);
  EXPECT_TRUE(p.closed);
  EXPECT_NEAR(p.volume, 1.0, 1e-15);
  ASSERT_EQ(cube.warnings.size(), 1u);
  EXPECT_NE(cube.warnings[0].find("1 point and line primitives ignored"), std::string::npos);
  const std::string strip = "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
                            "property double z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n0 0 1\n8 1 2 0 3 -1 1 3 2\n";
  const LoadedMesh tet = loadMesh(write("tet.ply", strip));
  EXPECT_EQ(tet.mesh.triangles.rows(), 3);
  EXPECT_EQ(loadMesh(write("p.obj", "v 0.12345678901234567 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).mesh.vertices(0, 0),
            0.12345678901234567);
}

TEST_F(ObjPlyReaders, ErrorsNameFileLineOrElementAndProblem) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  auto binary = [](const std::string& index_type, std::int64_t index) {
    std::string data = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar " + index_type + " vertex_indices\nend_header\n";
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    data.append(reinterpret_cast<const char*>(v), sizeof v);
    data += '\3';
    for (std::int64_t i : {std::int64_t{0}, std::int64_t{1}, index}) {
      const auto value = static_cast<std::int32_t>(i);
      data.append(reinterpret_cast<const char*>(&value), 4);
    }
    return data;
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "3 0 1 3\n", "bad.ply:13: face 0: vertex index 3 out of range [0, 3)"},
      {head + "3 0 1 -1\n", "bad.ply:13: face 0: vertex index -1 out of range [0, 3)"},
      {head + "3 0 1 100000000\n", "bad.ply:13: face 0: vertex index 100000000 out of range [0, 3)"},
      {head + "3 0 1 2.5\n", "face 0: property vertex_indices: '2.5' is not an integer"},
      {head + "2 0 1\n", "bad.ply:13: face 0 has 2 corners"},
      {head + "3 0 1\n", "file ends inside face 0"},
      {head + "300 0 1\n", "property vertex_indices (list count): 300 is out of the range of its type"},
      {binary("int", 3), "bad.ply: face 0 (byte 205): vertex index 3 out of range [0, 3)"},
      {binary("int", -1), "vertex index -1 out of range [0, 3)"},
      {binary("uint", -1), "vertex index 4294967295 out of range [0, 3)"},
      {binary("int", 100000000), "vertex index 100000000 out of range [0, 3)"},
      {binary("int", 0).substr(0, 212), "face 0 (byte 205): property vertex_indices: list of 3 items, more than the rest"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_headr\n0\n0\n0\n",
       "bad.ply:5: unknown header line 'end_headr' (misspelt 'end_header'?)"},
      {"ply\nformat ascii 1.0\nelement vertex 3\n", "the header has no 'end_header' line"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 9223372036854775807\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
       "bad.ply:3: element vertex announces 9223372036854775807 entries but the body has only 0 bytes"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n",
       "element vertex has no scalar property 'z'"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
       "no 'face' element"},
      {"plyx\n", "not a PLY file"},
  };
  for (const auto& [content, expected] : cases) {
    const std::string message = errorOf([&] { loadMesh(write("bad.ply", content)); });
    EXPECT_NE(message.find(expected), std::string::npos) << "got: " << message << "\nexpected: " << expected;
    EXPECT_EQ(message.rfind((dir_ / "bad.ply").string(), 0), 0u) << message;
  }
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> obj_cases = {
      {obj + "f 1 2 4\n", "bad.obj:4: face 1: vertex index 4 out of range [1, 3]"},
      {obj + "f 1 2 0\n", "bad.obj:4: face 1: vertex index 0"},
      {obj + "f 1 2 -4\n", "bad.obj:4: face 1: relative vertex index -4 reaches before the first vertex"},
      {obj + "f 1 2 100000000\n", "vertex index 100000000 out of range [1, 3]"},
      {obj + "f 1 2\n", "bad.obj:4: face 1 has 2 corners"},
      {obj + "f 1 2 x/1\n", "corner 'x/1' does not start with a vertex index"},
      {"v 0 nan 0\n", "bad.obj:1: vertex 1: coordinate 'nan' is not finite"},
      {"v 0 0\n", "bad.obj:1: vertex 1 has 2 coordinates"},
      {"this is not a mesh\n", "no faces ('f' lines) found and no vertices"},
      {"", "file is empty"},
  };
  for (const auto& [content, expected] : obj_cases) {
    const std::string message = errorOf([&] { loadMesh(write("bad.obj", content)); });
    EXPECT_NE(message.find(expected), std::string::npos) << "got: " << message << "\nexpected: " << expected;
    EXPECT_EQ(message.rfind((dir_ / "bad.obj").string(), 0), 0u) << message;
  }
}

using AssimpReader = TempFiles;

/// `mesh` in COLLADA, the format of many robot descriptions.
std::string collada(const TriangleMesh& mesh) {
  std::ostringstream out;
  out << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="g-pos"><float_array id="g-pos-array" count=")" << 3 * mesh.vertices.rows() << "\">";
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    out << mesh.vertices(v, 0) << " " << mesh.vertices(v, 1) << " " << mesh.vertices(v, 2) << " ";
  }
  out << R"(</float_array>
      <technique_common><accessor source="#g-pos-array" count=")" << mesh.vertices.rows() << R"(" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="g-vtx"><input semantic="POSITION" source="#g-pos"/></vertices>
    <triangles count=")" << mesh.triangles.rows() << R"("><input semantic="VERTEX" source="#g-vtx" offset="0"/><p>)";
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    out << mesh.triangles(t, 0) << " " << mesh.triangles(t, 1) << " " << mesh.triangles(t, 2) << " ";
  }
  out << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="n"><instance_geometry url="#g"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  return out.str();
}

TEST_F(AssimpReader, OtherFormatsGoThroughAssimpInABoundedChild) {
  const TriangleMesh box = testing::box(1.0, 0.5, 0.25, 40);  // 19,200 triangles
  const auto path = write("box.dae", collada(box));
  const LoadedMesh loaded = loadMesh(path);
  EXPECT_EQ(loaded.format, "assimp:dae");
  EXPECT_EQ(loaded.mesh.triangles.rows(), box.triangles.rows());
  EXPECT_NEAR(computeMeshProperties(loaded.mesh).volume, 1.0, 1e-6);  // (box takes half extents)
  ASSERT_FALSE(loaded.warnings.empty());
  EXPECT_NE(loaded.warnings.front().find("single precision"), std::string::npos);
  // The guard: a child that runs out of time is killed and the file refused, and this process goes on.
  const std::string late = errorOf([&] { loadMesh(path, MeshLoadOptions{.assimp_time_limit_s = 1e-9}); });
  EXPECT_NE(late.find("box.dae: assimp (which reads this format) did not finish within 1e-09 s"), std::string::npos)
      << late;
#if !defined(__SANITIZE_ADDRESS__)
  // ... and one that runs out of memory (the address-space limit is not set under ASan). The
  // limit counts from what this process maps when it forks, and the child may reuse heap that
  // this process freed without mapping more, so after other tests in the same process 1 MiB can
  // be enough. The check therefore runs in a fresh process: gtest's "threadsafe" death-test style
  // runs this test again in a new copy of the binary, up to this point.
  const std::string style = GTEST_FLAG_GET(death_test_style);
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        const std::string small = errorOf([&] { loadMesh(path, MeshLoadOptions{.assimp_memory_mib = 1}); });
        std::fprintf(stderr, "%s\n", small.c_str());
        std::_Exit(small.find("box.dae: assimp (which reads this format) ") != std::string::npos ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "box.dae: assimp");
  GTEST_FLAG_SET(death_test_style, style);
#endif
  EXPECT_EQ(loadMesh(path).mesh.triangles.rows(), box.triangles.rows());  // still here, and assimp still works
  EXPECT_NE(errorOf([&] { loadMesh(write("junk.dae", "this is not a mesh\n")); }).find("junk.dae"), std::string::npos);
  EXPECT_NE(errorOf([&] { loadMesh(write("empty.3ds", "")); }).find("file is empty"), std::string::npos);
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
      {"wrongNormal.ascii.stl", "facet 4: facet normal points against the vertex winding"},
  };
  const std::set<std::string> open_surfaces = {"missingFace.ascii.stl", "singleFace.ascii.stl"};
  // Valid files the old rules refused: a binary STL whose header starts with "solid" (its size
  // says binary) and an ASCII STL whose stored normals are all zero (one warning).
  const std::map<std::string, std::size_t> loads_with_warnings = {{"wrongHeader.bin.stl", 0}, {"wrongNormals.ascii.stl", 1}};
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
    if (loads_with_warnings.contains(name)) {
      const LoadedMesh loaded = loadMesh(entry.path());
      EXPECT_EQ(loaded.warnings.size(), loads_with_warnings.at(name));
      EXPECT_GT(computeMeshProperties(loaded.mesh).volume, 0.0);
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
