// graspq bench: the timing experiment (Fig. 5) of Liu and Carpin's OWS paper (CASE 2015), every method
// side by side on the same force-closure grasps (sampled, or the user's own from a grasp file), and
// the object set-up against the paper's CH(OWS).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "commands.h"

namespace graspq::cli {

struct BenchArguments {
  MeshArguments mesh;
  int grasps = 100;
  int contacts = 4;
  /// A grasp file (as eval reads): time the methods on its force-closure grasps instead of sampled
  /// ones, each grasp with its own friction, cone edges, contact model and gamma when it sets them.
  std::string grasp_file;
  double friction = 0.5;
  int cone_edges = 8;
  std::string contact_model;  // comma-separated; empty: hard (and soft for a grasp file's jaw grasps)
  std::optional<double> torsional_friction;  // not given: the object's default
  std::string methods = "brute,ellipsoid-qhull,ellipsoid-partial,paper,support,qhull-q1,pqh";
  std::string ows_models = "vertex";  // comma-separated: each OWS method once per model
  std::string gws = "l1";  // every method's GWS norm; linf: the methods that compute it (default: brute,support,qhull-q1,support-q1)
  std::uint64_t seed = 1;
  int threads = 1;
  int repeat = 1;  // each method timed this many times on each grasp, the fastest kept
  std::string order = "grasp";  // grasp: methods interleaved grasp by grasp; method: each method over all grasps in a row
  std::string csv;
  std::string plot;
  std::string json;
  bool setup = true;
  double setup_timeout_s = 60.0;
  std::size_t setup_memory_mib = 8192;
  int max_candidates = 0;  // 0: 1000 per wanted grasp
  std::size_t max_facets = 200000;  // per grasp and method (EvaluationOptions::max_facets)
};

int runBench(const BenchArguments& arguments);

}  // namespace graspq::cli
