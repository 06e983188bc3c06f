// Every exact method equals `brute` (and agrees on force closure) on seeded random grasps: the
// fast slice of the exactness sweep (tests/soak/soak_main.cpp runs the whole one).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <random>

#include "graspq/grasp/evaluation.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/surface_sampling.h"
#include "support/evaluation.h"
#include "support/grasp_sweep.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using testing::relativeDifference;

struct Sweep {
  int grasps = 0, force_closure = 0;
  std::map<std::string, long> facets_built;  // summed over force-closure grasps, per method
  long full_hull_facets = 0;                 // brute's full hull, summed likewise
};

/// Runs `count` random grasps on `object`: every method in `methods` against brute.
Sweep sweep(const GraspedObject& object, int count, std::uint64_t seed, const std::vector<std::string>& methods,
            int max_contacts = 6) {
  std::mt19937_64 random(seed);
  const SurfaceSampler sampler(object.mesh(), object.properties());
  const int edges[] = {4, 6, 8, 16};
  const double frictions[] = {0.2, 0.5, 1.0};
  Sweep result;
  for (int g = 0; g < count; ++g) {
    const int n = 2 + static_cast<int>(random() % static_cast<unsigned>(max_contacts - 1));
    FrictionModel model{frictions[random() % 3], edges[random() % 4]};
    if (n > 4 && model.cone_edges == 16) model.cone_edges = 8;  // keeps brute's full hull small
    // One grasp in four is made degenerate in one of the ways of support/grasp_sweep.h.
    const auto degeneracy = random() % 4 ? testing::Degeneracy::kNone
                                         : static_cast<testing::Degeneracy>(1 + random() % 5);
    const std::vector<Contact> contacts = testing::sweepGrasp(sampler, n, degeneracy, random);
    EvaluationOptions options;
    options.method = Method::kBrute;
    const GraspQuality reference = object.evaluate(contacts, ::graspq::testing::withModel(options, model));
    ++result.grasps;
    if (reference.force_closure) {
      ++result.force_closure;
      result.full_hull_facets += reference.full_hull_facets;
    }
    for (const std::string& method : methods) {
      SCOPED_TRACE(method + " grasp " + std::to_string(g) + " (" + std::string(testing::toString(degeneracy)) +
                   ") n=" + std::to_string(n) + " d=" +
                   std::to_string(model.cone_edges) + " mu=" + std::to_string(model.friction));
      options.method = parseMethod(method);
      options.metrics = methodMetrics(parseMethod(method));
      options.metrics.qtws = false;
      const GraspQuality q = object.evaluate(contacts, ::graspq::testing::withModel(options, model));
      EXPECT_EQ(q.force_closure, reference.force_closure) << q.message << " / " << reference.message;
      EXPECT_EQ(toString(q.method), method);
      if (q.force_closure != reference.force_closure) continue;
      if (!reference.force_closure) {
        EXPECT_EQ(q.q1, 0.0);
        EXPECT_EQ(q.qows, 0.0);
        continue;
      }
      EXPECT_EQ(q.status, QualityStatus::kOk) << q.message;
      if (options.metrics.q1) {
        EXPECT_LE(relativeDifference(q.q1, reference.q1), 1e-9) << q.q1 << " vs " << reference.q1;
      }
      if (options.metrics.qows) {
        EXPECT_LE(relativeDifference(q.qows, reference.qows), 1e-9) << q.qows << " vs " << reference.qows;
      }
      result.facets_built[method] += q.facets_built;
    }
  }
  // The early stop must show: in sum, the partial methods build fewer facets than the full hull
  // has (a single grasp may create more, since deleted facets count too).
  for (const auto& [method, facets] : result.facets_built) {
    EXPECT_LT(facets, result.full_hull_facets) << method << " built more facets than the full hulls have";
  }
  return result;
}

const std::vector<std::string> kExactMethods = {"support", "pqh", "paper"};

TEST(MethodsAgreement, GeneratedShapes) {
  int force_closure = 0;
  force_closure += sweep(GraspedObject(testing::ellipsoid(3, 1.0, 0.6, 0.4)), 150, 1, kExactMethods).force_closure;
  force_closure += sweep(GraspedObject(testing::box(0.5, 0.3, 0.2, 4)), 150, 2, kExactMethods).force_closure;
  EXPECT_GE(force_closure, 60) << "too few force-closure grasps to mean anything";
}

TEST(MethodsAgreement, DataMeshes) {
  int force_closure = 0;
  std::uint64_t seed = 10;
  for (const char* name : {"elephant.off", "bunny.off", "mushroom.off", "knot1.off", "gearwheel.stl"}) {
    SCOPED_TRACE(name);
    const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / name).mesh);
    force_closure += sweep(object, 60, seed++, kExactMethods).force_closure;
  }
  EXPECT_GE(force_closure, 60);
}

// The held-out convex shapes (data/heldout/) and their symmetric grasps, each grasp with its own
// friction and cone edges where it sets them: support (Q_OWS and Q1) and pqh (Q1) equal brute.
// Symmetric grasps on round and flat objects are where near-ties in the hull and in the support
// queries are everywhere.
TEST(MethodsAgreement, HeldOutShapesAndTheirSymmetricGrasps) {
  int force_closure = 0, grasps = 0;
  for (const char* name : {"soap", "can", "capsule", "geosphere", "frustum", "hexprism", "bipyramid", "tilted-ellipsoid"}) {
    SCOPED_TRACE(name);
    const std::filesystem::path folder = testing::dataDir() / "heldout";
    const GraspedObject object(loadMesh(folder / (std::string(name) + ".off")).mesh);
    for (const GraspLine& line : readGraspFile(folder / (std::string(name) + ".grasps.jsonl"))) {
      ASSERT_TRUE(line.grasp) << line.error;
      SCOPED_TRACE(line.grasp->id);
      ++grasps;
      EvaluationOptions options;
      options.method = Method::kBrute;
      const GraspEvaluation reference = evaluateGrasp(object, *line.grasp, options);
      ASSERT_TRUE(reference.ok()) << reference.error;
      EXPECT_TRUE(reference.warnings.empty()) << reference.warnings.front();
      if (reference.quality.force_closure) ++force_closure;
      for (const Method method : {Method::kSupport, Method::kPqh}) {
        options.method = method;
        options.metrics = methodMetrics(method);
        options.metrics.qtws = false;
        const GraspQuality q = evaluateGrasp(object, *line.grasp, options).quality;
        EXPECT_EQ(q.force_closure, reference.quality.force_closure) << toString(method);
        if (!q.force_closure || !reference.quality.force_closure) continue;
        EXPECT_LE(relativeDifference(q.q1, reference.quality.q1), 1e-9) << toString(method);
        if (options.metrics.qows) {
          EXPECT_LE(relativeDifference(q.qows, reference.quality.qows), 1e-9) << toString(method);
        }
      }
    }
  }
  EXPECT_EQ(grasps, 72);
  EXPECT_GE(force_closure, 60);
}

// The paper's own vertex set, V(CH(OWS)) by qhull, gives the same value as all OWS points.
TEST(MethodsAgreement, PaperWithHullVerticesOnASmallMesh) {
  const GraspedObject object(testing::icosphere(1));  // 42 vertices, 336 OWS points at d = 8
  std::mt19937_64 random(5);
  const std::vector<testing::ReferenceGrasp> grasps =
      testing::forceClosureGrasps(object, FrictionModel{0.5, 8}, 4, 10, 100, random);
  for (const auto& [contacts, reference] : grasps) {
    EvaluationOptions options;
    options.method = Method::kPaper;
    options.metrics = methodMetrics(Method::kPaper);
    options.ows_vertices = OwsVertices::kHull;
    const GraspQuality q = object.evaluate(contacts, ::graspq::testing::withModel(options, FrictionModel{0.5, 8}));
    EXPECT_LE(relativeDifference(q.qows, reference.qows), 1e-9);
  }
  EXPECT_EQ(grasps.size(), 10u);
  const GraspedObject fresh(testing::icosphere(1));
  const ObjectWrenchSpace& ows = fresh.objectWrenchSpace({0.5, 8}, fresh.properties().rho);
  EXPECT_THROW(ows.hullVertices(1), InputError) << "refused over the memory budget";
  const OwsHullVertices& hull = ows.hullVertices(std::size_t{1} << 30);
  ASSERT_TRUE(hull.ok()) << hull.message;
  const std::size_t vertices = hull.indices.size();
  EXPECT_GT(vertices, 0u);
  EXPECT_LE(vertices, 336u);
  EXPECT_EQ(hull.points.rows(), static_cast<Eigen::Index>(vertices));
}

TEST(MethodsAgreement, OwsHullFailureIsAStatusWithQhullsMessage) {
  // Points in a 5-dimensional subspace: qhull cannot build CH(OWS). That is a numerical outcome
  // of the set, reported (and kept) as a status, not thrown as an input error.
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal;
  WrenchPoints flat(40, 6);
  for (Eigen::Index i = 0; i < flat.rows(); ++i) {
    for (int k = 0; k < 5; ++k) flat(i, k) = normal(random);
    flat(i, 5) = 0.0;
  }
  const ObjectWrenchSpace ows(flat);
  const OwsHullVertices& hull = ows.hullVertices(std::size_t{1} << 30);
  EXPECT_FALSE(hull.ok());
  EXPECT_FALSE(hull.message.empty());
  EXPECT_TRUE(hull.indices.empty());
  EXPECT_EQ(&ows.hullVertices(std::size_t{1} << 30), &hull) << "the failure is kept, not recomputed";
}

TEST(MethodsAgreement, EllipsoidAndTaskWrenchSpaceMethods) {
  const GraspedObject object(testing::ellipsoid(2, 1.0, 0.7, 0.5));
  auto tws = std::make_shared<WrenchPoints>(4, 6);
  *tws << 0, 0, -1, 0, 0, 0,  //
      0.3, 0, -0.8, 0, 0.1, 0, //
      0, 0.2, 0.1, 0.05, 0, 0, //
      -0.1, -0.1, 0.5, 0, 0, 0.2;
  std::mt19937_64 random(6);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 12; ++trial) {
    const std::vector<Contact> contacts = testing::randomContacts(object.mesh(), 4, random);
    EvaluationOptions options;
    options.task_wrenches = tws;
    options.method = Method::kBrute;
    options.metrics = {.q1 = true, .qows = true, .qellipsoid = false, .qtws = true};
    const GraspQuality brute = object.evaluate(contacts, ::graspq::testing::withModel(options, FrictionModel{0.5, 8}));
    if (!brute.force_closure) continue;
    options.method = Method::kSupport;
    const GraspQuality support = object.evaluate(contacts, ::graspq::testing::withModel(options, FrictionModel{0.5, 8}));
    EXPECT_LE(relativeDifference(support.qtws, brute.qtws), 1e-9);
    EXPECT_GT(brute.qtws, 0.0);
    options.metrics = {.q1 = false, .qows = false, .qellipsoid = true, .qtws = false};
    options.method = Method::kEllipsoidQhull;
    const GraspQuality full = object.evaluate(contacts, ::graspq::testing::withModel(options, FrictionModel{0.5, 8}));
    options.method = Method::kEllipsoidPartial;
    const GraspQuality partial = object.evaluate(contacts, ::graspq::testing::withModel(options, FrictionModel{0.5, 8}));
    ASSERT_TRUE(full.force_closure && partial.force_closure);
    EXPECT_LE(relativeDifference(full.qellipsoid, partial.qellipsoid), 1e-9);
    EXPECT_GT(full.qellipsoid, 0.0);
    EXPECT_LE(full.qellipsoid, brute.qows * (1 + 1e-12)) << "the ellipsoid encloses the OWS";
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

TEST(MethodsAgreement, OptionsAreValidated) {
  EvaluationOptions options;
  options.method = Method::kPqh;
  options.metrics = {.q1 = true, .qows = true};
  try {
    validateEvaluationOptions(options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "method 'pqh' does not compute qows (it computes q1, msv, isotropy)");
  }
  options.method = Method::kSupport;
  options.metrics = {.q1 = false, .qows = false, .qellipsoid = false, .qtws = true};
  EXPECT_THROW(validateEvaluationOptions(options), InputError);  // qtws without --tws
}

}  // namespace
}  // namespace graspq
