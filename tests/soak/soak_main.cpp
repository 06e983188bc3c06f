// graspq_soak: every exact method against `brute` on many seeded random grasps across real meshes
// (the exactness sweep: every exact method against brute force on random and degenerate grasps). Not part of the test suite (a fast slice of it is:
// tests/metrics/methods_agreement_test.cpp); run it by hand, its last numbers go to the notes.
//
//   graspq_soak [--grasps N] [--seed S] [--meshes DIR] [--methods pqh,support,...] [mesh files...]
//
// For each grasp: n in 2..6 contacts uniform by area with face normals, d in {4, 6, 8, 16},
// mu in {0.2, 0.5, 1.0}, both metrics. Reports agreement on force closure, the largest relative
// difference per method and metric, facets built, and every disagreement (exit code 1 if any).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <random>

#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/surface_sampling.h"
#include "support/evaluation.h"
#include "support/grasp_sweep.h"

using namespace graspq;

namespace {

using graspq::testing::relativeDifference;

struct MethodStats {
  std::size_t grasps = 0, force_closure = 0, fc_disagreements = 0, value_disagreements = 0, failures = 0;
  double worst_q1 = 0.0, worst_qows = 0.0;
  double facets = 0.0, brute_facets = 0.0;  // summed over force-closure grasps
  double seconds = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspq_soak: exact methods against brute force on seeded random grasps"};
  std::size_t grasps = 10000;
  std::uint64_t seed = 1;
  std::string methods_text = "pqh,support,paper";
  std::vector<std::string> meshes;
  double tolerance = 1e-9;
  app.add_option("--grasps", grasps, "grasps in all, spread over the meshes")->default_val(10000);
  app.add_option("--seed", seed, "random seed")->default_val(1);
  app.add_option("--methods", methods_text, "comma-separated methods to check against brute")->default_val(methods_text);
  app.add_option("--tolerance", tolerance, "relative tolerance")->default_val(1e-9);
  app.add_option("meshes", meshes, "mesh files")->required();
  CLI11_PARSE(app, argc, argv);

  std::vector<std::string> methods;
  for (std::size_t start = 0; start <= methods_text.size();) {
    const std::size_t comma = std::min(methods_text.find(',', start), methods_text.size());
    methods.push_back(methods_text.substr(start, comma - start));
    start = comma + 1;
  }
  std::map<std::string, MethodStats> stats;
  std::mt19937_64 random(seed);
  const int edges[] = {4, 6, 8, 16};
  const double frictions[] = {0.2, 0.5, 1.0};
  std::size_t done = 0;
  std::map<testing::Degeneracy, std::size_t> degenerate;
  const auto start_time = std::chrono::steady_clock::now();
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const GraspedObject object(loadMesh(meshes[m], {.strict_stl = false}).mesh);
    const SurfaceSampler sampler(object.mesh(), object.properties());
    const std::size_t share = grasps / meshes.size() + (m < grasps % meshes.size() ? 1 : 0);
    for (std::size_t g = 0; g < share; ++g, ++done) {
      const int n = 2 + static_cast<int>(random() % 5);
      const FrictionModel model{frictions[random() % 3], edges[random() % 4]};
      // One grasp in four is made degenerate in one of the ways of support/grasp_sweep.h.
      const auto degeneracy = random() % 4 ? testing::Degeneracy::kNone
                                           : static_cast<testing::Degeneracy>(1 + random() % 5);
      const std::vector<Contact> contacts = testing::sweepGrasp(sampler, n, degeneracy, random);
      ++degenerate[degeneracy];
      object.objectWrenchSpace(model, object.properties().rho).supportIndex();  // set-up, not timed
      EvaluationOptions options;
      options.method = Method::kBrute;
      options.metrics = methodMetrics(Method::kBrute);
      options.metrics.qtws = false;
      const GraspQuality reference = object.evaluate(contacts, ::graspq::testing::withModel(options, model));
      for (const std::string& method : methods) {
        options.method = parseMethod(method);
        options.metrics = methodMetrics(parseMethod(method));  // pqh computes only q1, paper only qows
        options.metrics.qtws = false;
        MethodStats& s = stats[method];
        const auto t0 = std::chrono::steady_clock::now();
        const GraspQuality q = object.evaluate(contacts, ::graspq::testing::withModel(options, model));
        s.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++s.grasps;
        if (q.status == QualityStatus::kNumericalFailure) ++s.failures;
        if (q.force_closure != reference.force_closure) {
          ++s.fc_disagreements;
          std::printf("DISAGREE force closure: %s mesh %s grasp %zu (%s) n=%d d=%d mu=%g: brute %d (%s) vs %d (%s)\n",
                      method.c_str(), meshes[m].c_str(), g, std::string(testing::toString(degeneracy)).c_str(), n,
                      model.cone_edges, model.friction, reference.force_closure, std::string(toString(reference.status)).c_str(), q.force_closure,
                      q.message.c_str());
          continue;
        }
        if (!q.force_closure) continue;
        ++s.force_closure;
        s.facets += static_cast<double>(q.facets_built);
        s.brute_facets += static_cast<double>(reference.full_hull_facets);
        const double d1 = options.metrics.q1 ? relativeDifference(q.q1, reference.q1) : 0.0;
        const double dows = options.metrics.qows ? relativeDifference(q.qows, reference.qows) : 0.0;
        s.worst_q1 = std::max(s.worst_q1, d1);
        s.worst_qows = std::max(s.worst_qows, dows);
        if (d1 > tolerance || dows > tolerance) {
          ++s.value_disagreements;
          std::printf("DISAGREE value: %s mesh %s grasp %zu n=%d d=%d mu=%g: q1 %.17g vs %.17g, qows %.17g vs %.17g\n",
                      method.c_str(), meshes[m].c_str(), g, n, model.cone_edges, model.friction, q.q1, reference.q1,
                      q.qows, reference.qows);
        }
      }
      if (done % 500 == 0) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
        std::fprintf(stderr, "soak: %zu/%zu grasps, %.0f s\n", done, grasps, elapsed);
      }
    }
  }
  std::printf("\ngrasps by kind:");
  for (const auto& [kind, count] : degenerate) std::printf(" %s %zu;", std::string(testing::toString(kind)).c_str(), count);
  std::printf("\n");
  bool ok = true;
  std::printf("\n%-10s %8s %8s %6s %6s %8s %12s %12s %10s %10s\n", "method", "grasps", "fc", "fc!=", "val!=", "numfail",
              "worst q1", "worst qows", "facets", "brute");
  for (const auto& [method, s] : stats) {
    std::printf("%-10s %8zu %8zu %6zu %6zu %8zu %12.3g %12.3g %10.1f %10.1f\n", method.c_str(), s.grasps,
                s.force_closure, s.fc_disagreements, s.value_disagreements, s.failures, s.worst_q1, s.worst_qows,
                s.force_closure ? s.facets / static_cast<double>(s.force_closure) : 0.0,
                s.force_closure ? s.brute_facets / static_cast<double>(s.force_closure) : 0.0);
    ok = ok && s.fc_disagreements == 0 && s.value_disagreements == 0;
  }
  return ok ? 0 : 1;
}
