// Per-grasp work limits (EvaluationOptions::max_points, max_facets, time_limit_ms): a grasp past
// one gets its own status, every other grasp of the batch is evaluated as without limits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "graspq/grasp/evaluation.h"
#include "graspq/hull/partial_hull.h"
#include "graspq/mesh/load_mesh.h"
#include "support/paths.h"

namespace graspq {
namespace {

const std::vector<Method> kAllMethods = {Method::kSupport, Method::kPqh,   Method::kPaper,
                                         Method::kBrute,   Method::kEllipsoidQhull, Method::kEllipsoidPartial};

const GraspedObject& ellipsoid() {
  static const LoadedObject object = loadObject(testing::sourceDir() / "examples" / "ellipsoid.off");
  return *object.object;
}

/// `n` contacts on the example's 6 x 4 x 3 cm ellipsoid, spread over it, with outward normals.
GraspSpec ellipsoidGrasp(const std::string& id, int n, std::optional<int> cone_edges = std::nullopt) {
  GraspSpec grasp;
  grasp.id = id;
  const double a = 0.06, b = 0.04, c = 0.03;
  for (int i = 0; i < n; ++i) {
    // a spiral of latitudes and longitudes from pole to pole
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d u(r * std::cos(phi), r * std::sin(phi), z);
    const Eigen::Vector3d p(a * u.x(), b * u.y(), c * u.z());
    const Eigen::Vector3d normal = Eigen::Vector3d(p.x() / (a * a), p.y() / (b * b), p.z() / (c * c)).normalized();
    grasp.contacts.push_back({p, normal});
  }
  grasp.cone_edges = cone_edges;
  return grasp;
}

EvaluationOptions optionsOf(Method method) { return defaultEvaluationOptions(method); }

TEST(WorkLimits, StatusNamesAreInTheTable) {
  EXPECT_EQ(toString(QualityStatus::kLimitExceeded), "limit_exceeded");
  EXPECT_EQ(toString(QualityStatus::kTimeLimit), "time_limit");
}

TEST(WorkLimits, PointsAreCountedByContactModel) {
  // 4 soft contacts at d = 8 make 64 GWS points, 4 frictionless ones 4: max_points = 40 stops the
  // first alone, and a hard grasp of 32 points passes.
  const GraspSpec grasp = ellipsoidGrasp("g", 4);
  EvaluationOptions options = optionsOf(Method::kSupport);
  options.max_points = 40;
  EXPECT_NE(ellipsoid().evaluate(grasp.contacts, options).status, QualityStatus::kLimitExceeded);
  options.friction.contact = ContactModel::kSoft;
  const GraspQuality soft = ellipsoid().evaluate(grasp.contacts, options);
  EXPECT_EQ(soft.status, QualityStatus::kLimitExceeded);
  EXPECT_NE(soft.message.find("64 points"), std::string::npos) << soft.message;
  options.friction.contact = ContactModel::kFrictionless;
  options.max_points = 4;
  EXPECT_NE(ellipsoid().evaluate(grasp.contacts, options).status, QualityStatus::kLimitExceeded);
}

TEST(WorkLimits, AnObjectWrenchSpaceOverTheMemoryBudgetIsOneGraspsStatus) {
  // The OWS of d = 64 is 8 times that of d = 8: a budget between the two refuses the grasp that
  // asks for d = 64 alone, before its OWS is built, for every method that needs the OWS.
  const GraspedObject& object = ellipsoid();
  FrictionModel small, big;
  big.cone_edges = 64;
  ASSERT_EQ(object.owsBytesBound(big, OwsModel::kVertex), 8 * object.owsBytesBound(small, OwsModel::kVertex));
  const std::vector<GraspSpec> batch = {ellipsoidGrasp("d8", 4), ellipsoidGrasp("d64", 4, 64), ellipsoidGrasp("d8 again", 4)};
  for (const Method method : {Method::kSupport, Method::kPaper, Method::kBrute, Method::kEllipsoidPartial}) {
    SCOPED_TRACE(toString(method));
    EvaluationOptions options = optionsOf(method);
    options.memory_budget_bytes = 2 * object.owsBytesBound(small, OwsModel::kVertex);
    const std::vector<GraspEvaluation> results = evaluateGrasps(object, batch, options, 2);
    ASSERT_EQ(results.size(), 3u);
    EXPECT_EQ(results[0].quality.status, QualityStatus::kOk) << results[0].quality.message;
    EXPECT_EQ(results[1].quality.status, QualityStatus::kLimitExceeded);
    EXPECT_NE(results[1].quality.message.find("more than the memory budget"), std::string::npos)
        << results[1].quality.message;
    EXPECT_NE(results[1].quality.message.find("--memory-budget"), std::string::npos);
    EXPECT_EQ(results[2].quality.status, QualityStatus::kOk);
  }
  // Q1 needs no OWS: the budget does not apply to it.
  EvaluationOptions q1 = optionsOf(Method::kPqh);
  q1.memory_budget_bytes = 1;
  EXPECT_EQ(evaluateGrasps(object, {batch.data() + 1, 1}, q1, 1)[0].quality.status, QualityStatus::kOk);
}

TEST(WorkLimits, TooManyPointsIsOneGraspsStatusForEveryMethod) {
  // 4 x 8 = 32 points pass max_points = 100; 4 x 64 = 256 do not.
  const std::vector<GraspSpec> batch = {ellipsoidGrasp("small", 4), ellipsoidGrasp("big", 4, 64),
                                        ellipsoidGrasp("small again", 4)};
  for (const Method method : kAllMethods) {
    SCOPED_TRACE(toString(method));
    EvaluationOptions options = optionsOf(method);
    const std::vector<GraspEvaluation> free = evaluateGrasps(ellipsoid(), {batch.data(), 1}, options, 1);
    ASSERT_EQ(free[0].quality.status, QualityStatus::kOk) << free[0].quality.message;
    options.max_points = 100;
    const std::vector<GraspEvaluation> results = evaluateGrasps(ellipsoid(), batch, options, 2);
    ASSERT_EQ(results.size(), 3u);
    EXPECT_EQ(results[1].quality.status, QualityStatus::kLimitExceeded);
    EXPECT_FALSE(results[1].quality.force_closure);
    EXPECT_NE(results[1].quality.message.find("256 points (4 contacts, 64 cone edges)"), std::string::npos)
        << results[1].quality.message;
    EXPECT_NE(results[1].quality.message.find("--max-points"), std::string::npos) << results[1].quality.message;
    for (const std::size_t i : {0u, 2u}) {
      EXPECT_EQ(results[i].quality.status, QualityStatus::kOk) << results[i].quality.message;
      EXPECT_EQ(results[i].quality.q1, free[0].quality.q1);
      EXPECT_EQ(results[i].quality.value(Metric::kQows), free[0].quality.value(Metric::kQows));
      EXPECT_EQ(results[i].quality.qellipsoid, free[0].quality.qellipsoid);
    }
  }
}

TEST(WorkLimits, TooManyFacetsIsOneGraspsStatusForEveryMethod) {
  for (const Method method : kAllMethods) {
    SCOPED_TRACE(toString(method));
    const bool qhull = method == Method::kBrute || method == Method::kEllipsoidQhull;
    // qhull's full hull of these 4 contacts: about 1,000 facets at d = 8, 5,600 at d = 16; the
    // partial hull builds 440 to 770 at d = 8 and 1,040 to 1,550 at d = 256.
    const GraspSpec small = ellipsoidGrasp("small", 4);
    const GraspSpec big = ellipsoidGrasp("big", 4, qhull ? 16 : 256);
    EvaluationOptions options = optionsOf(method);
    options.max_facets = qhull ? 2500 : 950;
    const GraspSpec batch[] = {small, big, small};
    const std::vector<GraspEvaluation> results = evaluateGrasps(ellipsoid(), batch, options, 1);
    EXPECT_EQ(results[0].quality.status, QualityStatus::kOk) << results[0].quality.message;
    EXPECT_LT(results[0].quality.facets_built, options.max_facets);
    EXPECT_EQ(results[1].quality.status, QualityStatus::kLimitExceeded) << results[1].quality.message;
    EXPECT_EQ(results[1].quality.q1, 0.0);
    EXPECT_NE(results[1].quality.message.find("--max-facets"), std::string::npos) << results[1].quality.message;
    EXPECT_EQ(results[2].quality.status, QualityStatus::kOk) << results[2].quality.message;
    EXPECT_EQ(results[2].quality.q1, results[0].quality.q1);
    // Raised, the same grasp is evaluated.
    options.max_facets = kDefaultMaxFacets;
    if (!qhull) {
      const GraspEvaluation raised = evaluateGrasp(ellipsoid(), big, options);
      EXPECT_EQ(raised.quality.status, QualityStatus::kOk) << raised.quality.message;
      EXPECT_GT(raised.quality.facets_built, 950u);
    }
  }
}

TEST(WorkLimits, TimeLimitStopsEveryMethodAndNotTheGraspsThatNeedNoHull) {
  // A 1 ns budget: every method is past it at its first check; a two-contact grasp (rank < 6)
  // is decided before any hull is grown.
  const GraspSpec pinch = ellipsoidGrasp("pinch", 2);
  const GraspSpec grasp = ellipsoidGrasp("grasp", 6, 32);
  for (const Method method : kAllMethods) {
    SCOPED_TRACE(toString(method));
    EvaluationOptions options = optionsOf(method);
    options.time_limit_ms = 1e-6;
    const GraspSpec batch[] = {pinch, grasp};
    const std::vector<GraspEvaluation> results = evaluateGrasps(ellipsoid(), batch, options, 1);
    EXPECT_EQ(results[0].quality.status, QualityStatus::kNotForceClosure) << results[0].quality.message;
    EXPECT_EQ(results[1].quality.status, QualityStatus::kTimeLimit) << results[1].quality.message;
    EXPECT_NE(results[1].quality.message.find("--time-limit-ms"), std::string::npos) << results[1].quality.message;
    EXPECT_FALSE(results[1].quality.force_closure);
    // 0: no limit.
    options.time_limit_ms = 0.0;
    EXPECT_EQ(evaluateGrasp(ellipsoid(), ellipsoidGrasp("small", 4), options).quality.status, QualityStatus::kOk);
  }
}

TEST(WorkLimits, SixteenContactsAtD4096GetTheirOwnRecord) {
  // 16 x 4096 = 65,536 GWS points: past the default max_points, one record of its own.
  const GraspSpec huge = ellipsoidGrasp("huge", 16, 4096);
  const GraspSpec small = ellipsoidGrasp("small", 4);
  EvaluationOptions options = optionsOf(Method::kSupport);
  options.metrics = MetricSelection::only(Metric::kQ1);
  const GraspSpec batch[] = {small, huge, small};
  std::vector<GraspEvaluation> results = evaluateGrasps(ellipsoid(), batch, options, 1);
  ASSERT_EQ(results.size(), 3u);
  EXPECT_TRUE(results[1].ok()) << results[1].error;
  EXPECT_EQ(results[1].quality.status, QualityStatus::kLimitExceeded);
  EXPECT_NE(results[1].quality.message.find("65536 points"), std::string::npos) << results[1].quality.message;
  EXPECT_EQ(results[0].quality.status, QualityStatus::kOk);
  EXPECT_EQ(results[2].quality.status, QualityStatus::kOk);
  // With max_points raised past the partial hull's 65,535, the partial-hull methods fall back to
  // qhull, within the facet limit.
  options.max_points = 70000;
  options.max_facets = 2000;
  for (const Method method : {Method::kSupport, Method::kPqh}) {
    options.method = method;
    const GraspEvaluation e = evaluateGrasp(ellipsoid(), huge, options);
    EXPECT_EQ(e.quality.status, QualityStatus::kLimitExceeded) << e.quality.message;
    EXPECT_NE(e.quality.message.find("more than the partial hull's 65535"), std::string::npos) << e.quality.message;
    EXPECT_EQ(e.quality.method, method);
  }
}

TEST(WorkLimits, PartialHullPastItsPointLimitIsAStatusNotAnException) {
  PartialHull hull;
  WrenchPoints points = WrenchPoints::Random(static_cast<Eigen::Index>(PartialHull::kMaxPoints) + 1, 6);
  EXPECT_EQ(hull.reset(points), PartialHullStatus::kPointLimit);
  EXPECT_NE(hull.message().find("at most 65535"), std::string::npos) << hull.message();
  EXPECT_EQ(hull.aliveFacetCount(), 0u);
  // and usable again
  EXPECT_EQ(hull.reset(WrenchPoints::Random(40, 6)), PartialHullStatus::kOk);
}

TEST(WorkLimits, PartialHullStopsAtItsFacetAndTimeLimits) {
  const WrenchPoints points = WrenchPoints::Random(300, 6);
  PartialHullOptions options;
  options.max_facets_built = 100;
  PartialHull hull(options);
  ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
  EXPECT_EQ(hull.growToCompletion(), PartialHullStatus::kFacetLimit);
  EXPECT_LE(hull.facetsBuilt(), 100u);
  options = {};
  options.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  hull.setOptions(options);
  ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
  EXPECT_EQ(hull.growToCompletion(), PartialHullStatus::kTimeLimit);
}

TEST(WorkLimits, QhullStopsAtItsFacetLimit) {
  const WrenchPoints points = WrenchPoints::Random(150, 6);
  ConvexHullOptions options;
  const ConvexHull full = convexHull6(points, options);
  ASSERT_EQ(full.status, ConvexHullStatus::kOk) << full.message;
  ASSERT_GT(full.facetCount(), 2000u);
  options.max_facets = 1000;
  const ConvexHull stopped = convexHull6(points, options);
  EXPECT_EQ(stopped.status, ConvexHullStatus::kFacetLimit) << stopped.message;
  EXPECT_EQ(stopped.facetCount(), 0u);
  options.max_facets = 0;
  options.deadline = std::chrono::steady_clock::now();
  EXPECT_EQ(convexHull6(points, options).status, ConvexHullStatus::kTimeLimit);
  // A limit not reached changes nothing.
  options.deadline = std::chrono::steady_clock::time_point::max();
  options.max_facets = 100 * full.facetCount();
  const ConvexHull same = convexHull6(points, options);
  ASSERT_EQ(same.status, ConvexHullStatus::kOk) << same.message;
  EXPECT_EQ(same.facetCount(), full.facetCount());
  EXPECT_EQ(same.offsets.minCoeff(), full.offsets.minCoeff());
}

TEST(WorkLimits, FrictionAndConeEdgeBoundsAreSharedByEveryFrontEnd) {
  EvaluationOptions options = optionsOf(Method::kSupport);
  for (const double mu : {0.0, -1.0, 1e6 * (1 + 1e-15), 1e155, std::nan("")}) {
    options.friction.friction = mu;
    EXPECT_THROW(validateEvaluationOptions(options), InputError) << mu;
  }
  options.friction.friction = 1e6;
  EXPECT_NO_THROW(validateEvaluationOptions(options));
  for (const int d : {2, 4097, 1000000}) {
    options.friction.cone_edges = d;
    EXPECT_THROW(validateEvaluationOptions(options), InputError) << d;
  }
  options.friction.cone_edges = 4096;
  EXPECT_NO_THROW(validateEvaluationOptions(options));
  options = optionsOf(Method::kSupport);
  options.max_facets = 0;
  EXPECT_THROW(validateEvaluationOptions(options), InputError);
  options = optionsOf(Method::kSupport);
  options.time_limit_ms = -1.0;
  EXPECT_THROW(validateEvaluationOptions(options), InputError);
}

TEST(WorkLimits, TheLargestFrictionGivesEveryMethodAnAnswer) {
  // mu = 1e6, the bound: cones are nearly half-spaces. No method may throw where others answer.
  const GraspSpec grasp = ellipsoidGrasp("g", 4);
  std::vector<bool> closure;
  for (const Method method : kAllMethods) {
    SCOPED_TRACE(toString(method));
    EvaluationOptions options = optionsOf(method);
    options.friction.friction = 1e6;
    GraspEvaluation e;
    ASSERT_NO_THROW(e = evaluateGrasp(ellipsoid(), grasp, options));
    EXPECT_TRUE(e.quality.status == QualityStatus::kOk || e.quality.status == QualityStatus::kNotForceClosure ||
                e.quality.status == QualityStatus::kNumericalFailure)
        << e.quality.status << ": " << e.quality.message;
    if (e.quality.status != QualityStatus::kNumericalFailure) closure.push_back(e.quality.force_closure);
  }
  for (std::size_t i = 1; i < closure.size(); ++i) EXPECT_EQ(closure[i], closure[0]);
}

}  // namespace
}  // namespace graspq
