// `pqh` and `support` against the reference `brute` (qhull's full hull) on seeded random
// GWS-like grasps and on hand-made degenerate grasps.
#include "graspq/metrics/support_method.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspq/hull/convex_hull.h"
#include "graspq/hull/surface_support_index.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/metrics/ows_support.h"

namespace graspq {
namespace {

Eigen::Vector3d randomUnit(std::mt19937_64& random) {
  std::normal_distribution<double> g;
  return Eigen::Vector3d(g(random), g(random), g(random)).normalized();
}

// The d unit edges of the cone around the inward normal -outward at p, as wrenches [f; p x f].
void appendCone(const Eigen::Vector3d& p, const Eigen::Vector3d& outward, double mu, int d,
                std::vector<Wrench>& out) {
  const Eigen::Vector3d u = -outward.normalized();
  const Eigen::Vector3d t1 = u.unitOrthogonal();
  const Eigen::Vector3d t2 = u.cross(t1);
  for (int j = 0; j < d; ++j) {
    const double th = 2.0 * M_PI * j / d;
    const Eigen::Vector3d f = (u + mu * (std::cos(th) * t1 + std::sin(th) * t2)).normalized();
    Wrench w;
    w << f, p.cross(f);
    out.push_back(w);
  }
}

WrenchPoints toPoints(const std::vector<Wrench>& rows) {
  WrenchPoints p(static_cast<Eigen::Index>(rows.size()), 6);
  for (std::size_t i = 0; i < rows.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return p;
}

struct Contact3 {
  Eigen::Vector3d position;
  Eigen::Vector3d outward;
};

WrenchPoints gwsOf(const std::vector<Contact3>& contacts, double mu, int d) {
  std::vector<Wrench> rows;
  for (const Contact3& c : contacts) appendCone(c.position, c.outward, mu, d, rows);
  return toPoints(rows);
}

// n contacts on the unit sphere; normal_noise > 0 tilts the normals away from radial (as on a
// non-spherical object, so that the friction-free torques are not all zero).
WrenchPoints randomGws(int n, int d, double mu, double normal_noise, std::mt19937_64& random) {
  std::normal_distribution<double> g;
  std::vector<Contact3> contacts;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = randomUnit(random);
    contacts.push_back({p, (p + normal_noise * Eigen::Vector3d(g(random), g(random), g(random))).normalized()});
  }
  return gwsOf(contacts, mu, d);
}

// A random "OWS": cone edge wrenches at random sphere points with outward normals.
WrenchPoints randomOws(int points, int d, double mu, std::mt19937_64& random) {
  std::vector<Wrench> rows;
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3d p = randomUnit(random);
    appendCone(p, p, mu, d, rows);
  }
  return toPoints(rows);
}

bool relativelyEqual(double a, double b, double tol) { return std::abs(a - b) <= tol * std::max(std::abs(a), std::abs(b)); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Q_K for the ellipsoid {x : x^T A x <= 1} from qhull's full hull: min_j o_j / sqrt(n_j^T A^-1 n_j).
double ellipsoidReference(const ConvexHull& hull, const Eigen::Matrix<double, 6, 6>& shape) {
  const Eigen::Matrix<double, 6, 6> inverse = shape.inverse();
  double q = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < hull.normals.rows(); ++j) {
    const Wrench n = hull.normals.row(j).transpose();
    q = std::min(q, hull.offsets(j) / std::sqrt(n.dot(inverse * n)));
  }
  return q;
}

Eigen::Matrix<double, 6, 6> randomShape(std::mt19937_64& random) {
  std::normal_distribution<double> g;
  Eigen::Matrix<double, 6, 6> m;
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k) m(i, k) = g(random);
  return m * m.transpose() + 0.5 * Eigen::Matrix<double, 6, 6>::Identity();
}

TEST(SupportMethod, AgreesWithBruteForceOnRandomGrasps) {
  std::mt19937_64 random(20240601);
  const WrenchPoints ows = randomOws(40, 8, 0.5, random);  // 320 wrenches
  const PointSetSupport ows_support(ows);
  const BallSupport ball;
  const int ds[] = {4, 6, 8, 16};
  const double mus[] = {0.2, 0.5, 1.0};
  PartialHull engine;
  SupportMethodOptions options;
  options.qhull_fallback = false;  // the engine alone

  int cases = 0, force_closure = 0, fc_agree = 0, q1_agree = 0, qows_agree = 0, ball_agree = 0,
      ellipsoid_agree = 0, combined_agree = 0, failures = 0;
  std::vector<double> built_q1, built_qows, built_ellipsoid, full_facets;
  double seconds_brute = 0.0, seconds_pqh = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 2 + static_cast<int>(random() % 5);
    const int d = ds[random() % 4];
    const double mu = mus[random() % 3];
    if (n * d > 64) continue;  // keeps qhull's reference hulls (and the test) fast
    const double noise = trial % 2 == 0 ? 0.0 : 0.5;
    const WrenchPoints gws = randomGws(n, d, mu, noise, random);
    const std::string what = "trial " + std::to_string(trial) + " n=" + std::to_string(n) +
                             " d=" + std::to_string(d) + " mu=" + std::to_string(mu);
    ++cases;

    const auto t0 = std::chrono::steady_clock::now();
    const GraspQuality brute = bruteForceQuality(gws, ows, MetricSelection{true, true});
    const auto t1 = std::chrono::steady_clock::now();
    const GraspQuality pqh = partialHullQ1(engine, gws, options);
    const auto t2 = std::chrono::steady_clock::now();
    seconds_brute += std::chrono::duration<double>(t1 - t0).count();
    seconds_pqh += std::chrono::duration<double>(t2 - t1).count();
    const GraspQuality with_ball = supportQuality(engine, gws, ball, Metric::kQows, options);
    const GraspQuality with_ows = supportQuality(engine, gws, ows_support, Metric::kQows, options);
    const GraspQuality combined =
        supportMethodQuality(engine, gws, &ows_support, MetricSelection{true, true}, options);
    const Eigen::Matrix<double, 6, 6> shape = randomShape(random);
    const GraspQuality with_ellipsoid = supportQuality(engine, gws, EllipsoidSupport(shape), Metric::kQellipsoid, options);
    ASSERT_NE(brute.status, QualityStatus::kNumericalFailure) << what << ": " << brute.message;

    EXPECT_EQ(pqh.method, Method::kPqh);
    EXPECT_EQ(with_ows.method, Method::kSupport);
    bool failed = false;
    for (const GraspQuality* r : {&pqh, &with_ball, &with_ows, &combined, &with_ellipsoid}) {
      if (r->status == QualityStatus::kNumericalFailure) {
        failed = true;
        continue;
      }
      if (r->force_closure) {
        EXPECT_GE(r->facets_built, 7u) << what;  // 0 when rank < 6 (no simplex)
      }
      EXPECT_EQ(r->force_closure, brute.force_closure) << what << " (" << toString(r->method) << "): " << r->message;
      if (!r->force_closure) {
        EXPECT_EQ(r->status, QualityStatus::kNotForceClosure) << what;
        EXPECT_EQ(r->q1, 0.0);
        EXPECT_EQ(r->qows, 0.0);
        EXPECT_EQ(r->qellipsoid, 0.0);
      }
    }
    if (failed) {
      ++failures;
      continue;
    }
    fc_agree += pqh.force_closure == brute.force_closure && with_ows.force_closure == brute.force_closure &&
                combined.force_closure == brute.force_closure &&
                with_ellipsoid.force_closure == brute.force_closure && with_ball.force_closure == brute.force_closure;
    if (!brute.force_closure) continue;
    ++force_closure;
    EXPECT_TRUE(relativelyEqual(pqh.q1, brute.q1, 1e-9)) << what << ": " << pqh.q1 << " vs " << brute.q1;
    EXPECT_TRUE(relativelyEqual(with_ball.qows, brute.q1, 1e-9)) << what;
    EXPECT_TRUE(relativelyEqual(with_ows.qows, brute.qows, 1e-9)) << what << ": " << with_ows.qows << " vs " << brute.qows;
    EXPECT_TRUE(relativelyEqual(combined.q1, brute.q1, 1e-9)) << what;
    EXPECT_TRUE(relativelyEqual(combined.qows, brute.qows, 1e-9)) << what;
    const double ellipsoid = ellipsoidReference(convexHull6(gws), shape);
    EXPECT_TRUE(relativelyEqual(with_ellipsoid.qellipsoid, ellipsoid, 1e-9)) << what << ": " << with_ellipsoid.qellipsoid << " vs " << ellipsoid;
    q1_agree += relativelyEqual(pqh.q1, brute.q1, 1e-9);
    ball_agree += relativelyEqual(with_ball.qows, brute.q1, 1e-9);
    qows_agree += relativelyEqual(with_ows.qows, brute.qows, 1e-9);
    combined_agree += relativelyEqual(combined.q1, brute.q1, 1e-9) && relativelyEqual(combined.qows, brute.qows, 1e-9);
    ellipsoid_agree += relativelyEqual(with_ellipsoid.qellipsoid, ellipsoid, 1e-9);
    built_q1.push_back(static_cast<double>(pqh.facets_built));
    built_qows.push_back(static_cast<double>(with_ows.facets_built));
    built_ellipsoid.push_back(static_cast<double>(with_ellipsoid.facets_built));
    full_facets.push_back(static_cast<double>(brute.full_hull_facets));
  }
  std::cout << "[support] " << cases << " grasps, " << force_closure << " force closure; numerical failures "
            << failures << "; force-closure agreement " << fc_agree << "/" << cases - failures
            << "; values within 1e-9: Q1 " << q1_agree << ", ball " << ball_agree << ", Q_OWS " << qows_agree
            << ", Q1+Q_OWS " << combined_agree << ", ellipsoid " << ellipsoid_agree << " of " << force_closure
            << "\n[support] median facets built: Q1 " << median(built_q1) << ", Q_OWS " << median(built_qows)
            << ", ellipsoid " << median(built_ellipsoid) << "; full hull " << median(full_facets)
            << "\n[support] mean time per grasp: brute (Q1+Q_OWS) " << 1e6 * seconds_brute / cases
            << " us, pqh (Q1) " << 1e6 * seconds_pqh / cases << " us\n";
  EXPECT_GE(cases, 250);
  EXPECT_GE(force_closure, 60);
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(fc_agree, cases - failures);
  EXPECT_EQ(q1_agree, force_closure);
  EXPECT_EQ(qows_agree, force_closure);
  EXPECT_EQ(ellipsoid_agree, force_closure);
  // The early stop must save work on force-closure grasps.
  EXPECT_LT(median(built_q1), median(full_facets));
}

TEST(SupportMethod, NumericalFailuresAreRareOnRandomGrasps) {
  // Typical planner grasps (4 contacts, 8 edges), and larger ones qhull is not asked about.
  std::mt19937_64 random(77);
  PartialHull engine;
  SupportMethodOptions options;
  options.qhull_fallback = false;  // count the engine's own failures
  int cases = 0, failures = 0, force_closure = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = trial < 400 ? 4 : 5 + trial % 2;
    const int d = trial < 400 ? 8 : 16;
    const WrenchPoints gws = randomGws(n, d, 0.5, trial % 2 == 0 ? 0.0 : 0.5, random);
    const GraspQuality r = partialHullQ1(engine, gws, options);
    ++cases;
    if (r.status == QualityStatus::kNumericalFailure) {
      ++failures;
      std::cout << "[support] numerical failure, n=" << n << " d=" << d << ": " << r.message << "\n";
    }
    force_closure += r.force_closure;
    if (r.force_closure) {
      // Q1 is certified: the stopping facet supports every point.
      EXPECT_GT(r.q1, 0.0);
    }
  }
  std::cout << "[support] numerical failures " << failures << " of " << cases << " (" << force_closure
            << " force closure)\n";
  EXPECT_LE(failures, cases / 200);  // at most 0.5 %
}

// Hand-made degenerate grasps: the partial-hull methods must never report a positive value where
// brute says "not force closure".
void expectAgreementOnDegenerateGrasp(const WrenchPoints& gws, const std::string& what) {
  SCOPED_TRACE(what);
  std::mt19937_64 random(3);
  const WrenchPoints ows = randomOws(30, 8, 0.5, random);
  const PointSetSupport ows_support(ows);
  const GraspQuality brute = bruteForceQuality(gws, ows, MetricSelection{true, true});
  const GraspQuality pqh = partialHullQ1(gws);
  const GraspQuality support = supportMethodQuality(gws, &ows_support, MetricSelection{true, true});
  for (const GraspQuality* r : {&pqh, &support}) {
    EXPECT_NE(r->status, QualityStatus::kNumericalFailure) << r->message;
    if (!brute.force_closure) {
      EXPECT_FALSE(r->force_closure) << r->method;
      EXPECT_EQ(r->q1, 0.0);
      EXPECT_EQ(r->qows, 0.0);
    } else if (r->status == QualityStatus::kOk) {
      EXPECT_TRUE(relativelyEqual(r->q1, brute.q1, 1e-9)) << toString(r->method) << ": " << r->q1 << " vs " << brute.q1;
    }
  }
  if (brute.force_closure && support.status == QualityStatus::kOk) {
    EXPECT_TRUE(relativelyEqual(support.qows, brute.qows, 1e-9));
  }
}

TEST(SupportMethod, DegenerateGraspsAreNeverPositiveWhereBruteSaysNotForceClosure) {
  const double mu = 0.5;
  const int d = 8;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  // Two antipodal contacts: no torque about their axis, rank < 6.
  {
    const WrenchPoints gws = gwsOf({{x, x}, {-x, -x}}, mu, d);
    expectAgreementOnDegenerateGrasp(gws, "two antipodal contacts");
    EXPECT_FALSE(partialHullQ1(gws).force_closure);
  }
  // Two contacts, not antipodal.
  expectAgreementOnDegenerateGrasp(gwsOf({{x, x}, {y, y}}, mu, d), "two contacts");
  // All contacts in one plane (the equator), radial normals.
  {
    std::vector<Contact3> contacts;
    for (int i = 0; i < 5; ++i) {
      const double a = 2 * M_PI * i / 5;
      const Eigen::Vector3d p(std::cos(a), std::sin(a), 0.0);
      contacts.push_back({p, p});
    }
    expectAgreementOnDegenerateGrasp(gwsOf(contacts, mu, d), "five coplanar contacts");
  }
  // In one plane with normals in that plane but tilted.
  {
    std::vector<Contact3> contacts;
    for (int i = 0; i < 4; ++i) {
      const double a = 2 * M_PI * i / 4 + 0.3;
      const Eigen::Vector3d p(std::cos(a), std::sin(a), 0.0);
      contacts.push_back({p, Eigen::Vector3d(std::cos(a + 0.4), std::sin(a + 0.4), 0.0)});
    }
    expectAgreementOnDegenerateGrasp(gwsOf(contacts, mu, d), "coplanar contacts, tilted normals");
  }
  // Repeated contacts: a force-closure grasp with every contact twice, and three copies of one.
  {
    const std::vector<Contact3> base = {{x, x}, {-x, -x}, {y, y}, {-y, -y}, {z, z}, {-z, -z}};
    std::vector<Contact3> repeated = base;
    repeated.insert(repeated.end(), base.begin(), base.end());
    expectAgreementOnDegenerateGrasp(gwsOf(base, mu, d), "six axis contacts");
    expectAgreementOnDegenerateGrasp(gwsOf(repeated, mu, d), "six axis contacts, each twice");
    expectAgreementOnDegenerateGrasp(gwsOf({{x, x}, {x, x}, {x, x}, {-y, -y}}, mu, d), "one contact three times");
    EXPECT_TRUE(partialHullQ1(gwsOf(repeated, mu, d)).force_closure);
  }
  // Parallel normals: every contact pushes along -z.
  {
    std::vector<Contact3> contacts;
    for (int i = 0; i < 4; ++i) {
      const double a = 2 * M_PI * i / 4;
      contacts.push_back({Eigen::Vector3d(std::cos(a), std::sin(a), 0.2), z});
    }
    const WrenchPoints gws = gwsOf(contacts, mu, d);
    expectAgreementOnDegenerateGrasp(gws, "parallel normals");
    EXPECT_FALSE(partialHullQ1(gws).force_closure);
  }
  // Opposite parallel normals in pairs (a box squeezed on two faces).
  expectAgreementOnDegenerateGrasp(
      gwsOf({{Eigen::Vector3d(0.3, 0.2, 1), z}, {Eigen::Vector3d(-0.3, 0.1, 1), z},
             {Eigen::Vector3d(0.2, -0.3, -1), -z}, {Eigen::Vector3d(-0.1, 0.3, -1), -z}},
            mu, d),
      "two pairs of opposite parallel normals");
  // All contacts at one point: every force passes through it, so the torques span <= 2 dims.
  {
    const WrenchPoints gws = gwsOf({{x, x}, {x, y}, {x, z}, {x, (x + y).normalized()}}, mu, d);
    expectAgreementOnDegenerateGrasp(gws, "all contacts at one point");
    EXPECT_FALSE(partialHullQ1(gws).force_closure);
  }
  // All contacts at the centre of mass: zero torques.
  {
    const Eigen::Vector3d o = Eigen::Vector3d::Zero();
    const WrenchPoints gws = gwsOf({{o, x}, {o, -x}, {o, y}, {o, -y}, {o, z}, {o, -z}}, mu, d);
    expectAgreementOnDegenerateGrasp(gws, "all contacts at the centre");
    EXPECT_FALSE(partialHullQ1(gws).force_closure);
  }
}

TEST(SupportMethod, ForceClosureRuleMatchesBruteNearTheTolerance) {
  // Shift a force-closure GWS so that its Q1 sits just above and just below the tolerance:
  // translating every point by -t * n1 (n1 the normal of the minimizing facet) lowers that
  // facet's offset by t.
  std::mt19937_64 random(5);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 6; ++trial) {
    const WrenchPoints gws = randomGws(4, 8, 0.5, 0.0, random);
    const ConvexHull hull = convexHull6(gws);
    if (hull.status != ConvexHullStatus::kOk || !(hull.offsets.minCoeff() > 1e-3)) continue;
    Eigen::Index j = 0;
    const double q1 = hull.offsets.minCoeff(&j);
    const Wrench n = hull.normals.row(j).transpose();
    for (double target : {1e-6, 3e-10, -1e-6}) {
      WrenchPoints shifted = gws;
      shifted.rowwise() -= (q1 - target) * n.transpose();
      const GraspQuality brute = bruteForceQuality(shifted, shifted.topRows(0), MetricSelection{true, false});
      const GraspQuality pqh = partialHullQ1(shifted);
      EXPECT_EQ(pqh.force_closure, brute.force_closure) << "target " << target;
      if (brute.force_closure) {
        EXPECT_TRUE(relativelyEqual(pqh.q1, brute.q1, 1e-6)) << pqh.q1 << " " << brute.q1;
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

TEST(SupportMethod, NearlyDegenerateInputFailsSafelyOrFallsBackToQhull) {
  // Every GWS point duplicated with a tiny perturbation: the hull has sliver facets whose
  // planes rounding cannot fix. The engine may give up (a status, never a wrong value); with
  // the default qhull fallback the result is brute's.
  std::mt19937_64 random(41);
  std::normal_distribution<double> g;
  SupportMethodOptions engine_only;
  engine_only.qhull_fallback = false;
  PartialHull engine;
  int cases = 0, engine_failures = 0, fell_back = 0;
  for (double noise : {1e-12, 1e-10, 1e-8}) {
    for (int trial = 0; trial < 20; ++trial) {
      const WrenchPoints base = randomGws(4, 8, 0.5, 0.3, random);
      WrenchPoints gws(2 * base.rows(), 6);
      gws << base, base;
      for (Eigen::Index i = 0; i < gws.rows(); ++i)
        for (int k = 0; k < 6; ++k) gws(i, k) += noise * g(random);
      const GraspQuality brute = bruteForceQuality(gws, gws.topRows(0), MetricSelection{true, false});
      if (brute.status == QualityStatus::kNumericalFailure) continue;
      ++cases;
      const GraspQuality alone = partialHullQ1(engine, gws, engine_only);
      if (alone.status == QualityStatus::kNumericalFailure) {
        ++engine_failures;
        EXPECT_FALSE(alone.force_closure);
        EXPECT_EQ(alone.q1, 0.0);
        EXPECT_FALSE(alone.message.empty());
      } else {
        EXPECT_EQ(alone.force_closure, brute.force_closure) << "noise " << noise;
        // within the engine's distance tolerance (1e-11 * scale) of brute's value
        if (brute.force_closure) {
          EXPECT_NEAR(alone.q1, brute.q1, 1e-10) << "noise " << noise;
        }
      }
      const GraspQuality fallback = partialHullQ1(engine, gws);
      EXPECT_NE(fallback.status, QualityStatus::kNumericalFailure) << fallback.message;
      EXPECT_EQ(fallback.force_closure, brute.force_closure);
      if (brute.force_closure) {
        EXPECT_NEAR(fallback.q1, brute.q1, 1e-10);
      }
      fell_back += fallback.full_hull_facets > 0;
    }
  }
  std::cout << "[support] nearly duplicated points: engine failures " << engine_failures << " of " << cases
            << ", qhull fallbacks " << fell_back << "\n";
  EXPECT_EQ(fell_back, engine_failures);
  EXPECT_GE(cases, 50);
}

TEST(SupportMethod, SupportFunctions) {
  // Ball.
  EXPECT_EQ(BallSupport(2.0)(Wrench::UnitX()), 2.0);
  EXPECT_THROW(BallSupport(0.0), InputError);
  EXPECT_THROW(BallSupport(std::numeric_limits<double>::quiet_NaN()), InputError);
  // Point set: h(n) = max v . n, checked against brute's supportFunction, across block borders.
  std::mt19937_64 random(9);
  const WrenchPoints points = randomOws(70, 8, 0.5, random);  // 560 points: 2 full blocks + rest
  const PointSetSupport h(points);
  EXPECT_EQ(h.size(), 560);
  WrenchPoints directions(20, 6);
  std::normal_distribution<double> g;
  for (int i = 0; i < 20; ++i) {
    Wrench n;
    for (int k = 0; k < 6; ++k) n[k] = g(random);
    directions.row(i) = n.normalized().transpose();
  }
  const Eigen::VectorXd reference = supportFunction(points, directions);
  for (int i = 0; i < 20; ++i) EXPECT_DOUBLE_EQ(h(directions.row(i).transpose()), reference(i));
  EXPECT_THROW(PointSetSupport(points.topRows(0)), InputError);
  WrenchPoints bad = points.topRows(3);
  bad(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(PointSetSupport{bad}, InputError);
  // Ellipsoid: h(n) = sqrt(n^T A^-1 n); for a diagonal A the semi-axes are 1/sqrt(a_ii).
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Identity();
  a(0, 0) = 4.0;
  a(5, 5) = 0.25;
  const EllipsoidSupport e(a);
  EXPECT_NEAR(e(Wrench::Unit(0)), 0.5, 1e-15);
  EXPECT_NEAR(e(Wrench::Unit(5)), 2.0, 1e-15);
  const Eigen::Matrix<double, 6, 6> shape = randomShape(random);
  const EllipsoidSupport e2(shape);
  const Wrench n = directions.row(0).transpose();
  EXPECT_NEAR(e2(n), std::sqrt(n.dot(shape.inverse() * n)), 1e-12);
  Eigen::Matrix<double, 6, 6> indefinite = Eigen::Matrix<double, 6, 6>::Identity();
  indefinite(2, 2) = -1.0;
  EXPECT_THROW(EllipsoidSupport{indefinite}, InputError);
  Eigen::Matrix<double, 6, 6> asymmetric = Eigen::Matrix<double, 6, 6>::Identity();
  asymmetric(0, 1) = 0.5;
  EXPECT_THROW(EllipsoidSupport{asymmetric}, InputError);
}

TEST(SupportMethod, ReportsMethodEffortAndStatuses) {
  std::mt19937_64 random(12);
  WrenchPoints gws;
  GraspQuality r;
  do {
    gws = randomGws(4, 8, 0.5, 0.0, random);
    r = partialHullQ1(gws);
  } while (!r.force_closure);
  EXPECT_EQ(r.status, QualityStatus::kOk);
  EXPECT_EQ(r.method, Method::kPqh);
  EXPECT_GE(r.facets_built, 7u);
  EXPECT_EQ(r.full_hull_facets, 0u);
  EXPECT_GT(r.q1, 0.0);
  // Q_OWS without an OWS is degenerate input.
  const GraspQuality no_ows = supportMethodQuality(gws, nullptr, MetricSelection{true, true});
  EXPECT_EQ(no_ows.status, QualityStatus::kDegenerateInput);
  // Only Q1 through the combined entry point.
  const GraspQuality only_q1 = supportMethodQuality(gws, nullptr, MetricSelection{true, false});
  EXPECT_EQ(only_q1.status, QualityStatus::kOk);
  EXPECT_EQ(only_q1.method, Method::kSupport);
  EXPECT_DOUBLE_EQ(only_q1.q1, r.q1);
  // A disturbance set on the far side of every facet normal (h <= 0 everywhere is impossible for
  // a full-dimensional GWS around the origin, but a single point v gives h(n) = v.n <= 0 on half
  // of the directions: such facets never constrain Q_K).
  WrenchPoints single(1, 6);
  single.row(0) = gws.colwise().mean();
  const PointSetSupport one(single);
  const GraspQuality q = supportQuality(gws, one, Metric::kQows);
  ASSERT_EQ(q.status, QualityStatus::kOk) << q.message;
  const ConvexHull hull = convexHull6(gws);
  double expected = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < hull.normals.rows(); ++j) {
    const double h = hull.normals.row(j).dot(single.row(0));
    if (h > 0) expected = std::min(expected, hull.offsets(j) / h);
  }
  EXPECT_TRUE(relativelyEqual(q.qows, expected, 1e-9)) << q.qows << " vs " << expected;
  // Non-finite input throws.
  WrenchPoints bad = gws;
  bad(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(partialHullQ1(bad), InputError);
  // Not force closure: every metric 0 and a message.
  const GraspQuality two = partialHullQ1(randomGws(2, 8, 0.5, 0.0, random));
  EXPECT_EQ(two.status, QualityStatus::kNotForceClosure);
  EXPECT_FALSE(two.force_closure);
  EXPECT_EQ(two.q1, 0.0);
  EXPECT_FALSE(two.message.empty());
}

TEST(SupportMethod, QowsIsInvariantUnderTorqueScaling) {
  // Q_OWS does not depend on the torque scale (GWS and OWS scaled alike); Q1 does.
  std::mt19937_64 random(31);
  const WrenchPoints ows = randomOws(30, 8, 0.5, random);
  int checked = 0;
  for (int trial = 0; trial < 100 && checked < 5; ++trial) {
    const WrenchPoints gws = randomGws(4, 8, 0.5, 0.0, random);
    const PointSetSupport h(ows);
    const GraspQuality a = supportQuality(gws, h, Metric::kQows);
    if (!a.force_closure) continue;
    WrenchPoints gws2 = gws, ows2 = ows;
    gws2.rightCols(3) *= 3.0;
    ows2.rightCols(3) *= 3.0;
    const GraspQuality b = supportQuality(gws2, PointSetSupport(ows2), Metric::kQows);
    ASSERT_TRUE(b.force_closure);
    EXPECT_TRUE(relativelyEqual(a.qows, b.qows, 1e-9)) << a.qows << " vs " << b.qows;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

}  // namespace
}  // namespace graspq

namespace graspq {
namespace {

// The indexed support (SurfaceSupportIndex with its bound levels) gives the same Q_OWS as a plain
// scan, and as brute, on random grasps of a round OWS: points on a sphere with radial normals are
// the case where nearly every point is extreme and the index's bounds are loosest. Every third
// group of cone edges repeats an earlier arm with another normal (the groups of a "face" OWS
// share arms), which the index must handle. The statistics count what the method did.
TEST(SupportMethod, IndexedSupportAgreesWithScanOnRoundOws) {
  std::mt19937_64 random(1313);
  const int d = 8;
  std::vector<Wrench> rows;
  std::vector<Eigen::Vector3d> arm_list;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p = i % 3 == 2 ? arm_list[static_cast<std::size_t>(random() % arm_list.size())] : randomUnit(random);
    const Eigen::Vector3d outward = i % 3 == 2 ? randomUnit(random) : p;
    appendCone(p, outward, 0.5, d, rows);
    arm_list.push_back(p);
  }
  const WrenchPoints ows = toPoints(rows);
  Points3 arms(static_cast<Eigen::Index>(arm_list.size()), 3);
  for (std::size_t i = 0; i < arm_list.size(); ++i) arms.row(static_cast<Eigen::Index>(i)) = arm_list[i].transpose();
  const SurfaceSupportIndex index(ows, d, arms);
  const IndexedPointSupport indexed(index);
  const PointSetSupport scan(ows);
  PartialHull engine;
  int force_closure = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 3 + trial % 3;
    // Half of the grasps symmetric (contacts at the vertices of a regular polygon or a
    // tetrahedron, radial normals): many facets with equal keys.
    std::vector<Contact3> contacts;
    if (trial % 2 == 0) {
      const Eigen::Vector3d axis = randomUnit(random), t1 = axis.unitOrthogonal(), t2 = axis.cross(t1);
      for (int i = 0; i < n; ++i) {
        const double th = 2.0 * M_PI * i / n;
        const Eigen::Vector3d p = std::cos(th) * t1 + std::sin(th) * t2;
        contacts.push_back({p, p});
      }
    } else {
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d p = randomUnit(random);
        contacts.push_back({p, (p + 0.3 * randomUnit(random)).normalized()});
      }
    }
    const double mu = trial % 4 == 0 ? 1.0 : 0.5;
    const WrenchPoints gws = gwsOf(contacts, mu, d);
    SupportStats stats;
    GraspQuality fast;
    {
      const SupportStatsScope scope(stats);
      fast = supportQuality(engine, gws, indexed, Metric::kQows);
    }
    const GraspQuality slow = supportQuality(engine, gws, scan, Metric::kQows);
    ASSERT_EQ(fast.status, slow.status) << fast.message << " / " << slow.message;
    ASSERT_EQ(fast.force_closure, slow.force_closure);
    EXPECT_EQ(stats.evaluations, 1u);
    EXPECT_EQ(stats.facets_built, fast.facets_built);
    if (!fast.force_closure) continue;
    ++force_closure;
    EXPECT_TRUE(relativelyEqual(fast.qows, slow.qows, 1e-12)) << trial << ": " << fast.qows << " vs " << slow.qows;
    EXPECT_GE(stats.exact_queries, 1u);
    EXPECT_GE(stats.nodes_visited, stats.exact_queries);
    EXPECT_GT(stats.points_scanned, 0u);
    if (trial % 10 == 1) {
      const GraspQuality brute = bruteForceQuality(gws, ows, MetricSelection{false, true});
      ASSERT_TRUE(brute.force_closure);
      EXPECT_TRUE(relativelyEqual(fast.qows, brute.qows, 1e-9)) << trial;
    }
  }
  EXPECT_GE(force_closure, 50);
}

TEST(SupportMethod, StatisticsAreCollectedOnlyInsideAScope) {
  std::mt19937_64 random(7);
  const WrenchPoints ows = randomOws(40, 8, 0.5, random);
  const PointSetSupport ows_support(ows);
  WrenchPoints gws;
  for (int trial = 0; trial < 100; ++trial) {
    gws = randomGws(4, 8, 0.5, 0.3, random);
    if (partialHullQ1(gws).force_closure) break;
  }
  ASSERT_TRUE(partialHullQ1(gws).force_closure);
  SupportStats outer, inner;
  EXPECT_EQ(SupportStatsScope::active(), nullptr);
  {
    const SupportStatsScope a(outer);
    supportQuality(gws, ows_support, Metric::kQows);
    {
      const SupportStatsScope b(inner);
      EXPECT_EQ(SupportStatsScope::active(), &inner);
      const GraspQuality q = supportMethodQuality(gws, &ows_support, MetricSelection{true, true});
      EXPECT_EQ(inner.facets_built, q.facets_built);
    }
    EXPECT_EQ(SupportStatsScope::active(), &outer);
  }
  EXPECT_EQ(SupportStatsScope::active(), nullptr);
  supportQuality(gws, ows_support, Metric::kQows);  // not counted
  EXPECT_EQ(outer.evaluations, 1u);
  EXPECT_EQ(inner.evaluations, 1u);
  EXPECT_GE(outer.exact_queries, 1u);
  EXPECT_EQ(outer.points_scanned, outer.exact_queries * static_cast<std::size_t>(ows.rows()));  // a scan per query
  EXPECT_EQ(outer.bound_queries, 0u);  // PointSetSupport has no bound levels
  SupportStats sum = outer;
  sum += inner;
  EXPECT_EQ(sum.evaluations, 2u);
  EXPECT_EQ(sum.facets_built, outer.facets_built + inner.facets_built);
}

// A round OWS of `groups` sphere points with radial normals, and its arms (for SurfaceSupportIndex).
struct RoundOws {
  WrenchPoints points;
  Points3 arms;
};

RoundOws roundOws(int groups, int d, std::mt19937_64& random) {
  std::vector<Wrench> rows;
  RoundOws ows;
  ows.arms.resize(groups, 3);
  for (int i = 0; i < groups; ++i) {
    const Eigen::Vector3d p = randomUnit(random);
    appendCone(p, p, 0.5, d, rows);
    ows.arms.row(i) = p.transpose();
  }
  ows.points = toPoints(rows);
  return ows;
}

// Inherited first-level bounds (HullFacet::support_bound, sublinearity of h): after a run, every
// alive facet's bound is at least the exact support at its normal, on a flat-scanned OWS and on a
// tree-searched one; and the bounds were inherited (the test would pass vacuously otherwise).
TEST(SupportMethod, InheritedSupportBoundsAreUpperBounds) {
  std::mt19937_64 random(2027);
  const int d = 8;
  for (const int groups : {60, 400}) {  // 480 points: flat scan; 3,200: the tree
    const RoundOws ows = roundOws(groups, d, random);
    const SurfaceSupportIndex index(ows.points, d, ows.arms);
    const IndexedPointSupport indexed(index);
    const PointSetSupport scan(ows.points);
    ASSERT_GT(indexed.magnitude(), 0.0);
    ASSERT_LT(indexed.magnitude(), 1e3);
    PartialHull engine;
    std::size_t inherited_alive = 0, inherited_queries = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const WrenchPoints gws = randomGws(3 + trial % 3, d, 0.5, 0.3, random);
      SupportStats stats;
      GraspQuality fast;
      {
        const SupportStatsScope scope(stats);
        fast = supportQuality(engine, gws, indexed, Metric::kQows);
      }
      inherited_queries += stats.inherited_bounds;
      if (fast.force_closure) {
        for (const FacetId id : engine.aliveFacets()) {
          const HullFacet& f = engine.facet(id);
          if (!(f.support_bound < std::numeric_limits<double>::infinity())) continue;
          ++inherited_alive;
          ASSERT_GE(f.support_bound, scan(f.normal) - 1e-14 * indexed.magnitude()) << groups << " " << trial;
        }
      }
      const GraspQuality slow = supportQuality(engine, gws, scan, Metric::kQows);
      ASSERT_EQ(fast.force_closure, slow.force_closure);
      if (fast.force_closure) {
        EXPECT_TRUE(relativelyEqual(fast.qows, slow.qows, 1e-12)) << trial;
      }
    }
    EXPECT_GT(inherited_alive, 100u) << groups;
    EXPECT_GT(inherited_queries, 100u) << groups;
  }
}

// A support bound belongs to the key that computed it: a second minimize on the same hull with
// another support function starts from none. (A tiny ball first leaves bounds far below the OWS's
// support on the facets; inheriting them would give a wrong, too large Q_OWS.)
TEST(SupportMethod, SupportBoundsDoNotLeakBetweenKeys) {
  std::mt19937_64 random(99);
  const int d = 8;
  const RoundOws ows = roundOws(100, d, random);
  const SurfaceSupportIndex index(ows.points, d, ows.arms);
  const IndexedPointSupport indexed(index);
  const PointSetSupport scan(ows.points);
  const BallSupport tiny(1e-3);
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const WrenchPoints gws = randomGws(4, d, 0.5, 0.3, random);
    const GraspQuality reference = supportQuality(gws, scan, Metric::kQows);
    if (!reference.force_closure) continue;
    PartialHull engine;
    ASSERT_EQ(engine.reset(gws), PartialHullStatus::kOk);
    ASSERT_EQ(engine.containOrigin(1e-10), PartialHullStatus::kOk);
    const SupportKey first(tiny), second(indexed);
    ASSERT_TRUE(engine.minimize(first).converged);
    const MinimizeResult r = engine.minimize(second);
    ASSERT_TRUE(r.converged);
    EXPECT_TRUE(relativelyEqual(r.key, reference.qows, 1e-12)) << trial << ": " << r.key << " vs " << reference.qows;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// A direction within IndexedPointSupport::kNearDuplicate of one of its last 16 exact answers
// takes that answer's point, without a search: the value at the new direction, within
// 2 S kNearDuplicate of h there. One further off, or older than 16 answers, is searched.
TEST(SupportMethod, NearlyIdenticalNormalsTakeARecentAnswersPoint) {
  std::mt19937_64 random(41);
  const int d = 8;
  const RoundOws ows = roundOws(400, d, random);
  const SurfaceSupportIndexOptions tree{.flat_scan_points = 0, .flat_probe_bytes = 0};
  const SurfaceSupportIndex index(ows.points, d, ows.arms, tree);
  ASSERT_FALSE(index.scansFlat());
  const PointSetSupport scan(ows.points);
  const IndexedPointSupport indexed(index);
  const double slack = 2.0 * index.magnitude() * IndexedPointSupport::kNearDuplicate;
  std::vector<Wrench> directions;
  for (int j = 0; j < 20; ++j) directions.push_back(testing::randomDirection(random));
  SupportStats stats;
  const SupportStatsScope scope(stats);
  for (int j = 0; j < 16; ++j) EXPECT_NEAR(indexed(directions[j]), scan(directions[j]), 1e-13);
  const std::size_t visited = stats.nodes_visited;
  for (int j = 0; j < 16; ++j) {
    SCOPED_TRACE(j);
    Wrench near = directions[j];
    near(j % 6) += (j % 2 == 0 ? 1.0 : -1.0) * IndexedPointSupport::kNearDuplicate;  // as a rounded normal differs
    const double h = scan(near), got = indexed(near);
    EXPECT_LE(got, h + 1e-13) << "a point's value: never above h";
    EXPECT_GE(got, h - slack);
    EXPECT_EQ(stats.nodes_visited, visited) << "no search";
  }
  // Farther than kNearDuplicate: a search, exact.
  Wrench apart = directions[3];
  apart(0) += 1e3 * IndexedPointSupport::kNearDuplicate;
  EXPECT_NEAR(indexed(apart), scan(apart), 1e-13);
  EXPECT_GT(stats.nodes_visited, visited);
  // 17 answers later, the first is forgotten: searched again.
  for (int j = 16; j < 20; ++j) indexed(directions[j]);
  for (int j = 0; j < 12; ++j) indexed(directions[(j + 5) % 16] * 0.5 + directions[(j + 7) % 16] * 0.5);
  const std::size_t before = stats.nodes_visited;
  EXPECT_NEAR(indexed(directions[0]), scan(directions[0]), 1e-13);
  EXPECT_GT(stats.nodes_visited, before);
}

}  // namespace
}  // namespace graspq
