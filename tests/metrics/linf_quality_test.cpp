// The L-infinity GWS (metrics/linf_quality.h): the implicit hull (method support) against the
// enumerated points in qhull's full hull (method brute) on seeded grasps over data/ meshes, every
// contact model, Q1, Q_OWS, Q_TWS and resistance; the sandwich Q(l1) <= Q(linf) <= n Q(l1);
// closed-form cases; an LP ray check that builds no hull; degenerate grasps and the size guard.
// GRASPQ_LINF_GRASPS=5000 runs the sweep at soak size.
#include "graspq/metrics/linf_quality.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "graspq/grasp/grasped_object.h"
#include "graspq/hull/implicit_hull.h"
#include "graspq/hull/support_index.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/surface_sampling.h"
#include "graspq/metrics/gws_volume.h"
#include "graspq/metrics/ows_support.h"
#include "support/grasp_sweep.h"
#include "support/lp_ray.h"
#include "support/paths.h"
#include "support/evaluation.h"

namespace graspq {
namespace {

using testing::relativeDifference;

EvaluationOptions linfOptions(Method method, const FrictionModel& model, const MetricSelection& metrics) {
  EvaluationOptions o;
  o.method = method;
  o.friction = model;
  o.metrics = metrics;
  o.gws = GwsNorm::kLinf;
  return o;
}

std::vector<int> groupSizes(const std::vector<Contact>& contacts, const FrictionModel& model) {
  std::vector<int> sizes;
  for (const Contact& c : contacts) sizes.push_back(contactWrenchCount(contactModelOf(c, model), model.cone_edges));
  return sizes;
}

TEST(LinfGws, NamesAndEnumeration) {
  EXPECT_EQ(parseGwsNorm("l1"), GwsNorm::kL1);
  EXPECT_EQ(parseGwsNorm("linf"), GwsNorm::kLinf);
  EXPECT_EQ(toString(GwsNorm::kLinf), "linf");
  try {
    parseGwsNorm("l2");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown GWS norm 'l2' (available: l1, linf)");
  }
  // Two groups {a} and {b, c}: (1 + 1) (2 + 1) = 6 points, the origin once.
  WrenchPoints w(3, 6);
  w << Wrench::Unit(0).transpose(), Wrench::Unit(1).transpose(), 2 * Wrench::Unit(2).transpose();
  const std::vector<int> sizes = {1, 2};
  const WrenchPoints p = linfGwsPoints(w, sizes);
  ASSERT_EQ(p.rows(), 6);
  EXPECT_EQ(linfPointCount(sizes), 6.0);
  int zeros = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) zeros += p.row(i).isZero(0.0) ? 1 : 0;
  EXPECT_EQ(zeros, 1);
  EXPECT_TRUE(p.row(5).isApprox(Wrench(1, 0, 2, 0, 0, 0).transpose())) << p;
  // n = 1: the points are the contact's wrenches and the origin (conv({0} U W), while l1 is
  // conv(W): they differ exactly by the zero wrench).
  const std::vector<int> one = {3};
  const WrenchPoints q = linfGwsPoints(w, one);
  ASSERT_EQ(q.rows(), 4);
  EXPECT_TRUE(q.row(0).isZero(0.0));
  EXPECT_EQ(q.bottomRows(3), w);
  EXPECT_THROW(linfGwsPoints(w, std::vector<int>{1, 1}), InputError) << "sizes add up to 2, not 3";
}

TEST(LinfGws, SizeGuardNamesTheCountAndTheLimit) {
  const WrenchPoints w = WrenchPoints::Random(32, 6);
  const std::vector<int> sizes = {8, 8, 8, 8};  // 9^4 = 6561 points
  EXPECT_EQ(linfGwsPoints(w, sizes).rows(), 6561);
  try {
    linfGwsPoints(w, sizes, 6560);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("6561 points"), std::string::npos) << m;
    EXPECT_NE(m.find("limit of 6560"), std::string::npos) << m;
  }
  // Through the evaluation layer: brute on 6 hard contacts at d = 8 (531,441 points).
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "sphere.off").mesh);
  const SurfaceSampler sampler(object.mesh(), object.properties());
  std::mt19937_64 random(5);
  std::vector<Contact> contacts;
  for (int i = 0; i < 6; ++i) {
    const SurfacePoint p = sampler.sample(random);
    contacts.push_back({p.position, p.normal});
  }
  FrictionModel model{0.5, 8};
  try {
    object.evaluate(contacts, linfOptions(Method::kBrute, model, MetricSelection::only(Metric::kQ1)));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("531441 points"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("200000"), std::string::npos) << e.what();
  }
  // Metric volume of the L-infinity GWS: the enumerated sums' hull, as the brute reference.
  const std::vector<Contact> three(contacts.begin(), contacts.begin() + 3);
  const FrictionModel small{0.5, 3};
  EvaluationOptions volume = linfOptions(Method::kSupport, small, MetricSelection::only(Metric::kVolume));
  const double rho = object.properties().rho;
  const WrenchPoints w3 = graspWrenchPoints(three, object.properties().center_of_mass, small, rho);
  const double expected = gwsVolume(linfGwsPoints(w3, std::vector<int>{3, 3, 3})).volume;
  EXPECT_GT(expected, gwsVolume(w3).volume) << "the linf GWS contains the l1 GWS";
  EXPECT_NEAR(object.evaluate(three, volume).volume, expected, 1e-12 * expected);
  // The support method needs no enumeration.
  const GraspQuality q = object.evaluate(contacts, linfOptions(Method::kSupport, model, MetricSelection::only(Metric::kQ1)));
  EXPECT_NE(q.status, QualityStatus::kNumericalFailure) << q.message;
  EXPECT_THROW(object.evaluate(contacts, linfOptions(Method::kPqh, model, MetricSelection::only(Metric::kQ1))), InputError)
      << "pqh does not compute the L-infinity GWS";
}

TEST(LinfGws, ClosedFormCube) {
  // Six groups {e_k, -e_k}: GWS_inf is the sum of the segments [-e_k, e_k], the cube [-1, 1]^6,
  // so Q1 = 1 (l1: the cross-polytope conv(+-e_k), Q1 = 1 / sqrt(6)); twelve groups {+-e_k} of
  // one wrench give the same cube. Q_K for K = {v}: the ray exit 1 / max_k |v_k|.
  for (const int per_group : {2, 1}) {  // brute for the 3^6 points of the first only
    WrenchPoints w(12, 6);
    for (int k = 0; k < 6; ++k) {
      w.row(2 * k) = Wrench::Unit(k).transpose();
      w.row(2 * k + 1) = -Wrench::Unit(k).transpose();
    }
    const std::vector<int> sizes(static_cast<std::size_t>(12 / per_group), per_group);
    ImplicitHull engine;
    WrenchPoints v(1, 6);
    v << 0.5, -0.25, 0.1, 0.0, 0.2, 0.0;
    const PointSetSupport ray(v);
    const GraspQuality q = linfSupportQuality(engine, w, sizes, {.ows = nullptr, .tws = &ray, .resist = nullptr}, true);
    ASSERT_EQ(q.status, QualityStatus::kOk) << q.message;
    EXPECT_NEAR(q.q1, 1.0, 1e-12);
    EXPECT_NEAR(q.qtws, 2.0, 1e-12);
    EXPECT_EQ(engine.validate(), "");
    if (per_group == 1) continue;
    const GraspQuality b = linfBruteQuality(w, sizes, WrenchPoints(0, 6), v, WrenchPoints(0, 6),
                                            {.q1 = true, .qows = false, .qellipsoid = false, .qtws = true});
    ASSERT_EQ(b.status, QualityStatus::kOk) << b.message;
    EXPECT_NEAR(b.q1, 1.0, 1e-12);
    EXPECT_NEAR(b.qtws, 2.0, 1e-12);
    EXPECT_NEAR(convexHull6(w).offsets.minCoeff(), 1.0 / std::sqrt(6.0), 1e-12) << "the l1 GWS of the same wrenches";
    EXPECT_NEAR(gwsVolume(linfGwsPoints(w, sizes)).volume, 64.0, 1e-9) << "the cube [-1, 1]^6";
  }
}

TEST(LinfGws, ImplicitHullIsConsistentAndNeedsRankSix) {
  std::mt19937_64 random(11);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 2 + trial % 3;
    std::vector<int> sizes;
    for (int i = 0; i < n; ++i) sizes.push_back(1 + static_cast<int>(random() % 3));
    int total = 0;
    for (int m : sizes) total += m;
    WrenchPoints w(total, 6);
    for (Eigen::Index r = 0; r < w.rows(); ++r)
      for (int c = 0; c < 6; ++c) w(r, c) = g(random);
    ImplicitHull engine;
    ASSERT_EQ(engine.reset(w, sizes), total >= 6 ? PartialHullStatus::kOk : PartialHullStatus::kRankDeficient)
        << engine.message();
    if (total < 6) continue;
    FarthestPointKey full;  // grow the whole hull: every facet then has no point above it
    const MinimizeResult r = engine.minimize(full);
    ASSERT_EQ(r.status, PartialHullStatus::kOk) << engine.message();
    EXPECT_EQ(engine.validate(), "") << "trial " << trial;
    // Every enumerated point is inside the grown hull, and every hull vertex is one of them.
    const WrenchPoints p = linfGwsPoints(w, sizes);
    for (FacetId f : engine.aliveFacets()) {
      const HullFacet& facet = engine.facet(f);
      EXPECT_LE((p * facet.normal).maxCoeff() - facet.offset, 4 * engine.distanceTolerance());
    }
    EXPECT_EQ(engine.pointOf(engine.choiceOf(3)), engine.vertex(3));
  }
  // A single contact (any model) has rank < 6: never force closure, in both norms.
  WrenchPoints cone(4, 6);
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector3d f(0.3 * std::cos(j * M_PI / 2), 0.3 * std::sin(j * M_PI / 2), 1.0);
    cone.row(j) << f.transpose(), Eigen::Vector3d(1, 0.5, 0).cross(f).transpose();
  }
  ImplicitHull engine;
  EXPECT_EQ(engine.reset(cone, std::vector<int>{4}), PartialHullStatus::kRankDeficient);
  EXPECT_THROW(engine.reset(cone, std::vector<int>{3}), InputError);
  EXPECT_THROW(engine.reset(cone, std::vector<int>{4, 0}), InputError);
}

// A facet's support_bound is a cache of an upper bound of h at its normal (HullFacet): a slot
// reused for a new facet, or a second key, must not see the bound of another normal or another h.
// Random groups (the origin strictly inside their sum), OWS sets indexed for bounds: Q_OWS by the
// implicit hull's keyed minimum, for two sets in a row on one engine, against the minimum of
// o / h(n) over the facets of the fully grown hull with exact scans.
TEST(LinfGws, KeyedMinimumMatchesTheFullHullForSetsInARow) {
  std::mt19937_64 random(29);
  std::normal_distribution<double> g;
  ImplicitHull engine;  // reused: slots and bounds of one grasp and one key must not leak
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<int> sizes{4, 4, 4, 4};
    WrenchPoints w(16, 6);
    for (Eigen::Index r = 0; r < w.rows(); ++r)
      for (int c = 0; c < 6; ++c) w(r, c) = g(random);
    std::vector<WrenchPoints> sets;
    for (int s = 0; s < 2; ++s) {
      WrenchPoints p(300, 6);
      for (Eigen::Index r = 0; r < p.rows(); ++r)
        for (int c = 0; c < 6; ++c) p(r, c) = g(random) * (1.0 + 3.0 * static_cast<double>((c + s + trial) % 3 == 0));
      sets.push_back(p);
    }
    ASSERT_EQ(engine.reset(w, sizes), PartialHullStatus::kOk) << engine.message();
    const PartialHullStatus closure = engine.containOrigin(1e-10);
    if (closure == PartialHullStatus::kOriginOutside) continue;  // 16 random wrenches that do not span R^6 positively
    ASSERT_EQ(closure, PartialHullStatus::kOk) << engine.message();
    ++checked;
    ImplicitHull full;
    ASSERT_EQ(full.reset(w, sizes), PartialHullStatus::kOk);
    FarthestPointKey grow;
    ASSERT_TRUE(full.minimize(grow).converged) << full.message();
    for (int s = 0; s < 2; ++s) {
      const SupportIndex index(sets[static_cast<std::size_t>(s)]);
      const IndexedPointSupport bounded(index);
      const PointSetSupport exact(sets[static_cast<std::size_t>(s)]);
      SupportKey key(bounded);
      const MinimizeResult r = engine.minimize(key);
      ASSERT_TRUE(r.converged) << engine.message();
      double reference = std::numeric_limits<double>::infinity();
      for (FacetId f : full.aliveFacets()) {
        const HullFacet& facet = full.facet(f);
        reference = std::min(reference, facet.offset / exact(facet.normal));
      }
      EXPECT_NEAR(r.key, reference, 1e-10 * reference) << "trial " << trial << " set " << s;
      for (FacetId f : engine.aliveFacets()) {
        const HullFacet& facet = engine.facet(f);
        EXPECT_GE(facet.support_bound, exact(facet.normal) * (1 - 1e-12))
            << "trial " << trial << " set " << s << ": facet " << f << " caches a bound below h";
      }
    }
  }
  EXPECT_GE(checked, 30);
}

TEST(LinfGws, Q1AgainstLpRayExits) {
  // Q1 = min over unit u of the ray exit r(u) of GWS_inf, attained at the minimizing facet's
  // normal: r(n_F) = Q1 and r(u) >= Q1 for every u, by GLPK on the enumerated points (no hull).
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "oblong.off").mesh);
  const SurfaceSampler sampler(object.mesh(), object.properties());
  std::mt19937_64 random(21);
  std::normal_distribution<double> g;
  const FrictionModel model{0.6, 4};
  int checked = 0;
  for (int trial = 0; trial < 40 && checked < 6; ++trial) {
    std::vector<Contact> contacts;
    for (int i = 0; i < 3; ++i) {
      const SurfacePoint p = sampler.sample(random);
      contacts.push_back({p.position, p.normal});
    }
    const WrenchPoints w = graspWrenchPoints(contacts, object.properties().center_of_mass, model, object.properties().rho);
    const std::vector<int> sizes = groupSizes(contacts, model);
    ImplicitHull engine;
    const GraspQuality q = linfSupportQuality(engine, w, sizes, {}, true);
    if (!q.force_closure) continue;
    ++checked;
    OffsetKey key;
    const MinimizeResult r = engine.minimize(key);  // converged already: the same facet
    ASSERT_TRUE(r.converged);
    const WrenchPoints p = linfGwsPoints(w, sizes);
    EXPECT_LE(relativeDifference(testing::rayExitScaleLP(p, engine.facet(r.facet).normal), q.q1), 1e-9);
    for (int k = 0; k < 5; ++k) {
      Wrench u;
      for (int c = 0; c < 6; ++c) u(c) = g(random);
      EXPECT_GE(testing::rayExitScaleLP(p, u.normalized()), q.q1 * (1 - 1e-9));
    }
  }
  EXPECT_GE(checked, 3);
}

// A symmetric pinch on the held-out can (data/heldout/can.grasps.jsonl, "pinch-x": two contacts
// on each flat side, normals 1.9e-7 apart): the L-infinity GWS's hull has nearly coplanar facets,
// and an expansion made two new facets concave to each other. The engine now makes such an
// expansion again with other visibility thresholds; before, it failed and qhull's fallback passed
// the facet limit (limit_exceeded). The values are qhull's full hull of the same GWS (brute with
// max_facets 5,000,000: 456,158 facets, 9.7 s), written here because brute takes that long.
TEST(LinfGws, NearlyParallelNormalsOnAFlatSideBuildThePartialHull) {
  const GraspedObject object(loadMesh(testing::dataDir() / "heldout" / "can.off").mesh);
  const std::vector<Contact> contacts = {
      {{0.032994795633228, 0.0, 0.006598959126646}, {0.999999999999996, 0.0, 9.3903722e-08}},
      {{0.032994795633228, 0.0, -0.006598959126646}, {0.999999999999996, 0.0, -9.3903722e-08}},
      {{-0.032994795633228, 0.0, 0.006598959126646}, {-0.999999999999996, 0.0, 9.3903722e-08}},
      {{-0.032994795633228, 0.0, -0.006598959126646}, {-0.999999999999996, 0.0, -9.3903722e-08}}};
  EvaluationOptions options;
  options.method = Method::kSupport;
  options.gws = GwsNorm::kLinf;
  const GraspQuality q = object.evaluate(contacts, options);
  ASSERT_EQ(q.status, QualityStatus::kOk) << q.message;
  EXPECT_TRUE(q.message.empty()) << q.message;  // no fallback
  EXPECT_TRUE(q.force_closure);
  EXPECT_NEAR(q.q1, 0.1775524759269899, 1e-9 * 0.1775524759269899);
  EXPECT_NEAR(q.qows, 0.18351974289727904, 1e-9 * 0.18351974289727904);
}

TEST(LinfGwsSweep, SupportAgreesWithEnumerationAndTheSandwichHolds) {
  const std::size_t total = testing::sweepSize("GRASPQ_LINF_GRASPS", 18);
  const std::vector<std::string> names = {"joint.off", "oblong.off", "anchor.off", "spool.off", "rotor.off", "sphere.off"};
  std::mt19937_64 random(1414);
  MetricSelection metrics = MetricSelection::none();
  metrics.q1 = metrics.qows = metrics.qtws = metrics.resistance = true;
  std::size_t grasps = 0, closure = 0, qhull_failures = 0;
  double worst[4] = {0, 0, 0, 0};
  std::string worst_grasp = "none";  // where the largest difference of any metric came from
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t m = 0; m < names.size(); ++m) {
    const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / names[m]).mesh);
    const SurfaceSampler sampler(object.mesh(), object.properties());
    const double rho = object.properties().rho;
    const std::size_t share = total / names.size() + (m < total % names.size() ? 1 : 0);
    // Candidates are screened by the l1 support method (cheap; force closure does not depend on the
    // norm): every force-closure one is kept, one in four of the others.
    std::size_t g = 0;
    for (std::size_t candidate = 0; g < share && candidate < 400 * share; ++candidate) {
      // One (mu, d) per mesh: one OWS to build. Few small contacts: brute's full hull of the
      // enumerated sums grows very fast (3 hard contacts at d = 3: 64 points, about 2,500 facets;
      // 4 at d = 3: 256 points, 20,000 facets; 4 at d = 8: 6,561 points, 460,000 facets).
      FrictionModel model{0.6 + 0.2 * static_cast<double>(m % 3), 3};
      model.contact = static_cast<ContactModel>(random() % 3);
      model.torsional_friction = 0.03 * rho;
      const int n = model.contact == ContactModel::kFrictionless ? 9 : (model.contact == ContactModel::kSoft ? 2 : 3);
      std::vector<Contact> contacts;
      for (int i = 0; i < n; ++i) {
        const SurfacePoint p = sampler.sample(random);
        contacts.push_back({p.position, p.normal});
      }
      if (model.contact == ContactModel::kHard && random() % 4 == 0) contacts[0].model = ContactModel::kSoft;  // mixed
      EvaluationOptions screen;
      screen.friction = model;
      screen.metrics = MetricSelection::only(Metric::kQ1);
      if (!object.evaluate(contacts, screen).force_closure && candidate % 4 != 0) continue;
      ++g;
      EvaluationOptions o = linfOptions(Method::kBrute, model, metrics);
      auto tws = std::make_shared<WrenchPoints>(WrenchPoints::Random(6, 6));
      tws->rightCols<3>() *= rho;
      o.task_wrenches = tws;
      Wrench w = Wrench::Random();
      w.tail<3>() *= rho;
      o.resistance_wrench = w;
      SCOPED_TRACE(names[m] + " candidate " + std::to_string(candidate) + " model " + std::string(toString(model.contact)) +
                   " n " + std::to_string(n));
      const GraspQuality brute = object.evaluate(contacts, o);
      o.method = Method::kSupport;
      const GraspQuality support = object.evaluate(contacts, o);
      ++grasps;
      ASSERT_NE(support.status, QualityStatus::kNumericalFailure) << support.message;
      if (brute.status == QualityStatus::kNumericalFailure) {
        ++qhull_failures;  // qhull gave up on the enumerated points (coplanar sums)
        continue;
      }
      ASSERT_EQ(brute.force_closure, support.force_closure) << support.message << " / " << brute.message;
      o.gws = GwsNorm::kL1;
      const GraspQuality l1 = object.evaluate(contacts, o);
      ASSERT_EQ(l1.force_closure, support.force_closure) << "force closure does not depend on the norm";
      if (!support.force_closure) {
        EXPECT_EQ(support.q1, 0.0);
        EXPECT_EQ(support.qows, 0.0);
        continue;
      }
      ++closure;
      const Metric checked[] = {Metric::kQ1, Metric::kQows, Metric::kQtws, Metric::kResistance};
      for (int k = 0; k < 4; ++k) {
        const double e = relativeDifference(support.value(checked[k]), brute.value(checked[k]));
        if (e > *std::max_element(worst, worst + 4)) {
          worst_grasp = names[m] + " candidate " + std::to_string(candidate) + " (" +
                        std::string(toString(model.contact)) + ", n " + std::to_string(n) + ", " +
                        std::string(toString(checked[k])) + ")";
        }
        worst[k] = std::max(worst[k], e);
        EXPECT_LE(e, 1e-9) << toString(checked[k]) << ": " << support.value(checked[k]) << " vs "
                           << brute.value(checked[k]);
        // l1 GWS inside linf GWS inside n l1 GWS.
        const double a = l1.value(checked[k]), b = support.value(checked[k]);
        EXPECT_GE(b, a * (1 - 1e-9)) << toString(checked[k]);
        EXPECT_LE(b, n * a * (1 + 1e-9)) << toString(checked[k]);
      }
    }
  }
  std::printf("linf sweep: %zu grasps, %zu force closure, %zu qhull failures; worst relative q1 %.3g, qows %.3g, "
              "qtws %.3g, resistance %.3g (the largest at %s); %.1f s\n",
              grasps, closure, qhull_failures, worst[0], worst[1], worst[2], worst[3], worst_grasp.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  EXPECT_EQ(grasps, total) << "too few candidates";
  EXPECT_GT(closure, grasps / 4);
  EXPECT_LE(qhull_failures, grasps / 10);
}

TEST(LinfGwsSweep, DegenerateGraspsAgreeWithEnumeration) {
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "oblong.off").mesh);
  const SurfaceSampler sampler(object.mesh(), object.properties());
  std::mt19937_64 random(77);
  const FrictionModel model{0.5, 3};
  const testing::Degeneracy kinds[] = {testing::Degeneracy::kTwoContacts, testing::Degeneracy::kCoplanar,
                                       testing::Degeneracy::kRepeated, testing::Degeneracy::kParallelNormals,
                                       testing::Degeneracy::kOnePoint};
  for (const testing::Degeneracy kind : kinds) {
    for (int trial = 0; trial < 3; ++trial) {
      const std::vector<Contact> contacts = testing::sweepGrasp(sampler, 3, kind, random);
      SCOPED_TRACE(std::string(testing::toString(kind)) + " " + std::to_string(trial));
      const MetricSelection q1 = MetricSelection::only(Metric::kQ1);
      const GraspQuality brute = object.evaluate(contacts, linfOptions(Method::kBrute, model, q1));
      const GraspQuality support = object.evaluate(contacts, linfOptions(Method::kSupport, model, q1));
      ASSERT_NE(support.status, QualityStatus::kNumericalFailure) << support.message;
      if (brute.status == QualityStatus::kNumericalFailure) continue;
      EXPECT_EQ(brute.force_closure, support.force_closure) << support.message << " / " << brute.message;
      if (kind == testing::Degeneracy::kTwoContacts || kind == testing::Degeneracy::kOnePoint) {
        EXPECT_FALSE(support.force_closure) << "two hard contacts, or one point, have rank < 6";
        EXPECT_FALSE(brute.force_closure);
      }
      if (brute.force_closure && support.force_closure) {
        EXPECT_LE(relativeDifference(support.q1, brute.q1), 1e-9) << support.q1 << " vs " << brute.q1;
      }
    }
  }
}

}  // namespace
}  // namespace graspq
