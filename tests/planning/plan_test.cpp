// Grasp planning: candidate drawing, the parallel loop, the bounded ranking, stopping.
#include "graspq/planning/plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "graspq/mesh/load_mesh.h"
#include "support/evaluation.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

PlanOptions options(int contacts, std::size_t samples, std::size_t top, int threads) {
  PlanOptions o;
  o.contacts = contacts;
  o.samples = samples;
  o.top = top;
  o.threads = threads;
  o.seed = 42;
  return o;
}

double valueOf(const GraspQuality& q, RankingMetric metric) { return metric == RankingMetric::kQ1 ? q.q1 : q.qows; }

/// The ranking computed the slow way: draw and evaluate every candidate in order on this
/// thread, keep every force-closure result, sort by (value desc, index asc), take the first K.
std::vector<std::pair<double, std::size_t>> referenceTop(const GraspedObject& object, const PlanOptions& o) {
  const CandidateDrawer drawer(object, o);
  const EvaluationOptions evaluation = planEvaluationOptions(o.friction);
  std::vector<std::pair<double, std::size_t>> all;
  for (std::size_t i = 0; i < o.samples; ++i) {
    const Candidate c = drawer.draw(i);
    if (c.rejection != CandidateRejection::kNone) continue;
    const GraspQuality q = object.evaluate(c.contacts, ::graspq::testing::withModel(evaluation, o.friction));
    if (q.status == QualityStatus::kOk) all.emplace_back(valueOf(q, o.metric), i);
  }
  std::sort(all.begin(), all.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  if (all.size() > o.top) all.resize(o.top);
  return all;
}

void expectSameRanking(const PlanResult& a, const PlanResult& b) {
  ASSERT_EQ(a.ranking.size(), b.ranking.size());
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_EQ(a.force_closure, b.force_closure);
  EXPECT_EQ(a.not_force_closure, b.not_force_closure);
  EXPECT_EQ(a.rejected_too_close, b.rejected_too_close);
  for (std::size_t r = 0; r < a.ranking.size(); ++r) {
    const PlannedGrasp &x = a.ranking[r], &y = b.ranking[r];
    EXPECT_EQ(x.candidate, y.candidate) << "rank " << r;
    EXPECT_EQ(x.quality.q1, y.quality.q1);
    EXPECT_EQ(x.quality.qows, y.quality.qows);
    EXPECT_EQ(x.quality.facets_built, y.quality.facets_built);
    ASSERT_EQ(x.contacts.size(), y.contacts.size());
    for (std::size_t k = 0; k < x.contacts.size(); ++k) {
      EXPECT_EQ(x.contacts[k].position, y.contacts[k].position);
      EXPECT_EQ(x.contacts[k].normal, y.contacts[k].normal);
    }
  }
}

TEST(Plan, CandidateGeneratorsDependOnSeedAndIndexOnly) {
  EXPECT_EQ(candidateGenerator(1, 7)(), candidateGenerator(1, 7)());
  EXPECT_NE(candidateGenerator(1, 7)(), candidateGenerator(1, 8)());
  EXPECT_NE(candidateGenerator(1, 7)(), candidateGenerator(2, 7)());
  // The high halves count too.
  EXPECT_NE(candidateGenerator(1, 7)(), candidateGenerator(1 + (std::uint64_t{1} << 32), 7)());
  EXPECT_NE(candidateGenerator(1, 7)(), candidateGenerator(1, 7 + (std::size_t{1} << 32))());
}

TEST(Plan, UniformCandidatesLieOnTheSurfaceWithFaceNormals) {
  const GraspedObject object(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  const CandidateDrawer drawer(object, options(4, 1, 1, 1));
  const SurfaceLocator& locator = object.surfaceLocator();
  for (std::size_t i = 0; i < 200; ++i) {
    const Candidate c = drawer.draw(i);
    ASSERT_EQ(c.contacts.size(), 4u);
    EXPECT_EQ(c.rejection, CandidateRejection::kNone);
    for (const Contact& contact : c.contacts) {
      const ClosestPoint closest = locator.closest(contact.position);
      EXPECT_LT(closest.distance, 1e-15);
      EXPECT_NEAR(closest.point.normal.dot(contact.normal), 1.0, 1e-12);
    }
    // The same index draws the same grasp.
    const Candidate again = drawer.draw(i);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(c.contacts[k].position, again.contacts[k].position);
  }
}

TEST(Plan, AntipodalContactsAreAcrossTheObjectInsideTheFrictionCone) {
  const GraspedObject object(testing::ellipsoid(3, 0.06, 0.04, 0.03));
  for (int n : {2, 3}) {
    PlanOptions o = options(n, 1, 1, 1);
    o.sampler = ContactSampler::kAntipodal;
    const CandidateDrawer drawer(object, o);
    const double cone_half_angle = std::atan(o.friction.friction);
    for (std::size_t i = 0; i < 200; ++i) {
      const Candidate c = drawer.draw(i);
      ASSERT_EQ(c.rejection, CandidateRejection::kNone) << i;  // a closed convex shape: every ray leaves it
      ASSERT_EQ(c.contacts.size(), static_cast<std::size_t>(n));
      const Contact& first = c.contacts[0];
      for (int k = 1; k < n; ++k) {
        const Contact& other = c.contacts[static_cast<std::size_t>(k)];
        EXPECT_LT(object.surfaceLocator().closest(other.position).distance, 1e-12);
        const Eigen::Vector3d chord = other.position - first.position;
        // Across: at least the smallest width of the ellipsoid's inscribed polyhedron, roughly.
        EXPECT_GT(chord.norm(), 0.03);
        const double angle = std::acos(std::clamp(chord.normalized().dot(-first.normal), -1.0, 1.0));
        EXPECT_LE(angle, cone_half_angle + 1e-9);
        // Where the ray leaves a convex body the outward normal points along it.
        EXPECT_GT(other.normal.dot(chord), 0.0);
      }
    }
  }
}

TEST(Plan, BadOptionsAreInputErrors) {
  const auto refused = [](auto change) {
    PlanOptions o = options(4, 10, 3, 1);
    change(o);
    return [o] { validatePlanOptions(o); };
  };
  EXPECT_THROW(refused([](PlanOptions& o) { o.contacts = 0; })(), InputError);
  EXPECT_THROW(refused([](PlanOptions& o) { o.samples = 0; })(), InputError);
  EXPECT_THROW(refused([](PlanOptions& o) { o.top = 0; })(), InputError);
  EXPECT_THROW(refused([](PlanOptions& o) { o.threads = -1; })(), InputError);
  EXPECT_THROW(refused([](PlanOptions& o) { o.min_separation = -0.1; })(), InputError);
  EXPECT_THROW(refused([](PlanOptions& o) { o.min_separation = std::nan(""); })(), InputError);
  EXPECT_THROW(refused([](PlanOptions& o) { o.friction.friction = 0.0; })(), InputError);
  EXPECT_THROW(refused([](PlanOptions& o) { o.friction.cone_edges = 2; })(), InputError);
  EXPECT_THROW(refused([](PlanOptions& o) { o.sampler = ContactSampler::kAntipodal; })(), InputError);  // n = 4
  EXPECT_THROW(refused([](PlanOptions& o) {
                 o.sampler = ContactSampler::kAntipodal;
                 o.contacts = 1;
               })(),
               InputError);
  EXPECT_NO_THROW(refused([](PlanOptions& o) {
    o.sampler = ContactSampler::kAntipodal;
    o.contacts = 3;
  })());
  EXPECT_THROW(parseRankingMetric("q2"), InputError);
  EXPECT_THROW(parseContactSampler("gaussian"), InputError);
  EXPECT_EQ(parseRankingMetric("q1"), RankingMetric::kQ1);
  EXPECT_EQ(parseContactSampler("antipodal"), ContactSampler::kAntipodal);
}

TEST(Plan, RankingIsTheTopKOfEveryCandidateEvaluatedInOrder) {
  const GraspedObject object(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  for (RankingMetric metric : {RankingMetric::kQows, RankingMetric::kQ1}) {
    PlanOptions o = options(4, 400, 7, 2);
    o.metric = metric;
    const PlanResult result = planGrasps(object, o);
    const auto expected = referenceTop(object, o);
    ASSERT_EQ(expected.size(), 7u);  // about 1 in 7 random 4-contact grasps is force closure
    ASSERT_EQ(result.ranking.size(), expected.size());
    for (std::size_t r = 0; r < expected.size(); ++r) {
      EXPECT_EQ(result.ranking[r].candidate, expected[r].second) << "rank " << r;
      EXPECT_EQ(valueOf(result.ranking[r].quality, metric), expected[r].first);
      EXPECT_TRUE(result.ranking[r].quality.force_closure);
      EXPECT_EQ(result.ranking[r].quality.method, Method::kSupport);
    }
    EXPECT_EQ(result.candidates, 400u);
    EXPECT_EQ(result.evaluated, 400u);
    EXPECT_EQ(result.force_closure + result.not_force_closure + result.failed, result.evaluated);
    EXPECT_FALSE(result.stopped);
  }
}

TEST(Plan, SameOutputForOneAndTwoThreadsAndRunToRun) {
  const GraspedObject object(testing::ellipsoid(3, 0.06, 0.04, 0.03));
  for (ContactSampler sampler : {ContactSampler::kUniform, ContactSampler::kAntipodal}) {
    PlanOptions o = options(3, 300, 10, 1);
    o.sampler = sampler;
    const PlanResult one = planGrasps(object, o);
    o.threads = 2;
    const PlanResult two = planGrasps(object, o);
    const PlanResult two_again = planGrasps(object, o);
    EXPECT_EQ(one.threads, 1);
    EXPECT_EQ(two.threads, 2);
    ASSERT_FALSE(one.ranking.empty());
    expectSameRanking(one, two);
    expectSameRanking(two, two_again);
  }
}

TEST(Plan, TwentyThousandCandidatesKeepFive) {
  const GraspedObject object(testing::box(0.06, 0.04, 0.03, 1));  // 8 vertices: cheap grasps
  const PlanOptions o = options(4, 20000, 5, 2);
  PlanProgress progress;
  const PlanResult result = planGrasps(object, o, nullptr, &progress);
  EXPECT_EQ(result.candidates, 20000u);
  EXPECT_EQ(progress.candidates.load(), 20000u);
  EXPECT_EQ(progress.force_closure.load(), result.force_closure);
  EXPECT_GT(result.force_closure, 1000u);
  ASSERT_EQ(result.ranking.size(), 5u);
  // The five are the best five of all 20000 (values only kept by the reference, in the test).
  const auto expected = referenceTop(object, o);
  for (std::size_t r = 0; r < 5; ++r) {
    EXPECT_EQ(result.ranking[r].candidate, expected[r].second);
    EXPECT_EQ(result.ranking[r].quality.qows, expected[r].first);
  }
}

TEST(Plan, MinSeparationRejectsCloseContactsAndIsCounted) {
  const GraspedObject object(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  PlanOptions o = options(4, 300, 50, 2);
  o.min_separation = 0.04;
  const PlanResult result = planGrasps(object, o);
  EXPECT_GT(result.rejected_too_close, 0u);
  EXPECT_EQ(result.evaluated + result.rejected_too_close, result.candidates);
  ASSERT_FALSE(result.ranking.empty());
  for (const PlannedGrasp& g : result.ranking) {
    for (std::size_t i = 0; i < g.contacts.size(); ++i) {
      for (std::size_t j = i + 1; j < g.contacts.size(); ++j) {
        EXPECT_GE((g.contacts[i].position - g.contacts[j].position).norm(), o.min_separation);
      }
    }
  }
  // Without the check nothing is rejected and some kept grasps have contacts closer than that.
  o.min_separation = 0.0;
  const PlanResult all = planGrasps(object, o);
  EXPECT_EQ(all.rejected_too_close, 0u);
  EXPECT_EQ(all.evaluated, all.candidates);
  const auto closest_pair = [](const PlannedGrasp& g) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < g.contacts.size(); ++i) {
      for (std::size_t j = i + 1; j < g.contacts.size(); ++j)
        best = std::min(best, (g.contacts[i].position - g.contacts[j].position).norm());
    }
    return best;
  };
  EXPECT_TRUE(std::any_of(all.ranking.begin(), all.ranking.end(),
                          [&](const PlannedGrasp& g) { return closest_pair(g) < 0.04; }));
  // Larger than the object: every candidate is rejected, nothing is evaluated.
  o.min_separation = 1.0;
  const PlanResult none = planGrasps(object, o);
  EXPECT_EQ(none.rejected_too_close, 300u);
  EXPECT_EQ(none.evaluated, 0u);
  EXPECT_TRUE(none.ranking.empty());
}

TEST(Plan, StopRequestEndsTheRunWithTheRankingSoFar) {
  const GraspedObject object(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  const PlanOptions o = options(4, 10'000'000, 5, 2);
  // Stopped before it starts: nothing drawn.
  const std::atomic<bool> already{true};
  const PlanResult nothing = planGrasps(object, o, &already);
  EXPECT_TRUE(nothing.stopped);
  EXPECT_EQ(nothing.candidates, 0u);
  EXPECT_TRUE(nothing.ranking.empty());
  // Stopped by a watcher once some force-closure grasps were found.
  std::atomic<bool> stop{false};
  PlanProgress progress;
  std::thread watcher([&] {
    while (progress.force_closure.load() < 20) std::this_thread::yield();
    stop.store(true);
  });
  const PlanResult partial = planGrasps(object, o, &stop, &progress);
  watcher.join();
  EXPECT_TRUE(partial.stopped);
  EXPECT_LT(partial.candidates, o.samples);
  EXPECT_GE(partial.force_closure, 20u);
  ASSERT_EQ(partial.ranking.size(), 5u);
  for (std::size_t r = 1; r < partial.ranking.size(); ++r) {
    EXPECT_GE(partial.ranking[r - 1].quality.qows, partial.ranking[r].quality.qows);
  }
}

TEST(Plan, DataMeshesGiveForceClosureGraspsWithBothSamplers) {
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "elephant.off").mesh);
  PlanOptions o = options(3, 60, 5, 2);
  o.sampler = ContactSampler::kAntipodal;
  const PlanResult antipodal = planGrasps(object, o);
  o.sampler = ContactSampler::kUniform;
  const PlanResult uniform = planGrasps(object, o);
  EXPECT_FALSE(antipodal.ranking.empty());
  EXPECT_FALSE(uniform.ranking.empty());
  // The antipodal bias is the point of the sampler: far more of its candidates are force closure.
  EXPECT_GT(antipodal.force_closure, 2 * uniform.force_closure);
}

}  // namespace
}  // namespace graspq
