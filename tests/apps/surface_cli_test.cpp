// graspq surface and graspq compare, run as a user runs them: the PLY file parses and agrees with
// the JSON, unadmitted directions are counted, bad inputs give one-line errors, compare's
// Kendall tau and pairs agree with the library on the values graspq eval prints.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/metrics/disturbance_surface.h"
#include "graspq/metrics/ranking.h"
#include "support/cli.h"
#include "support/files.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using testing::CliRun;
using testing::example;
using testing::graspq;

/// A directory of its own for this process's files (CTest runs tests in parallel processes).
const std::filesystem::path& surfaceScratch() {
  static const std::filesystem::path directory = testing::scratchDirectory("surface-cli");
  return directory;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const auto path = surfaceScratch() / name;
  std::ofstream(path) << text;
  return path.string();
}

/// An ASCII PLY file as graspq surface writes it.
struct Ply {
  std::size_t vertex_count = 0, face_count = 0;
  std::vector<std::string> properties;
  std::vector<std::array<double, 7>> vertices;  // x y z r g b intensity
  std::vector<std::array<int, 3>> faces;
};

Ply readPly(const std::string& path) {
  std::ifstream in(path);
  Ply ply;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ply");
  std::getline(in, line);
  EXPECT_EQ(line, "format ascii 1.0");
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string word, kind;
    words >> word;
    if (word == "element") {
      std::size_t count = 0;
      words >> kind >> count;
      (kind == "vertex" ? ply.vertex_count : ply.face_count) = count;
    } else if (word == "property") {
      ply.properties.push_back(line);
    } else {
      EXPECT_EQ(word, "comment") << line;
    }
  }
  for (std::size_t i = 0; i < ply.vertex_count && std::getline(in, line); ++i) {
    std::istringstream values(line);
    std::array<double, 7> v{};
    for (double& x : v) values >> x;
    EXPECT_FALSE(values.fail()) << line;
    ply.vertices.push_back(v);
  }
  for (std::size_t i = 0; i < ply.face_count && std::getline(in, line); ++i) {
    std::istringstream values(line);
    int n = 0;
    std::array<int, 3> f{};
    values >> n >> f[0] >> f[1] >> f[2];
    EXPECT_EQ(n, 3);
    ply.faces.push_back(f);
  }
  EXPECT_FALSE(std::getline(in, line)) << "trailing data: " << line;
  return ply;
}

class SurfaceCli : public testing::CliTest {};

TEST_F(SurfaceCli, WritesAPlyThatAgreesWithTheJson) {
  const std::string ply_path = (surfaceScratch() / "tripod.ply").string();
  const CliRun run = graspq("surface --mesh " + example("ellipsoid.off") + " --grasp " +
                            example("ellipsoid.grasps.jsonl") + " --id tripod --directions 642 --ply " + ply_path);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  for (const char* key : {"mesh",
                          "grasp",
                          "friction",
                          "cone_edges",
                          "cone",
                          "status",
                          "directions",
                          "unadmitted_directions",
                          "triangles",
                          "triangles_written",
                          "closed",
                          "volume",
                          "min",
                          "max",
                          "q1",
                          "q_ows",
                          "ows_edge_check",
                          "limiting_disturbance",
                          "gws_facets",
                          "ply",
                          "time_ms"}) {
    EXPECT_TRUE(out.contains(key)) << key;
  }
  EXPECT_EQ(out["status"], "ok");
  EXPECT_EQ(out["grasp"], "tripod");
  EXPECT_EQ(out["directions"], 642);
  EXPECT_EQ(out["unadmitted_directions"], 0);
  EXPECT_EQ(out["closed"], true);
  const Ply ply = readPly(ply_path);
  ASSERT_EQ(ply.vertex_count, 642u);
  ASSERT_EQ(ply.face_count, 1280u);
  ASSERT_EQ(ply.vertices.size(), 642u);
  ASSERT_EQ(ply.faces.size(), 1280u);
  ASSERT_EQ(ply.properties.size(), 8u);
  // Each vertex is I(u) u: its distance from the origin is its intensity, within [min, max].
  const double lo = out["min"]["intensity"], hi = out["max"]["intensity"];
  EXPECT_LT(lo, hi);
  for (const auto& v : ply.vertices) {
    EXPECT_NEAR(std::hypot(v[0], v[1], v[2]), v[6], 1e-12 * v[6]);
    EXPECT_GE(v[6], lo);
    EXPECT_LE(v[6], hi);
    for (int c = 3; c < 6; ++c) {
      EXPECT_GE(v[c], 0);
      EXPECT_LE(v[c], 255);
    }
  }
  // The volume of the JSON is that of the PLY's triangles (signed tetrahedra from the origin).
  double volume = 0.0;
  for (const auto& f : ply.faces) {
    for (int k : f) ASSERT_LT(static_cast<std::size_t>(k), ply.vertex_count);
    const auto p = [&](int k) { return Eigen::Vector3d(ply.vertices[k][0], ply.vertices[k][1], ply.vertices[k][2]); };
    volume += p(f[0]).dot(p(f[1]).cross(p(f[2]))) / 6.0;
  }
  EXPECT_NEAR(volume, out["volume"].get<double>(), 1e-9 * volume);
  EXPECT_GT(volume, 0.0);
  // Q_OWS (support method) and the check at the OWS edge directions.
  const GraspedObject object(loadMesh(example("ellipsoid.off")).mesh);
  const CliRun eval = graspq("eval --mesh " + example("ellipsoid.off") + " --grasps " +
                             example("ellipsoid.grasps.jsonl") + " --method brute");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  double brute_qows = 0.0;
  std::istringstream lines(eval.out);
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json record = nlohmann::json::parse(line);
    if (record["id"] == "tripod") brute_qows = record["qows"];
  }
  ASSERT_GT(brute_qows, 0.0);
  EXPECT_NEAR(out["q_ows"].get<double>(), brute_qows, 1e-9 * brute_qows);
  const nlohmann::json& check = out["ows_edge_check"];
  EXPECT_EQ(check["directions"], 642 * 8);
  EXPECT_NEAR(check["q_ows_own_edges"].get<double>(), brute_qows, 1e-9 * brute_qows);
  EXPECT_EQ(check["holds"], true);
  EXPECT_LE(check["min_intensity"].get<double>(), check["q_ows_own_edges"].get<double>());
  EXPECT_GE(check["min_intensity"].get<double>(), check["lower_bound"].get<double>());
  EXPECT_NEAR(out["limiting_disturbance"]["intensity"].get<double>(), brute_qows, 1e-9 * brute_qows);
  // The smallest I over the icosphere cannot be below min over E by more than the polyhedral
  // bound allows, and the limiting disturbance is a real mesh vertex.
  EXPECT_GE(lo, check["lower_bound"].get<double>() * (1 - 1e-9));
  const int vertex = out["limiting_disturbance"]["vertex"];
  ASSERT_LT(vertex, object.mesh().vertices.rows());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(out["limiting_disturbance"]["position"][k].get<double>(), object.mesh().vertices(vertex, k));
  }
}

TEST_F(SurfaceCli, CountsUnadmittedDirectionsAndLeavesThemOut) {
  // A box: its 26 vertex normal directions leave gaps between cones of half-angle atan(0.3).
  const TriangleMesh mesh = testing::box(0.05, 0.03, 0.02, 4);
  const std::string mesh_path = (surfaceScratch() / "box.off").string();
  testing::writeOff(mesh, mesh_path);
  const std::string grasp = writeFile("box-grasp.json", R"({
  "id": "box6", "friction": 0.3,
  "contacts": [
    {"position": [0.05, 0.009, 0.004], "normal": [1, 0, 0]},
    {"position": [0.02, -0.03, -0.01], "normal": [0, -1, 0]},
    {"position": [0.01, 0.003, 0.02], "normal": [0, 0, 1]},
    {"position": [-0.05, -0.009, -0.004], "normal": [-1, 0, 0]},
    {"position": [-0.02, 0.03, 0.01], "normal": [0, 1, 0]},
    {"position": [-0.01, -0.003, -0.02], "normal": [0, 0, -1]}]
})");
  for (const char* cone : {"polyhedral", "circular"}) {
    const std::string ply_path = (surfaceScratch() / "box.ply").string();
    const CliRun run = graspq("surface --mesh " + mesh_path + " --grasp " + grasp + " --directions 2562 --cone " +
                              cone + " --ply " + ply_path);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json out = nlohmann::json::parse(run.out);
    const std::size_t unadmitted = out["unadmitted_directions"];
    EXPECT_GT(unadmitted, 0u) << cone;
    EXPECT_EQ(out["admitted_directions"].get<std::size_t>() + unadmitted, 2562u);
    EXPECT_EQ(out["closed"], false);
    EXPECT_LT(out["triangles_written"].get<int>(), out["triangles"].get<int>());
    const Ply ply = readPly(ply_path);
    EXPECT_EQ(ply.vertex_count, 2562u - unadmitted);
    EXPECT_EQ(ply.face_count, out["triangles_written"].get<std::size_t>());
    // The same count from the library on the same mesh.
    const GraspedObject object(loadMesh(mesh_path).mesh);
    DisturbanceOptions options;
    options.cone = std::string(cone) == "circular" ? AdmissibleCone::kCircular : AdmissibleCone::kPolyhedral;
    const DisturbanceCones cones(object.mesh(), object.properties(), {0.3, 8}, options);
    const std::vector<Contact> contacts = {{{0.05, 0.009, 0.004}, {1, 0, 0}}, {{0.02, -0.03, -0.01}, {0, -1, 0}},
                                           {{0.01, 0.003, 0.02}, {0, 0, 1}},  {{-0.05, -0.009, -0.004}, {-1, 0, 0}},
                                           {{-0.02, 0.03, 0.01}, {0, 1, 0}},  {{-0.01, -0.003, -0.02}, {0, 0, -1}}};
    const DisturbanceResistance resistance(cones, contacts);
    ASSERT_TRUE(resistance.forceClosure()) << resistance.message();
    const DisturbanceSurface surface = disturbanceSurface(resistance, icosphereDirections(4));
    EXPECT_EQ(surface.unadmitted, unadmitted);
    EXPECT_NEAR(surface.volume, out["volume"].get<double>(), 1e-12 * std::abs(surface.volume));
  }
}

TEST_F(SurfaceCli, NotForceClosureWritesNoSurface) {
  const std::string ply_path = (surfaceScratch() / "pinch.ply").string();
  std::filesystem::remove(ply_path);
  const CliRun run = graspq("surface --mesh " + example("ellipsoid.off") + " --grasp " +
                            example("ellipsoid.grasps.jsonl") + " --id pinch --directions 162 --ply " + ply_path);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["status"], "not_force_closure");
  EXPECT_EQ(out["force_closure"], false);
  EXPECT_FALSE(out["message"].get<std::string>().empty());
  EXPECT_NE(run.err.find("no disturbance surface"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(ply_path));
}

TEST_F(SurfaceCli, ReadsOneGraspObjectsArraysAndTheFirstJsonLine) {
  // A pretty-printed object over several lines, an array, and JSON Lines' first line give the same
  // surface as picking the grasp by id.
  std::ifstream in(example("ellipsoid.grasps.jsonl"));
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);  // tripod
  const nlohmann::json tripod = nlohmann::json::parse(second);
  const std::string single = writeFile("tripod.json", tripod.dump(2));
  const std::string array =
      writeFile("array.json", nlohmann::json::array({nlohmann::json::parse(first), tripod}).dump());
  const std::string lines = writeFile("tripod-first.jsonl", second + "\n" + first + "\n");
  const std::string ply = (surfaceScratch() / "read.ply").string();
  std::vector<double> volumes;
  for (const std::string& arguments : {"--grasp " + single, "--grasp " + array + " --id tripod", "--grasp " + lines,
                                       "--grasp " + example("ellipsoid.grasps.jsonl") + " --id tripod"}) {
    const CliRun run =
        graspq("surface --mesh " + example("ellipsoid.off") + " --directions 162 --ply " + ply + " " + arguments);
    ASSERT_EQ(run.exit_code, 0) << arguments << ": " << run.err;
    const nlohmann::json out = nlohmann::json::parse(run.out);
    EXPECT_EQ(out["grasp"], "tripod");
    volumes.push_back(out["volume"]);
  }
  for (double v : volumes) EXPECT_EQ(v, volumes.front());

  // A contact without a normal is snapped to the surface, and the JSON says so.
  nlohmann::json unsnapped = tripod;
  unsnapped["contacts"][1].erase("normal");
  const CliRun run = graspq("surface --mesh " + example("ellipsoid.off") + " --directions 162 --ply " + ply +
                            " --grasp " + writeFile("unsnapped.json", unsnapped.dump()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  ASSERT_TRUE(out.contains("snapped")) << run.out;
  ASSERT_EQ(out["snapped"].size(), 1u);
  EXPECT_EQ(out["snapped"][0]["contact"], 1);
  EXPECT_LT(out["snapped"][0]["distance"].get<double>(), 1e-3);
}

TEST_F(SurfaceCli, BadInputsAreOneLineErrors) {
  const std::string mesh = example("ellipsoid.off");
  const std::string ply = (surfaceScratch() / "bad.ply").string();
  struct Case {
    std::string arguments;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"--grasp " + writeFile("garbage.json", "{not json\n"), "garbage.json:1: not valid JSON"},
      {"--grasp " + writeFile("nocontacts.json", R"({"id": "x", "friction": 0.5})"), "missing \"contacts\""},
      {"--grasp " + writeFile("badnormal.json", R"({"contacts": [{"position": [0,0,0], "normal": [0,0]}]})"),
       "\"normal\" must be an array of 3 numbers"},
      {"--grasp " + writeFile("empty.json", ""), "holds no grasp"},
      {"--grasp " + (surfaceScratch() / "missing.json").string(), "cannot open grasp file"},
      {"--grasp " + example("ellipsoid.grasps.jsonl") + " --id nosuch", "no grasp with id 'nosuch'"},
      {"--grasp " + example("ellipsoid.grasps.jsonl") + " --directions 100", "12, 42, 162, 642, 2562, 10242"},
      {"--grasp " + example("ellipsoid.grasps.jsonl") + " --friction -1",
       "friction coefficient must be finite and > 0"},
  };
  for (const Case& c : cases) {
    const CliRun run = graspq("surface --mesh " + mesh + " --ply " + ply + " " + c.arguments);
    EXPECT_EQ(run.exit_code, 1) << c.arguments;
    EXPECT_EQ(run.err.rfind("graspq: error: ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.arguments << " -> " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
}

TEST_F(SurfaceCli, CompareAgreesWithEvalAndTheLibrary) {
  const std::string mesh = example("ellipsoid.off");
  // Sampled grasps: the same seed gives the same output, and the values are those graspq eval
  // gives for the grasps compare reports.
  const std::string arguments = "compare --mesh " + mesh + " --sample 60 --seed 1 --top-pairs 3";
  const CliRun run = graspq(arguments);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(graspq(arguments).out, run.out);
  const nlohmann::json out = nlohmann::json::parse(run.out);
  for (const char* key : {"mesh", "sample", "grasps", "force_closure", "not_force_closure", "kendall_tau_b", "pairs",
                          "concordant", "discordant", "ties_q1", "ties_qows", "ties_both", "top_pairs"}) {
    EXPECT_TRUE(out.contains(key)) << key;
  }
  EXPECT_EQ(out["grasps"], 60);
  const std::size_t n = out["force_closure"];
  EXPECT_EQ(out["pairs"].get<std::size_t>(), n * (n - 1) / 2);
  const double tau = out["kendall_tau_b"];
  EXPECT_GE(tau, -1.0);
  EXPECT_LE(tau, 1.0);
  const double n0 = out["pairs"], n1 = out["ties_q1"], n2 = out["ties_qows"];
  EXPECT_NEAR(tau,
              (out["concordant"].get<double>() - out["discordant"].get<double>()) / std::sqrt((n0 - n1) * (n0 - n2)),
              1e-12);
  ASSERT_EQ(out["top_pairs"].size(), 3u);
  std::string pair_grasps;
  double previous = 1e300;
  for (const nlohmann::json& pair : out["top_pairs"]) {
    const nlohmann::json& a = pair["preferred_by_q1"];
    const nlohmann::json& b = pair["preferred_by_qows"];
    EXPECT_GT(a["q1"].get<double>(), b["q1"].get<double>());
    EXPECT_LT(a["qows"].get<double>(), b["qows"].get<double>());
    EXPECT_NEAR(pair["discordance"].get<double>(),
                std::sqrt(std::log(a["q1"].get<double>() / b["q1"].get<double>()) *
                          std::log(b["qows"].get<double>() / a["qows"].get<double>())),
                1e-12);
    EXPECT_LE(pair["discordance"].get<double>(), previous);
    previous = pair["discordance"];
    for (const nlohmann::json* g : {&a, &b}) {
      EXPECT_NEAR((*g)["largest_disturbance"].get<double>(), (*g)["qows"].get<double>(),
                  1e-9 * (*g)["qows"].get<double>());
      EXPECT_TRUE((*g)["limiting_disturbance"].contains("vertex"));
      pair_grasps += (*g)["grasp"].dump() + "\n";
    }
  }
  // Feed the grasps of the pairs back to graspq eval (the brute reference).
  const std::string file = writeFile("pairs.jsonl", pair_grasps);
  const CliRun eval = graspq("eval --mesh " + mesh + " --grasps " + file + " --method brute");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  std::istringstream lines(eval.out);
  std::size_t k = 0;
  for (std::string line; std::getline(lines, line); ++k) {
    const nlohmann::json record = nlohmann::json::parse(line);
    const nlohmann::json& g = out["top_pairs"][k / 2][k % 2 == 0 ? "preferred_by_q1" : "preferred_by_qows"];
    EXPECT_EQ(record["id"], g["id"]);
    EXPECT_NEAR(record["q1"].get<double>(), g["q1"].get<double>(), 1e-9 * g["q1"].get<double>());
    EXPECT_NEAR(record["qows"].get<double>(), g["qows"].get<double>(), 1e-9 * g["qows"].get<double>());
  }
  EXPECT_EQ(k, 6u);

  // On a grasp file: tau from the values graspq eval prints, by the library.
  const CliRun from_file = graspq("compare --mesh " + mesh + " --grasps " + example("ellipsoid.grasps.jsonl"));
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  const nlohmann::json file_out = nlohmann::json::parse(from_file.out);
  const CliRun values = graspq("eval --mesh " + mesh + " --grasps " + example("ellipsoid.grasps.jsonl"));
  std::vector<double> q1, qows;
  std::istringstream records(values.out);
  for (std::string line; std::getline(records, line);) {
    const nlohmann::json record = nlohmann::json::parse(line);
    if (record["force_closure"] == true) {
      q1.push_back(record["q1"]);
      qows.push_back(record["qows"]);
    }
  }
  EXPECT_EQ(file_out["force_closure"].get<std::size_t>(), q1.size());
  EXPECT_DOUBLE_EQ(file_out["kendall_tau_b"].get<double>(), kendallTau(q1, qows).tau_b);

  const CliRun table = graspq(arguments + " --format table");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("Kendall tau-b (Q1 vs Q_OWS): "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("most discordant pairs"), std::string::npos) << table.out;
}

TEST_F(SurfaceCli, CompareRefusesAmbiguousInputAndCountsMalformedLines) {
  const std::string mesh = example("ellipsoid.off");
  CliRun run = graspq("compare --mesh " + mesh);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("either --grasps FILE or --sample N"), std::string::npos) << run.err;
  run = graspq("compare --mesh " + mesh + " --sample 5 --grasps " + example("ellipsoid.grasps.jsonl"));
  EXPECT_NE(run.exit_code, 0);
  std::ifstream in(example("ellipsoid.grasps.jsonl"));
  std::stringstream text;
  text << in.rdbuf() << "{broken\n";
  run = graspq("compare --mesh " + mesh + " --grasps " + writeFile("broken.jsonl", text.str()));
  EXPECT_EQ(run.exit_code, 2) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["malformed"], 1);
  EXPECT_EQ(out["grasps"], 11);
  EXPECT_NE(run.err.find("broken.jsonl:11: not valid JSON"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace graspq
