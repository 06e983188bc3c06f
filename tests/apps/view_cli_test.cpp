// graspq view, run as a user runs it: the data the page embeds round-trips (mesh coordinates as
// float32, triangles, grasps, the results matched by id, the disturbance surface of graspq
// surface's PLY), the page is self-contained, malformed lines are skipped with a warning and bad
// inputs give one-line errors. The page itself is tested in a browser by tests/viewer/.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/mass_properties.h"
#include "support/cli.h"
#include "support/files.h"
#include "support/paths.h"

namespace graspq {
namespace {

using testing::runCli;

using testing::readFile;

/// A directory of its own for this process's files.
const std::filesystem::path& viewScratch() {
  static const std::filesystem::path directory = testing::scratchDirectory("view-cli");
  return directory;
}

void writeFile(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

/// RFC 4648 base64, decoded independently of the page writer.
std::vector<unsigned char> decodeBase64(const std::string& text) {
  std::vector<unsigned char> out;
  unsigned buffer = 0;
  int bits = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else if (c == '=') break;
    else throw std::runtime_error(std::string("bad base64 character ") + c);
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((buffer >> bits) & 0xff));
    }
  }
  return out;
}

template <class T>
std::vector<T> decodeArray(const nlohmann::json& value) {
  const std::vector<unsigned char> bytes = decodeBase64(value.get<std::string>());
  EXPECT_EQ(bytes.size() % sizeof(T), 0u);
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

/// The JSON the page embeds in <script type="application/json" id="graspq-data">.
nlohmann::json pageData(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"graspq-data\">";
  const std::size_t start = page.find(open);
  EXPECT_NE(start, std::string::npos) << "no data block in the page";
  const std::size_t end = page.find("</script>", start);
  EXPECT_NE(end, std::string::npos);
  return nlohmann::json::parse(page.substr(start + open.size(), end - start - open.size()));
}

testing::CliRun view(const std::string& arguments) { return runCli("view " + arguments); }

/// Skips the test, saying why, when this graspq was built without the viewer (no npm).
#define SKIP_WITHOUT_VIEWER(run)                                                                     \
  do {                                                                                               \
    if ((run).exit_code == 1 && (run).err.find("built without the viewer") != std::string::npos) {  \
      GTEST_SKIP() << "graspq was built without the viewer (GRASPQ_BUILD_VIEWER OFF): " << (run).err; \
    }                                                                                                \
  } while (false)

const std::filesystem::path kEllipsoid = testing::sourceDir() / "examples" / "ellipsoid.off";
const std::filesystem::path kEllipsoidGrasps = testing::sourceDir() / "examples" / "ellipsoid.grasps.jsonl";

TEST(ViewCli, PageEmbedsTheMeshGraspsResultsAndSurface) {
  const auto results = viewScratch() / "ellipsoid.results.jsonl";
  const testing::CliRun eval = runCli("eval --mesh " + kEllipsoid.string() + " --grasps " + kEllipsoidGrasps.string());
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  writeFile(results, eval.out);
  const auto ply = viewScratch() / "tripod.ply";
  const testing::CliRun surface = runCli("surface --mesh " + kEllipsoid.string() + " --grasp " + kEllipsoidGrasps.string() +
                                         " --id tripod --directions 162 --ply " + ply.string());
  ASSERT_EQ(surface.exit_code, 0) << surface.err;

  const auto page_path = viewScratch() / "ellipsoid.html";
  const testing::CliRun run = view("--mesh " + kEllipsoid.string() + " --grasps " + kEllipsoidGrasps.string() +
                                   " --results " + results.string() + " --surface " + ply.string() + " --out " +
                                   page_path.string());
  SKIP_WITHOUT_VIEWER(run);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string page = readFile(page_path);
  const nlohmann::json data = pageData(page);

  // The mesh: every coordinate as float32, the triangles as the library orients them.
  const LoadedMesh loaded = loadMesh(kEllipsoid);
  const MeshProperties properties = computeMeshProperties(loaded.mesh);
  const auto vertices = decodeArray<float>(data["mesh"]["vertices"]);
  const auto triangles = decodeArray<std::uint32_t>(data["mesh"]["triangles"]);
  ASSERT_EQ(vertices.size(), static_cast<std::size_t>(3 * loaded.mesh.vertices.rows()));
  ASSERT_EQ(triangles.size(), static_cast<std::size_t>(3 * loaded.mesh.triangles.rows()));
  EXPECT_EQ(data["mesh"]["vertex_count"], loaded.mesh.vertices.rows());
  for (Eigen::Index v = 0; v < loaded.mesh.vertices.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(vertices[static_cast<std::size_t>(3 * v + k)], static_cast<float>(loaded.mesh.vertices(v, k)));
    }
  }
  for (Eigen::Index t = 0; t < properties.oriented_triangles.rows(); ++t) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(triangles[static_cast<std::size_t>(3 * t + k)], static_cast<std::uint32_t>(properties.oriented_triangles(t, k)));
    }
  }
  EXPECT_NEAR(data["mesh"]["center_of_mass"][0].get<double>(), properties.center_of_mass.x(), 1e-15);

  // The grasps, in file order, with their contacts and friction models.
  const std::vector<nlohmann::json> lines = testing::jsonLines(readFile(kEllipsoidGrasps));
  ASSERT_EQ(data["grasps"].size(), lines.size());
  for (std::size_t g = 0; g < lines.size(); ++g) {
    const nlohmann::json& shown = data["grasps"][g];
    EXPECT_EQ(shown["id"], lines[g]["id"]);
    EXPECT_EQ(shown["friction"].get<double>(), lines[g].value("friction", 0.5));
    EXPECT_EQ(shown["cone_edges"].get<int>(), lines[g].value("cone_edges", 8));
    EXPECT_EQ(shown["line"].get<std::size_t>(), g + 1);
    ASSERT_EQ(shown["contacts"].size(), lines[g]["contacts"].size());
    for (std::size_t c = 0; c < lines[g]["contacts"].size(); ++c) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(shown["contacts"][c]["position"][k].get<double>(), lines[g]["contacts"][c]["position"][k].get<double>());
      }
    }
  }
  // The results, matched by id: each grasp carries its own record.
  std::map<std::string, nlohmann::json> by_id;
  for (const nlohmann::json& r : testing::jsonLines(eval.out)) by_id[r["id"]] = r;
  for (const nlohmann::json& shown : data["grasps"]) {
    ASSERT_TRUE(shown["result"].is_object()) << shown["id"];
    EXPECT_EQ(shown["result"]["q1"], by_id[shown["id"]]["q1"]);
    EXPECT_EQ(shown["result"]["qows"], by_id[shown["id"]]["qows"]);
    EXPECT_EQ(shown["result"]["status"], by_id[shown["id"]]["status"]);
  }
  EXPECT_EQ(data["results"], "ellipsoid.results.jsonl");

  // The surface: the PLY's vertices, colours, intensities and faces.
  std::ifstream in(ply);
  std::string line;
  std::size_t vertex_count = 0, face_count = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string word, element;
    words >> word >> element;
    if (word == "element" && element == "vertex") words >> vertex_count;
    if (word == "element" && element == "face") words >> face_count;
  }
  const nlohmann::json& s = data["surface"];
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s["grasp"], "tripod");
  const auto positions = decodeArray<float>(s["vertices"]);
  const auto colours = decodeArray<unsigned char>(s["colors"]);
  const auto intensity = decodeArray<float>(s["intensity"]);
  const auto faces = decodeArray<std::uint32_t>(s["triangles"]);
  ASSERT_EQ(intensity.size(), vertex_count);
  ASSERT_EQ(positions.size(), 3 * vertex_count);
  ASSERT_EQ(colours.size(), 3 * vertex_count);
  ASSERT_EQ(faces.size(), 3 * face_count);
  double lo = 1e300, hi = -1e300;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream numbers(line);
    double x, y, z, intensity_value;
    int r, g, b;
    numbers >> x >> y >> z >> r >> g >> b >> intensity_value;
    EXPECT_EQ(positions[3 * v], static_cast<float>(x));
    EXPECT_EQ(positions[3 * v + 2], static_cast<float>(z));
    EXPECT_EQ(colours[3 * v + 1], g);
    EXPECT_EQ(intensity[v], static_cast<float>(intensity_value));
    lo = std::min(lo, intensity_value);
    hi = std::max(hi, intensity_value);
  }
  for (std::size_t f = 0; f < face_count; ++f) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream numbers(line);
    unsigned n, a, b, c;
    numbers >> n >> a >> b >> c;
    EXPECT_EQ(n, 3u);
    EXPECT_EQ(faces[3 * f], a);
    EXPECT_EQ(faces[3 * f + 2], c);
  }
  EXPECT_EQ(s["min"].get<double>(), lo);
  EXPECT_EQ(s["max"].get<double>(), hi);

  // Self-contained: the page script is in the page, nothing is loaded from elsewhere.
  EXPECT_NE(page.find("three.js " + data["three"].get<std::string>()), std::string::npos);
  EXPECT_FALSE(data["three"].get<std::string>().empty());
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_GT(page.size(), 100000u);  // the bundle (three.js) is inside
}

TEST(ViewCli, WithoutResultsTheGraspsHaveNoRecord) {
  const auto page_path = viewScratch() / "bare.html";
  const testing::CliRun run = view("--mesh " + kEllipsoid.string() + " --grasps " + kEllipsoidGrasps.string() +
                                   " --out " + page_path.string());
  SKIP_WITHOUT_VIEWER(run);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json data = pageData(readFile(page_path));
  EXPECT_EQ(data["grasps"].size(), 10u);
  for (const nlohmann::json& g : data["grasps"]) EXPECT_TRUE(g["result"].is_null());
  EXPECT_TRUE(data["results"].is_null());
  EXPECT_TRUE(data["surface"].is_null());
  EXPECT_TRUE(data["warnings"].empty());
}

TEST(ViewCli, MalformedLinesAreSkippedAndUnmatchedRecordsCounted) {
  const auto grasps = viewScratch() / "mixed.jsonl";
  // Line 2 is malformed; line 3 has a contact without a normal (snapped to the surface); line 4's
  // id holds markup that must not end the page's script.
  writeFile(grasps,
            "{\"id\": \"a\", \"contacts\": [{\"position\": [0.06, 0, 0], \"normal\": [1, 0, 0]}]}\n"
            "{\"id\": \"broken\", \"contacts\": [{\"position\": [0.06, 0]}]}\n"
            "{\"id\": \"b\", \"contacts\": [{\"position\": [0.07, 0.001, 0]}], \"friction\": 0.8}\n"
            "{\"id\": \"</script><b>x\", \"contacts\": [{\"position\": [0, 0.04, 0], \"normal\": [0, 1, 0]}]}\n");
  const auto results = viewScratch() / "mixed.results.jsonl";
  writeFile(results,
            "{\"id\": \"a\", \"q1\": 0.25, \"status\": \"ok\"}\n"
            "not json\n"
            "{\"id\": \"nobody\", \"q1\": 0.5}\n");
  const auto page_path = viewScratch() / "mixed.html";
  const testing::CliRun run = view("--mesh " + kEllipsoid.string() + " --grasps " + grasps.string() + " --results " +
                                   results.string() + " --out " + page_path.string());
  SKIP_WITHOUT_VIEWER(run);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("mixed.jsonl:2"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("mixed.results.jsonl:2: not JSON"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("1 result record(s) match no grasp id"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("2 grasp(s) have no result record"), std::string::npos) << run.err;
  const std::string page = readFile(page_path);
  const nlohmann::json data = pageData(page);
  ASSERT_EQ(data["grasps"].size(), 3u);
  EXPECT_EQ(data["grasps"][0]["result"]["q1"], 0.25);
  EXPECT_TRUE(data["grasps"][1]["result"].is_null());
  EXPECT_EQ(data["grasps"][1]["friction"], 0.8);
  // The contact without a normal is on the ellipsoid now, with the outward normal there.
  const nlohmann::json& snapped = data["grasps"][1]["contacts"][0];
  ASSERT_TRUE(snapped["normal"].is_array());
  EXPECT_GT(snapped["normal"][0].get<double>(), 0.9);
  EXPECT_NEAR(snapped["position"][0].get<double>(), 0.06, 1e-3);
  EXPECT_NEAR(snapped["snapped_distance"].get<double>(), 0.01, 1e-3);
  EXPECT_EQ(data["grasps"][2]["id"], "</script><b>x");
  EXPECT_EQ(page.find("</script><b>"), std::string::npos);
  EXPECT_EQ(data["warnings"].size(), 4u);
}

TEST(ViewCli, BadInputsGiveOneLineErrors) {
  const std::string mesh = " --mesh " + kEllipsoid.string();
  const std::string grasps = " --grasps " + kEllipsoidGrasps.string();
  const std::string out = " --out " + (viewScratch() / "bad.html").string();
  const testing::CliRun probe = view(mesh + grasps + out);
  SKIP_WITHOUT_VIEWER(probe);
  ASSERT_EQ(probe.exit_code, 0) << probe.err;

  struct Case {
    std::string arguments, message;
  };
  const auto truncated = viewScratch() / "truncated.ply";
  writeFile(truncated, "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                       "property double intensity\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 1\n1 0 0 1\n");
  const auto binary = viewScratch() / "binary.ply";
  writeFile(binary, "ply\nformat binary_little_endian 1.0\nelement vertex 0\nelement face 0\nend_header\n");
  const auto bad_index = viewScratch() / "bad_index.ply";
  writeFile(bad_index, "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                       "property double intensity\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 7\n");
  const auto colourless = viewScratch() / "colourless.ply";
  writeFile(colourless, "ply\nformat ascii 1.0\nelement vertex 0\nproperty double x\nproperty double y\nproperty double z\n"
                        "element face 0\nproperty list uchar int vertex_indices\nend_header\n");
  const std::vector<Case> cases = {
      {" --mesh " + (viewScratch() / "missing.off").string() + grasps + out, "missing.off"},
      {mesh + " --grasps " + (viewScratch() / "missing.jsonl").string() + out, "missing.jsonl"},
      {mesh + grasps + " --results " + (viewScratch() / "missing.results").string() + out, "missing.results: cannot open"},
      {mesh + grasps + " --surface " + (viewScratch() / "missing.ply").string() + out, "missing.ply: cannot open"},
      {mesh + grasps + " --surface " + truncated.string() + out, "truncated.ply: ends after 2 of 3 vertices"},
      {mesh + grasps + " --surface " + binary.string() + out, "binary.ply: only ASCII PLY"},
      {mesh + grasps + " --surface " + colourless.string() + out, "colourless.ply: the vertices have neither intensity"},
      {mesh + grasps + " --surface " + bad_index.string() + out, "bad_index.ply: face 0: bad vertex index"},
      {mesh + grasps + " --out " + (viewScratch() / "no-such-dir" / "x.html").string(), "cannot write the page"},
      {mesh + grasps + " --friction -1" + out, "friction"},
  };
  for (const Case& c : cases) {
    const testing::CliRun run = view(c.arguments);
    EXPECT_EQ(run.exit_code, 1) << c.arguments << "\n" << run.err;
    EXPECT_EQ(run.err.rfind("graspq: error: ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << "expected '" << c.message << "' in: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
}

}  // namespace
}  // namespace graspq
