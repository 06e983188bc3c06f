// The evaluation layer: name tables, the force-closure rule written once, batch evaluation in
// parallel, grasp parameters against defaults, the one seeding scheme.
#include "graspq/grasp/evaluation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "graspq/metrics/force_closure.h"
#include "graspq/planning/plan.h"
#include "support/shapes.h"

namespace graspq {
namespace {

template <class Enum>
void expectRoundTrip(std::span<const NamedValue<Enum>> table, Enum (*parse)(std::string_view)) {
  ASSERT_FALSE(table.empty());
  for (const NamedValue<Enum>& row : table) {
    EXPECT_EQ(parse(row.name), row.value) << row.name;
    EXPECT_EQ(nameOf(table, row.value), row.name);
    for (const NamedValue<Enum>& other : table) {
      if (&other != &row) {
        EXPECT_NE(other.name, row.name) << "a name is spelt twice";
      }
    }
  }
}

TEST(NameTables, EveryNameParsesToItsValueAndBack) {
  expectRoundTrip(methodNames(), &parseMethod);
  expectRoundTrip(metricNames(), &parseMetric);
  expectRoundTrip(owsVerticesNames(), &parseOwsVertices);
  expectRoundTrip(coneConventionNames(), &parseConeConvention);
  EXPECT_EQ(toString(Method::kEllipsoidPartial), "ellipsoid-partial");
  EXPECT_EQ(toString(QualityStatus::kNotForceClosure), "not_force_closure");
  EXPECT_EQ(methodNames().front().value, Method::kSupport) << "fastest exact method first";
}

TEST(NameTables, UnknownNamesListTheKnownOnes) {
  try {
    parseMethod("quickhull");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown method 'quickhull' (available: support, pqh, paper, brute, ellipsoid-qhull, ellipsoid-partial)");
  }
  EXPECT_THROW(parseMetricList("q1,q2"), InputError);
  EXPECT_THROW(parseConeConvention("graspit"), InputError);
}

TEST(NameTables, MetricListsParseAndPrintInTableOrder) {
  const MetricSelection m = parseMetricList("qtws,q1");
  EXPECT_TRUE(m.q1 && m.qtws && !m.qows && !m.qellipsoid);
  EXPECT_EQ(metricList(m), "q1,qtws");
  EXPECT_EQ(metricList(methodMetrics(Method::kSupport), ", "), "q1, qows, qtws");
  EXPECT_TRUE(parseMetricList("").empty());
  GraspQuality q;
  for (const NamedValue<Metric>& metric : metricNames()) q.value(metric.value) = 1.0 + static_cast<int>(metric.value);
  EXPECT_EQ(q.q1, 1.0);
  EXPECT_EQ(q.qows, 2.0);
  EXPECT_EQ(q.qellipsoid, 3.0);
  EXPECT_EQ(q.qtws, 4.0);
}

TEST(ForceClosureRule, FullAndPartialHullsGiveTheSameVerdict) {
  // Seeded random grasps of 2 to 5 contacts on an ellipsoid: the rule on qhull's full hull and on
  // the partial hull decide force closure alike (and both say so for rank < 6).
  const GraspedObject object(testing::ellipsoid(2, 1.0, 0.7, 0.5));
  const SurfaceSampler sampler(object.mesh(), object.properties());
  PartialHull engine;
  int closure = 0, rank_deficient = 0;
  for (std::size_t i = 0; i < 300; ++i) {
    const int contacts = 2 + static_cast<int>(i % 4);
    const std::vector<Contact> grasp = sampleUniformGrasp(sampler, contacts, 17, i);
    const WrenchPoints gws = graspWrenchPoints(grasp, object.properties().center_of_mass, {0.5, 6}, object.properties().rho);
    const ClosureVerdict full = fullHullClosure(convexHull6(gws), 1e-10);
    const ClosureVerdict partial = partialHullClosure(engine, gws, {});
    ASSERT_NE(full.status, QualityStatus::kNumericalFailure) << full.message;
    ASSERT_NE(partial.status, QualityStatus::kNumericalFailure) << partial.message;
    EXPECT_EQ(full.status, partial.status) << "grasp " << i << ": " << full.message << " / " << partial.message;
    if (full.forceClosure()) {
      ++closure;
      EXPECT_GT(full.min_offset, 1e-10);
    } else {
      EXPECT_FALSE(full.message.empty());
    }
    if (contacts == 2) {
      EXPECT_EQ(full.status, QualityStatus::kNotForceClosure) << "two point contacts have rank < 6";
      ++rank_deficient;
    }
  }
  EXPECT_GT(closure, 20);
  EXPECT_EQ(rank_deficient, 75);
}

TEST(Evaluation, BatchIsInInputOrderAndIndependentOfThreads) {
  const GraspedObject object(testing::ellipsoid(2, 1.0, 0.7, 0.5));
  const SurfaceSampler sampler(object.mesh(), object.properties());
  std::vector<GraspSpec> grasps;
  for (std::size_t i = 0; i < 60; ++i) {
    GraspSpec grasp;
    grasp.id = std::to_string(i).insert(0, 1, 'g');  // "g" + ...: GCC 12 -Wrestrict false positive
    grasp.contacts = sampleUniformGrasp(sampler, 4, 5, i);
    if (i % 7 == 0) grasp.friction = 0.8;     // the grasp's own parameters override the defaults
    if (i % 11 == 0) grasp.cone_edges = 5;
    grasps.push_back(std::move(grasp));
  }
  grasps[13].contacts[2].normal = Eigen::Vector3d::Zero();  // invalid: its own error, nothing else lost
  const EvaluationOptions options = defaultEvaluationOptions();
  const std::vector<GraspEvaluation> one = evaluateGrasps(object, grasps, options, 1);
  const std::vector<GraspEvaluation> two = evaluateGrasps(object, grasps, options, 2);
  ASSERT_EQ(one.size(), grasps.size());
  ASSERT_EQ(two.size(), grasps.size());
  int closure = 0;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    EXPECT_EQ(one[i].id, grasps[i].id);
    EXPECT_EQ(two[i].id, grasps[i].id);
    if (i == 13) {
      EXPECT_FALSE(one[i].ok());
      EXPECT_EQ(one[i].error, "grasp g13: contact 2: contact normal has zero length");
      EXPECT_EQ(evaluationRecord(one[i], options.metrics).dump(),
                R"({"id":"g13","status":"error","message":"grasp g13: contact 2: contact normal has zero length"})");
      continue;
    }
    ASSERT_TRUE(one[i].ok()) << one[i].error;
    EXPECT_EQ(one[i].model.friction, grasps[i].friction.value_or(0.5));
    EXPECT_EQ(one[i].model.cone_edges, grasps[i].cone_edges.value_or(8));
    nlohmann::ordered_json a = evaluationRecord(one[i], options.metrics), b = evaluationRecord(two[i], options.metrics);
    a.erase("time_us");
    b.erase("time_us");
    EXPECT_EQ(a.dump(), b.dump());
    // The same as one grasp alone, and as the object's own evaluate with the resolved options.
    const GraspQuality alone = object.evaluate(grasps[i].contacts, resolveGraspOptions(grasps[i], options));
    EXPECT_EQ(alone.qows, one[i].quality.qows);
    EXPECT_EQ(alone.q1, one[i].quality.q1);
    closure += one[i].quality.force_closure ? 1 : 0;
  }
  EXPECT_GT(closure, 5);
  EXPECT_THROW(evaluateGrasps(object, grasps, options, -1), InputError);
}

TEST(Evaluation, ContactsWithoutNormalAreSnappedAndReported) {
  const GraspedObject object(testing::icosphere(2));
  GraspSpec grasp;
  grasp.id = "snap";
  grasp.contacts = {{{1.2, 0, 0}, Eigen::Vector3d::Zero()}, {{-1, 0, 0}, {-1, 0, 0}}, {{0, 1, 0}, {0, 1, 0}},
                    {{0, 0, -1.1}, Eigen::Vector3d::Zero()}};
  grasp.contacts_without_normal = {0, 3};
  const GraspEvaluation e = evaluateGrasp(object, grasp, defaultEvaluationOptions());
  ASSERT_EQ(e.snapped.size(), 2u);
  EXPECT_EQ(e.snapped[0].contact, 0u);
  EXPECT_NEAR(e.snapped[0].distance, 0.2, 1e-2);
  EXPECT_NEAR(e.contacts[0].normal.norm(), 1.0, 1e-12);
  EXPECT_TRUE(e.contacts[3].position.isApprox(e.snapped[1].position));
  const nlohmann::ordered_json record = evaluationRecord(e, defaultEvaluationOptions().metrics);
  ASSERT_TRUE(record.contains("snapped"));
  EXPECT_EQ(record["snapped"].size(), 2u);
}

TEST(Evaluation, OneSeedingSchemeForEverySampledGrasp) {
  const GraspedObject object(testing::icosphere(2));
  const SurfaceSampler sampler(object.mesh(), object.properties());
  // Sample i depends on (seed, i) alone, and is plan's candidate i.
  const std::vector<Contact> a = sampleUniformGrasp(sampler, 3, 9, 41);
  const std::vector<Contact> b = sampleUniformGrasp(sampler, 3, 9, 41);
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].position, b[k].position);
  EXPECT_NE(sampleUniformGrasp(sampler, 3, 9, 42)[0].position, a[0].position);
  EXPECT_NE(sampleUniformGrasp(sampler, 3, 10, 41)[0].position, a[0].position);
  std::mt19937_64 plan = candidateGenerator(9, 41), here = sampleGenerator(9, 41);
  EXPECT_EQ(plan(), here());
}

TEST(Evaluation, ObjectWarningsAreData) {
  TriangleMesh open = testing::icosphere(1);
  open.triangles.conservativeResize(open.triangles.rows() - 1, 3);  // one hole
  const GraspedObject object(std::move(open));
  const std::vector<std::string> warnings = objectWarnings(object, "hole.off");
  ASSERT_FALSE(warnings.empty());
  for (const std::string& w : warnings) EXPECT_EQ(w.rfind("hole.off: ", 0), 0u) << w;
  EXPECT_EQ(std::count_if(warnings.begin(), warnings.end(),
                          [](const std::string& w) { return w.rfind("hole.off: mesh is open (3 boundary", 0) == 0; }),
            1)
      << warnings.size() << " warnings, the first: " << warnings[0];
  EXPECT_TRUE(objectWarnings(GraspedObject(testing::icosphere(1)), "ball").empty());
}

}  // namespace
}  // namespace graspq
