// Robust quality (graspq/grasp/robust.h): zero sigmas reproduce the nominal evaluation bit for
// bit, thread counts give identical results, and the statistics agree exactly with a slow
// reference that perturbs each grasp itself from the same draws and calls evaluateGrasp().
#include "graspq/grasp/robust.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "support/evaluation.h"
#include "support/shapes.h"

namespace graspq {
namespace {

/// A few force-closure grasps and one that is not, on `object`.
std::vector<GraspSpec> someGrasps(const GraspedObject& object, int wanted, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::vector<GraspSpec> grasps;
  const FrictionModel model;
  for (const testing::ReferenceGrasp& g : testing::forceClosureGrasps(object, model, 4, wanted, 400, random)) {
    GraspSpec spec;
    spec.id = std::to_string(grasps.size()).insert(0, 1, 'g');  // GCC 12 -Wrestrict false positive on "g" + ...
    spec.contacts = g.contacts;
    grasps.push_back(spec);
  }
  GraspSpec pinch;  // two contacts: never force closure
  pinch.id = "pinch";
  pinch.contacts = {grasps.front().contacts[0], grasps.front().contacts[1]};
  grasps.push_back(pinch);
  return grasps;
}

/// The record without its times (which wander from run to run).
nlohmann::ordered_json withoutTimes(nlohmann::ordered_json record) {
  record.erase("time_us");
  if (record.contains("robust")) record["robust"].erase("time_us");
  return record;
}

EvaluationOptions allMetrics() {
  EvaluationOptions options;  // support: q1, qows
  options.metrics.msv = options.metrics.isotropy = true;
  return options;
}

TEST(Robust, ZeroSigmasGiveExactlyTheNominalValuesWithStdZero) {
  const GraspedObject object(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  const std::vector<GraspSpec> grasps = someGrasps(object, 3, 7);
  ASSERT_GE(grasps.size(), 3u);
  RobustOptions robust;
  robust.samples = 7;
  const EvaluationOptions options = allMetrics();
  const std::vector<RobustEvaluation> results = evaluateRobust(object, grasps, options, robust, 1);
  ASSERT_EQ(results.size(), grasps.size());
  for (const RobustEvaluation& r : results) {
    ASSERT_TRUE(r.nominal.ok()) << r.nominal.error;
    EXPECT_EQ(r.evaluated, 7u);
    EXPECT_EQ(r.errors, 0u);
    EXPECT_EQ(r.pForceClosure(), r.nominal.quality.force_closure ? 1.0 : 0.0) << r.nominal.id;
    const nlohmann::ordered_json record = robustRecord(r, options.metrics);
    for (const NamedValue<Metric>& m : metricNames()) {
      if (!options.metrics.has(m.value)) continue;
      const double nominal = r.nominal.quality.value(m.value);
      const nlohmann::ordered_json& s = record["robust"][std::string(m.name)];
      // Bit for bit: EXPECT_EQ on doubles, not a tolerance.
      EXPECT_EQ(s["mean"].get<double>(), nominal) << r.nominal.id << " " << m.name;
      EXPECT_EQ(s["std"].get<double>(), 0.0) << r.nominal.id << " " << m.name;
      EXPECT_EQ(s["p5"].get<double>(), nominal);
      EXPECT_EQ(s["p50"].get<double>(), nominal);
      EXPECT_EQ(record[std::string(m.name)].get<double>(), nominal) << "the nominal record is eval's";
    }
  }
  // The nominal part is the eval record.
  const std::vector<GraspEvaluation> eval = evaluateGrasps(object, grasps, options, 1);
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    nlohmann::ordered_json robust_record = withoutTimes(robustRecord(results[g], options.metrics));
    robust_record.erase("robust");
    EXPECT_EQ(robust_record, withoutTimes(evaluationRecord(eval[g], options.metrics)));
  }
}

RobustOptions noisy(std::size_t samples) {
  RobustOptions robust;
  robust.samples = samples;
  robust.sigma_position = 0.003;
  robust.sigma_rotation_deg = 5.0;
  robust.sigma_friction = 0.1;
  robust.sigma_normal_deg = 3.0;
  robust.seed = 11;
  return robust;
}

TEST(Robust, OneAndTwoThreadsGiveIdenticalRecords) {
  const GraspedObject object(testing::ellipsoid(2, 0.05, 0.04, 0.035));
  const std::vector<GraspSpec> grasps = someGrasps(object, 3, 3);
  const EvaluationOptions options = allMetrics();
  const std::vector<RobustEvaluation> one = evaluateRobust(object, grasps, options, noisy(12), 1);
  const std::vector<RobustEvaluation> two = evaluateRobust(object, grasps, options, noisy(12), 2);
  ASSERT_EQ(one.size(), two.size());
  bool spread = false;
  for (std::size_t g = 0; g < one.size(); ++g) {
    const nlohmann::ordered_json a = withoutTimes(robustRecord(one[g], options.metrics));
    EXPECT_EQ(a, withoutTimes(robustRecord(two[g], options.metrics)));
    spread = spread || a["robust"]["q1"]["std"].get<double>() > 0.0;
  }
  EXPECT_TRUE(spread) << "the perturbations changed nothing: the test would not see a thread-order bug";
}

TEST(Robust, TheDrawsOfASampleDependOnSeedGraspAndSampleAlone) {
  const RobustOptions robust = noisy(50);
  const GraspPerturbation a = drawPerturbation(robust, 3, 17, 4);
  RobustOptions more = robust;
  more.samples = 100;
  const GraspPerturbation b = drawPerturbation(more, 3, 17, 4);
  EXPECT_EQ(a.axis, b.axis);
  EXPECT_EQ(a.angle, b.angle);
  EXPECT_EQ(a.translation, b.translation);
  EXPECT_EQ(a.normal_tilt, b.normal_tilt);
  EXPECT_NE(a.angle, drawPerturbation(robust, 4, 17, 4).angle);
  EXPECT_NE(a.angle, drawPerturbation(robust, 3, 18, 4).angle);
  RobustOptions other_seed = robust;
  other_seed.seed = 12;
  EXPECT_NE(a.angle, drawPerturbation(other_seed, 3, 17, 4).angle);
  EXPECT_NEAR(a.axis.norm(), 1.0, 1e-15);
}

/// The reference: the perturbed grasp built here from the draws (transform, closest point, tilt,
/// friction clamp), evaluated grasp by grasp by evaluateGrasp().
GraspEvaluation referenceSample(const GraspedObject& object, const GraspEvaluation& nominal,
                                const EvaluationOptions& options, const GraspPerturbation& p) {
  const Eigen::Vector3d c = object.properties().center_of_mass;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(p.angle, p.axis).toRotationMatrix();
  GraspSpec spec;
  spec.id = nominal.id;
  for (std::size_t i = 0; i < nominal.contacts.size(); ++i) {
    const Contact& given = nominal.contacts[i];
    const ClosestPoint closest = object.surfaceLocator().closest(r.transpose() * (given.position - c - p.translation) + c);
    Eigen::Vector3d n = closest.point.normal;
    if (p.normal_tilt[i] != 0.0) {
      n.normalize();
      const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const Eigen::Vector3d u = n.cross(helper).normalized(), v = n.cross(u);
      n = (std::cos(p.normal_tilt[i]) * n +
           std::sin(p.normal_tilt[i]) * (std::cos(p.normal_phase[i]) * u + std::sin(p.normal_phase[i]) * v))
              .normalized();
    }
    spec.contacts.push_back({closest.point.position, n});
  }
  spec.friction = std::clamp(nominal.model.friction + p.friction_offset, kRobustMinFriction, kRobustMaxFriction);
  EvaluationOptions with_ows = options;
  with_ows.ows_friction = nominal.model.friction;  // the disturbances keep the nominal mu
  ContactCheckOptions unchecked;
  unchecked.enabled = false;
  return evaluateGrasp(object, spec, with_ows, unchecked);
}

TEST(Robust, AgreesExactlyWithASlowReferenceThatPerturbsAndEvaluatesGraspByGrasp) {
  // A mesh the method was not tuned on: a randomly rotated, moved box with random diagonals.
  std::mt19937_64 random(2026);
  const GraspedObject object(testing::transformed(testing::box(0.08, 0.05, 0.03, 3, &random),
                                                  testing::randomRotation(random), Eigen::Vector3d(0.1, -0.2, 0.05)));
  const std::vector<GraspSpec> grasps = someGrasps(object, 3, 5);
  const EvaluationOptions options = allMetrics();
  const RobustOptions robust = noisy(16);
  const std::vector<RobustEvaluation> results = evaluateRobust(object, grasps, options, robust, 2);
  bool mixed = false;
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const RobustEvaluation& r = results[g];
    ASSERT_TRUE(r.nominal.ok());
    std::size_t closure = 0;
    std::vector<double> q1, qows;
    for (std::size_t s = 0; s < robust.samples; ++s) {
      const GraspEvaluation e =
          referenceSample(object, r.nominal, options, drawPerturbation(robust, g, s, r.nominal.contacts.size()));
      closure += e.quality.force_closure ? 1 : 0;
      q1.push_back(e.quality.q1);
      qows.push_back(e.quality.qows);
    }
    EXPECT_EQ(r.evaluated, robust.samples);
    EXPECT_EQ(r.force_closure, closure) << grasps[g].id;
    mixed = mixed || (closure > 0 && closure < robust.samples);
    EXPECT_EQ(r.values[static_cast<std::size_t>(Metric::kQ1)], q1) << grasps[g].id;
    EXPECT_EQ(r.values[static_cast<std::size_t>(Metric::kQows)], qows) << grasps[g].id;
    double sum = 0.0;
    for (const double x : q1) sum += x;
    const RobustStatistics stats = robustStatistics(r.values[static_cast<std::size_t>(Metric::kQ1)]);
    EXPECT_NEAR(stats.mean, sum / static_cast<double>(q1.size()), 1e-15 + 1e-12 * std::abs(stats.mean));
  }
  EXPECT_TRUE(mixed) << "no grasp was sometimes force closure: P(force closure) is not tested";
}

TEST(Robust, JawGraspsCloseAgainOnThePerturbedObjectAndJawsThatMissCountAsFailures) {
  // A jaw 0.2 wide across a box's x faces (soft contacts: force closure nominally). In the object's frame
  // the perturbed jaw is the nominal one moved by the inverse pose; the reference closes it with
  // evaluateGrasp() grasp by grasp. The translation is large enough that some jaws miss.
  std::mt19937_64 random(7);
  const GraspedObject object(testing::box(0.08, 0.05, 0.03, 3, &random));
  GraspSpec jaw_grasp;
  jaw_grasp.id = "jaw";
  jaw_grasp.jaw = JawSpec{.center = object.properties().center_of_mass, .axis = Eigen::Vector3d::UnitX(),
                          .width = 0.2, .approach = Eigen::Vector3d::UnitZ()};
  RobustOptions robust;
  robust.samples = 24;
  robust.sigma_position = 0.02;  // the box is 0.16 x 0.10 x 0.06: a jaw line 0.03 off in z misses it
  robust.sigma_rotation_deg = 20.0;
  robust.sigma_friction = 0.1;
  robust.seed = 5;
  const EvaluationOptions options = allMetrics();
  const std::vector<GraspSpec> grasps{jaw_grasp};
  const std::vector<RobustEvaluation> results = evaluateRobust(object, grasps, options, robust, 2);
  const RobustEvaluation& r = results.front();
  ASSERT_TRUE(r.nominal.ok());
  ASSERT_TRUE(r.nominal.quality.force_closure);
  EXPECT_EQ(r.nominal.model.contact, ContactModel::kSoft);
  const Eigen::Vector3d c = object.properties().center_of_mass;
  ContactCheckOptions unchecked;
  unchecked.enabled = false;
  std::size_t closure = 0, missed = 0;
  std::vector<double> q1;
  for (std::size_t s = 0; s < robust.samples; ++s) {
    const GraspPerturbation p = drawPerturbation(robust, 0, s, 2);
    // R^T applied as the product with R's transpose, as the perturbation model is written, so that
    // the jaws, and so the values, agree to the bit (a materialised R^T rounds differently)
    const Eigen::Matrix3d rotation = Eigen::AngleAxisd(p.angle, p.axis).toRotationMatrix();
    GraspSpec spec = jaw_grasp;
    spec.jaw->center = rotation.transpose() * (jaw_grasp.jaw->center - c - p.translation) + c;
    spec.jaw->axis = (rotation.transpose() * jaw_grasp.jaw->axis).normalized();
    spec.jaw->approach = (rotation.transpose() * jaw_grasp.jaw->approach).normalized();
    spec.friction = std::clamp(r.nominal.model.friction + p.friction_offset, kRobustMinFriction, kRobustMaxFriction);
    EvaluationOptions with_ows = options;
    with_ows.ows_friction = r.nominal.model.friction;
    const GraspEvaluation e = evaluateGrasp(object, spec, with_ows, unchecked);
    const bool closed = e.quality.status != QualityStatus::kJawsMiss && e.quality.status != QualityStatus::kJawsCannotClose;
    missed += closed ? 0 : 1;
    closure += closed && e.quality.force_closure ? 1 : 0;
    q1.push_back(closed ? e.quality.q1 : 0.0);
  }
  EXPECT_GT(missed, 0u) << "no perturbed jaw missed: the failure case is not tested";
  EXPECT_GT(closure, 0u);
  EXPECT_EQ(r.evaluated, robust.samples);
  EXPECT_EQ(r.errors, 0u);
  EXPECT_EQ(r.force_closure, closure);
  EXPECT_EQ(r.values[static_cast<std::size_t>(Metric::kQ1)], q1);
}

TEST(Robust, PerturbedContactsLieOnTheSurfaceWithUnitNormals) {
  const GraspedObject object(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  const std::vector<GraspSpec> grasps = someGrasps(object, 1, 9);
  RobustOptions robust = noisy(20);
  robust.sigma_normal_deg = 0.0;
  for (std::size_t s = 0; s < robust.samples; ++s) {
    const GraspPerturbation p = drawPerturbation(robust, 0, s, grasps[0].contacts.size());
    const GraspSpec perturbed = realizePerturbedGrasp(object, grasps[0], 0.5, p);
    for (const Contact& c : perturbed.contacts) {
      EXPECT_LT(object.surfaceLocator().closest(c.position).distance, 1e-12);
      EXPECT_NEAR(c.normal.norm(), 1.0, 1e-12);
    }
    EXPECT_GE(*perturbed.friction, kRobustMinFriction);
  }
}

TEST(Robust, StatisticsAreNumpysMeanStdAndLinearPercentiles) {
  const std::vector<double> x = {4.0, 1.0, 3.0, 2.0};
  const RobustStatistics s = robustStatistics(x);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // numpy.std: divide by n
  EXPECT_DOUBLE_EQ(s.p5, 1.15);              // numpy.percentile(x, 5)
  EXPECT_DOUBLE_EQ(s.p50, 2.5);
  const std::vector<double> same(9, 0.1);  // 9 x 0.1 / 9 is not 0.1 in floating point
  EXPECT_EQ(robustStatistics(same).mean, 0.1);
  EXPECT_EQ(robustStatistics(same).std, 0.0);
}

TEST(Robust, BadOptionsAreClearErrors) {
  auto message = [](const RobustOptions& o) {
    try {
      validateRobustOptions(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  RobustOptions o;
  o.samples = 0;
  EXPECT_EQ(message(o), "samples must be at least 1, got 0");
  o = {};
  o.sigma_position = -1.0;
  EXPECT_EQ(message(o), "sigma_position must be finite and >= 0, got -1");
  o = {};
  o.sigma_friction = std::nan("");
  EXPECT_EQ(message(o), "sigma_friction must be finite and >= 0, got nan");
  o = {};
  o.sigma_rotation_deg = 200.0;
  EXPECT_EQ(message(o), "sigma_rotation (degrees) must be at most 180, got 200");
  o = {};
  o.sigma_normal_deg = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(o), "sigma_normal (degrees) must be finite and >= 0, got inf");
  const GraspedObject object(testing::icosphere(1, 0.05));
  std::vector<GraspSpec> none;
  RobustOptions bad;
  bad.samples = 0;
  EXPECT_THROW(evaluateRobust(object, none, EvaluationOptions{}, bad, 1), InputError);
}

TEST(Robust, TheObjectWrenchSpaceKeepsItsOwnFriction) {
  const GraspedObject object(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  const std::vector<GraspSpec> grasps = someGrasps(object, 1, 9);
  EvaluationOptions contacts_07;
  contacts_07.friction.friction = 0.7;
  EvaluationOptions ows_05 = contacts_07;
  ows_05.ows_friction = 0.5;
  EvaluationOptions all_05;
  const GraspQuality a = object.evaluate(grasps[0].contacts, contacts_07);
  const GraspQuality b = object.evaluate(grasps[0].contacts, ows_05);
  const GraspQuality c = object.evaluate(grasps[0].contacts, all_05);
  ASSERT_TRUE(a.force_closure && b.force_closure);
  EXPECT_EQ(a.q1, b.q1) << "Q1 does not use the OWS";
  EXPECT_NE(a.qows, b.qows) << "the OWS of mu 0.5 is not that of mu 0.7";
  EXPECT_NE(b.qows, c.qows) << "b's GWS is a's (mu 0.7), only its OWS is c's";
  EvaluationOptions bad;
  bad.ows_friction = -0.1;
  EXPECT_THROW(validateEvaluationOptions(bad), InputError);
}

TEST(Robust, AnInvalidGraspIsAnErrorRecordAndStopsNothingElse) {
  const GraspedObject object(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  std::vector<GraspSpec> grasps = someGrasps(object, 1, 9);
  GraspSpec inward = grasps.front();
  inward.id = "inward";
  inward.contacts[0].normal = -inward.contacts[0].normal;
  grasps.insert(grasps.begin(), inward);
  const std::vector<RobustEvaluation> results = evaluateRobust(object, grasps, EvaluationOptions{}, noisy(4), 2);
  EXPECT_FALSE(results[0].nominal.ok());
  const nlohmann::ordered_json record = robustRecord(results[0], EvaluationOptions{}.metrics);
  EXPECT_EQ(record["status"], "error");
  EXPECT_FALSE(record.contains("robust"));
  EXPECT_TRUE(results[1].nominal.ok());
  EXPECT_EQ(results[1].evaluated, 4u);
}

}  // namespace
}  // namespace graspq
