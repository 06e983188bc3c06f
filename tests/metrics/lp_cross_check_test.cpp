// An independent cross-check of the qhull reference (`brute`) by linear programming (GLPK): for
// every OWS point v the exit scale r(v) = max { t : t v in GWS } of its ray is an LP that builds no
// hull, and under force closure Q_OWS = min_v r(v) with r(v) >= Q_OWS for every v
// (tests/support/lp_ray.h has the derivation). Force closure itself is decided by LPs too.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "graspq/grasp/grasped_object.h"
#include "graspq/hull/convex_hull.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/wrench/wrench_space.h"
#include "support/lp_ray.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq::testing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// LP (GLPK's optimal basis re-solved and verified in long double) against qhull (floating
/// point): relative agreement asked of every compared value. Measured: at most about 7e-14 (the
/// tests print it); this leaves room for qhull's rounding on other inputs and platforms.
constexpr double kRelativeTolerance = 1e-11;
/// The LP's own uncertainty: its dual certificate (an upper bound) against its primal value.
constexpr double kCertificateGap = 1e-12;
/// Grasps whose smallest facet offset (qhull) or LP axis margin is this close to 0 are too close
/// to the force-closure boundary for the two decisions (qhull's, with its force_closure_tolerance
/// 1e-10, and the LP's) to be compared. They are common with 3 contacts: the wrenches of contacts
/// i and j have no moment about the line p_i p_j, so when every edge of the third cone has a
/// moment of one sign about it, that linear hyperplane supports the GWS and the origin lies
/// exactly on the boundary (offsets of +-1e-17 after rounding).
constexpr double kForceClosureBand = 1e-8;

double relativeError(double value, double reference) {
  return std::abs(value - reference) / std::max(std::abs(reference), 1e-300);
}

/// r(v) from the qhull facets: min over facets with n_j . v > 0 of o_j / (n_j . v).
double hullRayExit(const ConvexHull& hull, const Wrench& v) {
  double r = kInf;
  for (Eigen::Index j = 0; j < hull.normals.rows(); ++j) {
    const double dot = hull.normals.row(j).dot(v.transpose());
    if (dot > 0.0) r = std::min(r, hull.offsets(j) / dot);
  }
  return r;
}

Wrench cubeVertex(int mask, const Wrench& shift) {
  Wrench w;
  for (int k = 0; k < 6; ++k) w(k) = (mask >> k & 1) ? 1.0 : -1.0;
  return w + shift;
}

/// The 64 vertices of the cube [-1, 1]^6 moved by `shift`.
WrenchPoints cube(const Wrench& shift = Wrench::Zero()) {
  WrenchPoints points(64, 6);
  for (int mask = 0; mask < 64; ++mask) points.row(mask) = cubeVertex(mask, shift).transpose();
  return points;
}

Wrench axis(int k, double sign = 1.0) {
  Wrench w = Wrench::Zero();
  w(k) = sign;
  return w;
}

// ---------------------------------------------------------------------------------------------
// The LP helpers on polytopes whose answers are known in closed form.

TEST(LpCrossCheck, RayExitScaleOnCube) {
  const WrenchPoints points = cube();
  RayExitLP lp(points);
  EXPECT_EQ(lp.exitScale(axis(0)), 1.0);
  EXPECT_EQ(lp.exitScale(axis(5, -1.0)), 1.0);
  EXPECT_EQ(lp.exitScale(0.5 * axis(2)), 2.0);
  EXPECT_EQ(lp.exitScale(Wrench::Ones()), 1.0);
  Wrench v = Wrench::Zero();
  v(1) = 0.6;
  v(4) = -0.8;
  EXPECT_DOUBLE_EQ(lp.exitScale(v), 1.25);  // the face x4 = -1 is reached first
  EXPECT_EQ(lp.exitScale(Wrench::Zero()), kInf);  // 0 in conv(G): t unconstrained
  EXPECT_EQ(rayExitScaleLP(points, axis(3)), 1.0);
  EXPECT_EQ(axisRayMarginLP(points), 1.0);
  EXPECT_TRUE(originStrictlyInsideLP(points));
  EXPECT_DOUBLE_EQ(positiveCombinationMarginLP(points), 1.0 / 64.0);  // the uniform combination
  // Every refinement agrees on integral data (glp_exact is exact on it).
  EXPECT_NEAR(rayExitScaleLP(points, v, {.refinement = LpRefinement::kNone}), 1.25, 1e-12);
  EXPECT_EQ(rayExitScaleLP(points, v, {.refinement = LpRefinement::kGlpExact}), 1.25);
  const RayExit exit = lp.exit(v);
  EXPECT_DOUBLE_EQ(exit.upper_bound, 1.25);
  EXPECT_NEAR((exit.exit_normal + axis(4)).norm(), 0.0, 1e-15);  // leaves through x4 = -1
}

TEST(LpCrossCheck, OriginOnTheBoundaryGivesZeroMargins) {
  const WrenchPoints points = cube(axis(0));  // [0, 2] x [-1, 1]^5: the origin is on a facet
  RayExitLP lp(points);
  EXPECT_EQ(lp.exitScale(axis(0)), 2.0);
  EXPECT_EQ(lp.exitScale(axis(0, -1.0)), 0.0);  // leaves at once through the facet x0 = 0
  EXPECT_EQ(lp.exitScale(axis(1)), 1.0);
  EXPECT_EQ(axisRayMarginLP(points), 0.0);
  EXPECT_FALSE(originStrictlyInsideLP(points));
  // 0: the origin is a combination of the facet's vertices only (exactly so by glp_exact; the
  // verified basis is re-solved in long double, so to rounding).
  EXPECT_NEAR(positiveCombinationMarginLP(points), 0.0, 1e-18);
  EXPECT_EQ(positiveCombinationMarginLP(points, {.refinement = LpRefinement::kGlpExact}), 0.0);
}

TEST(LpCrossCheck, OriginOutsideGivesNegativeOrInfeasibleRays) {
  const WrenchPoints points = cube(3.0 * axis(0));  // [2, 4] x [-1, 1]^5
  RayExitLP lp(points);
  EXPECT_EQ(lp.exitScale(axis(0)), 4.0);        // crosses conv(G) ahead: enters at 2, leaves at 4
  EXPECT_EQ(lp.exitScale(axis(0, -1.0)), -2.0);  // conv(G) is behind the origin
  EXPECT_EQ(lp.exitScale(axis(1)), -kInf);      // the line misses conv(G): infeasible LP
  EXPECT_EQ(lp.exitScale(Wrench::Zero()), -kInf);
  EXPECT_EQ(axisRayMarginLP(points), -kInf);
  EXPECT_FALSE(originStrictlyInsideLP(points));
  const double s = positiveCombinationMarginLP(points);  // origin in the affine hull, not in conv
  EXPECT_LT(s, 0.0);
  EXPECT_GT(s, -kInf);
}

TEST(LpCrossCheck, FlatPointSetsAreNotForceClosure) {
  // A 5-D cube in x5 = 0: the origin is in its relative interior, so the positive-combination
  // margin is positive, and only the rank (or the axis rays) tells that it is not interior.
  WrenchPoints flat = cube();
  flat.col(5).setZero();
  EXPECT_EQ(axisRayMarginLP(flat), 0.0);  // r(+-e5) = 0
  EXPECT_FALSE(originStrictlyInsideLP(flat));
  EXPECT_GT(positiveCombinationMarginLP(flat), 0.0);
  EXPECT_LT(numericalRank(flat, 1e-10), 6);
  // In the hyperplane x5 = 1 the origin is not even in the affine hull.
  flat.col(5).setOnes();
  EXPECT_EQ(positiveCombinationMarginLP(flat), -kInf);
  EXPECT_EQ(axisRayMarginLP(flat), -kInf);
}

TEST(LpCrossCheck, InvalidInputThrows) {
  EXPECT_THROW(RayExitLP(WrenchPoints(0, 6)), std::runtime_error);
  WrenchPoints bad = cube();
  bad(3, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RayExitLP{bad}, std::runtime_error);
  EXPECT_THROW(positiveCombinationMarginLP(bad), std::runtime_error);
  RayExitLP lp(cube());
  Wrench v = axis(0);
  v(1) = kInf;
  EXPECT_THROW(lp.exitScale(v), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
// Seeded random grasps on small generated meshes.

constexpr std::array<int, 4> kContactCounts{3, 4, 5, 6};
constexpr std::array<double, 3> kFrictions{0.3, 0.5, 1.0};
constexpr std::array<int, 3> kConeEdges{4, 6, 8};

struct Shape {
  std::string name;
  std::unique_ptr<GraspedObject> object;
};

/// Small meshes, so that the OWS has a few hundred points: 42 vertices (spheres), 26 (box).
const std::vector<Shape>& shapes() {
  static const std::vector<Shape> kShapes = [] {
    std::vector<Shape> s;
    s.push_back({"icosphere(1)", std::make_unique<GraspedObject>(icosphere(1))});
    s.push_back({"ellipsoid(1; 1, 0.7, 0.45)", std::make_unique<GraspedObject>(ellipsoid(1, 1.0, 0.7, 0.45))});
    s.push_back({"box(1, 0.6, 0.35; 2)", std::make_unique<GraspedObject>(box(1.0, 0.6, 0.35, 2))});
    return s;
  }();
  return kShapes;
}

struct GraspCase {
  int shape = 0;
  int contacts = 0;
  int friction_index = 0;
  int edges_index = 0;
  FrictionModel model;
  WrenchPoints gws;
  const WrenchPoints* ows = nullptr;
  GraspQuality brute;
  std::string label;
};

/// Attempt a: every (shape, n, mu, d) combination once per 108 attempts, fresh random contacts.
GraspCase sampleGrasp(int attempt, std::mt19937_64& random) {
  GraspCase c;
  c.shape = attempt % 3;
  c.contacts = kContactCounts[static_cast<std::size_t>(attempt / 3 % 4)];
  c.friction_index = attempt / 12 % 3;
  c.edges_index = attempt / 36 % 3;
  c.model.friction = kFrictions[static_cast<std::size_t>(c.friction_index)];
  c.model.cone_edges = kConeEdges[static_cast<std::size_t>(c.edges_index)];
  const GraspedObject& object = *shapes()[static_cast<std::size_t>(c.shape)].object;
  const double rho = object.properties().rho;
  const std::vector<Contact> contacts = randomContacts(object.mesh(), c.contacts, random);
  c.gws = graspWrenchPoints(contacts, object.properties().center_of_mass, c.model, rho);
  c.ows = &object.objectWrenchPoints(c.model, rho);
  c.brute = bruteForceQuality(c.gws, *c.ows, {});
  c.label = "attempt " + std::to_string(attempt) + " on " + shapes()[static_cast<std::size_t>(c.shape)].name +
            ", n = " + std::to_string(c.contacts) + ", mu = " + std::to_string(c.model.friction) +
            ", d = " + std::to_string(c.model.cone_edges);
  return c;
}

TEST(LpCrossCheck, QowsIsTheMinimumRayExitOverAllOwsPoints) {
  constexpr int kWantedForceClosure = 24;  // at least every combination once, then until this many
  constexpr int kMaxAttempts = 1000;
  std::mt19937_64 random(20240611);
  int attempts = 0, force_closure = 0, numerical_failures = 0;
  long points_checked = 0;
  double worst_min = 0.0, worst_point = 0.0, worst_q1 = 0.0, worst_gap = 0.0;
  std::array<int, 3> shape_seen{}, friction_seen{}, edges_seen{};
  std::array<int, 4> contacts_seen{};
  for (; attempts < kMaxAttempts && (attempts < 108 || force_closure < kWantedForceClosure); ++attempts) {
    const GraspCase c = sampleGrasp(attempts, random);
    if (c.brute.status == QualityStatus::kNumericalFailure) {
      // Reported, not silently wrong; counted and listed by ForceClosureAgreesWithLpCriteria.
      ++numerical_failures;
      continue;
    }
    if (!c.brute.force_closure) continue;
    SCOPED_TRACE(c.label);
    ++force_closure;
    ++shape_seen[static_cast<std::size_t>(c.shape)];
    ++contacts_seen[static_cast<std::size_t>(c.contacts - 3)];
    ++friction_seen[static_cast<std::size_t>(c.friction_index)];
    ++edges_seen[static_cast<std::size_t>(c.edges_index)];
    ASSERT_EQ(c.brute.status, QualityStatus::kOk) << c.brute.message;
    const double qows = c.brute.qows;
    ASSERT_GT(qows, 0.0);
    ASSERT_LT(qows, kInf);
    const ConvexHull hull = convexHull6(c.gws);
    ASSERT_EQ(hull.status, ConvexHullStatus::kOk) << hull.message;

    RayExitLP lp(c.gws);
    double min_exit = kInf;
    for (Eigen::Index i = 0; i < c.ows->rows(); ++i) {
      const Wrench v = c.ows->row(i).transpose();
      const RayExit exit = lp.exit(v);
      const double r = exit.scale;
      // The dual certificate: a plane through t = r that no GWS point is beyond.
      worst_gap = std::max(worst_gap, relativeError(exit.upper_bound, r));
      ASSERT_LE(relativeError(exit.upper_bound, r), kCertificateGap) << "OWS point " << i;
      ASSERT_GE(r, qows * (1.0 - kRelativeTolerance)) << "OWS point " << i << " leaves the GWS before Q_OWS";
      // Point by point, the LP agrees with the ray exit through qhull's facets.
      const double from_hull = hullRayExit(hull, v);
      worst_point = std::max(worst_point, relativeError(r, from_hull));
      ASSERT_LE(relativeError(r, from_hull), kRelativeTolerance) << "OWS point " << i << ": LP " << r
                                                                      << ", qhull facets " << from_hull;
      min_exit = std::min(min_exit, r);
      ++points_checked;
    }
    worst_min = std::max(worst_min, relativeError(min_exit, qows));
    EXPECT_LE(relativeError(min_exit, qows), kRelativeTolerance)
        << "min over OWS points of the LP ray exit " << min_exit << " vs brute Q_OWS " << qows;

    // Q1: r along the nearest facet's normal is its offset, and the axis margin brackets Q1.
    Eigen::Index nearest = 0;
    hull.offsets.minCoeff(&nearest);
    const double q1_ray = lp.exitScale(hull.normals.row(nearest).transpose());
    worst_q1 = std::max(worst_q1, relativeError(q1_ray, c.brute.q1));
    EXPECT_LE(relativeError(q1_ray, c.brute.q1), kRelativeTolerance) << "LP " << q1_ray << ", Q1 " << c.brute.q1;
    const double margin = axisRayMarginLP(c.gws);
    EXPECT_GE(margin, c.brute.q1 * (1.0 - kRelativeTolerance));
    EXPECT_LE(margin, std::sqrt(6.0) * c.brute.q1 * (1.0 + kRelativeTolerance));
  }
  EXPECT_GE(force_closure, kWantedForceClosure) << "only " << force_closure << " force-closure grasps in "
                                                << attempts << " attempts: the check would be vacuous";
  for (int s : shape_seen) EXPECT_GT(s, 0) << "a shape had no force-closure grasp";
  for (int s : contacts_seen) EXPECT_GT(s, 0) << "a contact count had no force-closure grasp";
  for (int s : friction_seen) EXPECT_GT(s, 0) << "a friction coefficient had no force-closure grasp";
  for (int s : edges_seen) EXPECT_GT(s, 0) << "a cone discretisation had no force-closure grasp";
  std::cout << "[ LpCrossCheck ] " << force_closure << " force-closure grasps of " << attempts << " attempts, "
            << points_checked << " OWS points; max relative difference LP vs brute: min over points "
            << worst_min << ", per point " << worst_point << ", Q1 " << worst_q1 << " (LP certificate gap "
            << worst_gap << "); " << numerical_failures
            << " brute numerical failures skipped\n";
  RecordProperty("force_closure_grasps", force_closure);
  RecordProperty("ows_points_checked", std::to_string(points_checked));
}

TEST(LpCrossCheck, ForceClosureAgreesWithLpCriteria) {
  constexpr int kAttempts = 216;  // every (shape, n, mu, d) combination twice
  std::mt19937_64 random(77);
  // Whether the origin is strictly inside conv(OWS), per (shape, mu, d): then a grasp that is not
  // force closure must have an OWS point whose ray leaves at r <= 0 (otherwise the points
  // r(v) v > 0 would surround the origin inside the GWS).
  std::array<std::array<std::array<int, 3>, 3>, 3> ows_surrounds_origin{};  // 0 unknown, 1 yes, 2 no
  int force_closure = 0, not_force_closure = 0, rank_deficient = 0, near_boundary = 0, ows_checked = 0;
  int numerical_failures = 0;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const GraspCase c = sampleGrasp(attempt, random);
    SCOPED_TRACE(c.label);
    const ConvexHull hull = convexHull6(c.gws);
    const int rank = numericalRank(c.gws, ConvexHullOptions{}.rank_tolerance);
    const double margin = axisRayMarginLP(c.gws);
    const double positive = positiveCombinationMarginLP(c.gws);
    if (c.brute.status == QualityStatus::kNumericalFailure) {
      // qhull failed on this input; the LP still decides it. Reported, not asserted: the reference
      // says so instead of returning a wrong value (docs/design.md section 3).
      ++numerical_failures;
      std::cout << "[ LpCrossCheck ] brute failed on " << c.label << " (" << c.brute.message << "); LP axis margin "
                << margin << ", positive-combination margin " << positive << ", rank " << rank << "\n";
      continue;
    }
    if (hull.status == ConvexHullStatus::kRankDeficient) {
      // Flat: never force closure for brute; the LP sees a zero (or negative) margin, up to the
      // rank tolerance.
      ++rank_deficient;
      EXPECT_FALSE(c.brute.force_closure);
      EXPECT_LT(margin, kForceClosureBand) << "rank " << hull.rank;
      continue;
    }
    ASSERT_EQ(hull.status, ConvexHullStatus::kOk) << hull.message;
    const double min_offset = hull.offsets.minCoeff();
    if (std::abs(min_offset) < kForceClosureBand || std::abs(margin) < kForceClosureBand) {
      ++near_boundary;  // too close to call for two floating-point decisions
      EXPECT_LT(margin, std::sqrt(6.0) * kForceClosureBand) << "the LP sees the origin clearly inside";
      std::cout << "[ LpCrossCheck ] near the force-closure boundary: " << c.label << ": qhull min offset " << min_offset
                << ", LP axis margin " << margin << ", positive-combination margin " << positive << "\n";
      continue;
    }
    const bool lp_axis = margin > 0.0;
    const bool lp_positive = positive > 0.0 && rank == 6;
    EXPECT_EQ(c.brute.force_closure, lp_axis) << "axis-ray LP margin " << margin << ", qhull min offset " << min_offset;
    EXPECT_EQ(c.brute.force_closure, lp_positive) << "positive-combination LP margin " << positive << ", rank " << rank;
    if (c.brute.force_closure) {
      ++force_closure;
      continue;
    }
    ++not_force_closure;
    EXPECT_EQ(c.brute.qows, 0.0);
    EXPECT_EQ(c.brute.q1, 0.0);
    int& surrounds = ows_surrounds_origin[static_cast<std::size_t>(c.shape)][static_cast<std::size_t>(c.friction_index)]
                                         [static_cast<std::size_t>(c.edges_index)];
    if (surrounds == 0) surrounds = originStrictlyInsideLP(*c.ows) ? 1 : 2;
    if (surrounds != 1) continue;
    RayExitLP lp(c.gws);
    double min_exit = kInf;
    for (Eigen::Index i = 0; i < c.ows->rows() && min_exit > 0.0; ++i) {
      min_exit = std::min(min_exit, lp.exitScale(c.ows->row(i).transpose()));
    }
    EXPECT_LE(min_exit, 0.0) << "every OWS ray leaves a GWS that qhull says does not contain the origin";
    ++ows_checked;
  }
  EXPECT_GE(force_closure, 15);
  EXPECT_GE(not_force_closure, 50);
  EXPECT_GE(ows_checked, 50) << "the OWS of the generated shapes should surround the origin";
  EXPECT_LE(near_boundary, kAttempts / 20) << "suspiciously many grasps on the force-closure boundary";
  EXPECT_LE(numerical_failures, kAttempts / 20) << "qhull failed on many valid grasps";
  std::cout << "[ LpCrossCheck ] force closure agreed on " << force_closure + not_force_closure + rank_deficient
            << " grasps (" << force_closure << " force closure, " << not_force_closure << " not with rank 6, "
            << rank_deficient << " rank deficient; " << ows_checked << " with an OWS ray r <= 0), " << near_boundary
            << " within " << kForceClosureBand << " of the boundary skipped, " << numerical_failures
            << " brute numerical failures\n";
}

TEST(LpCrossCheck, RefinementsAgreeWithinTheirAccuracy) {
  // glp_simplex alone stops within GLPK's tolerances (about 1e-7); glp_exact solves exactly an LP
  // whose coefficients were rounded to short rationals (about 1e-10 relative), so it is off by
  // up to ~1e-9 on GWS data; the verified basis is exact to rounding.
  std::mt19937_64 random(99);
  int grasps = 0, points = 0;
  double worst_none = 0.0, worst_exact = 0.0;
  for (int attempt = 0; attempt < 300 && grasps < 4; ++attempt) {
    const GraspCase c = sampleGrasp(attempt, random);
    if (!c.brute.force_closure) continue;
    ++grasps;
    SCOPED_TRACE(c.label);
    RayExitLP verified(c.gws), plain(c.gws, {.refinement = LpRefinement::kNone}),
        exact(c.gws, {.refinement = LpRefinement::kGlpExact});
    for (Eigen::Index i = 0; i < c.ows->rows(); i += 3, ++points) {
      const Wrench v = c.ows->row(i).transpose();
      const double r = verified.exitScale(v);
      worst_none = std::max(worst_none, relativeError(plain.exitScale(v), r));
      worst_exact = std::max(worst_exact, relativeError(exact.exitScale(v), r));
    }
  }
  ASSERT_EQ(grasps, 4);
  EXPECT_LE(worst_none, 1e-6);
  EXPECT_LE(worst_exact, 1e-7);
  std::cout << "[ LpCrossCheck ] " << points << " rays: glp_simplex alone within " << worst_none
            << ", glp_exact within " << worst_exact << " (relative) of the verified basis\n";
}

// ---------------------------------------------------------------------------------------------
// Real meshes from data/meshes: a random sample of OWS points plus the point attaining Q_OWS.

void checkRealMesh(const std::string& name, std::uint64_t seed) {
  SCOPED_TRACE(name);
  const LoadedMesh loaded = loadMesh(dataDir() / "meshes" / name);
  const GraspedObject object(loaded.mesh);
  FrictionModel model;  // mu = 0.5, d = 8
  const double rho = object.properties().rho;
  const WrenchPoints& ows = object.objectWrenchPoints(model, rho);
  ASSERT_GT(ows.rows(), 200);
  constexpr int kWantedGrasps = 3;
  constexpr int kSampledPoints = 200;
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<Eigen::Index> pick(0, ows.rows() - 1);
  int grasps = 0, attempts = 0;
  double worst = 0.0;
  for (; grasps < kWantedGrasps && attempts < 300; ++attempts) {
    const std::vector<Contact> contacts = randomContacts(object.mesh(), 4, random);
    const WrenchPoints gws = graspWrenchPoints(contacts, object.properties().center_of_mass, model, rho);
    const GraspQuality brute = bruteForceQuality(gws, ows, {});
    if (!brute.force_closure) continue;
    ++grasps;
    ASSERT_EQ(brute.status, QualityStatus::kOk) << brute.message;
    // The OWS point attaining Q_OWS: the facet j* minimizing o_j / h(n_j), then the point
    // maximizing v . n_j*.
    const ConvexHull hull = convexHull6(gws);
    ASSERT_EQ(hull.status, ConvexHullStatus::kOk) << hull.message;
    const Eigen::VectorXd support = supportFunction(ows, hull.normals);
    Eigen::Index best_facet = -1;
    double best = kInf;
    for (Eigen::Index j = 0; j < support.size(); ++j) {
      if (support(j) > 0.0 && hull.offsets(j) / support(j) < best) {
        best = hull.offsets(j) / support(j);
        best_facet = j;
      }
    }
    ASSERT_GE(best_facet, 0);
    EXPECT_EQ(best, brute.qows);
    Eigen::Index best_point = 0;
    (ows * hull.normals.row(best_facet).transpose()).maxCoeff(&best_point);

    RayExitLP lp(gws);
    const double at_best = lp.exitScale(ows.row(best_point).transpose());
    worst = std::max(worst, relativeError(at_best, brute.qows));
    EXPECT_LE(relativeError(at_best, brute.qows), kRelativeTolerance)
        << "LP ray exit of the minimizing OWS point " << best_point << ": " << at_best << ", brute Q_OWS " << brute.qows;
    for (int k = 0; k < kSampledPoints; ++k) {
      const Eigen::Index i = pick(random);
      const Wrench v = ows.row(i).transpose();
      const RayExit exit = lp.exit(v);
      const double r = exit.scale;
      EXPECT_LE(relativeError(exit.upper_bound, r), kCertificateGap) << "OWS point " << i;
      EXPECT_GE(r, brute.qows * (1.0 - kRelativeTolerance)) << "OWS point " << i;
      const double from_hull = hullRayExit(hull, v);
      worst = std::max(worst, relativeError(r, from_hull));
      EXPECT_LE(relativeError(r, from_hull), kRelativeTolerance) << "OWS point " << i;
    }
  }
  EXPECT_EQ(grasps, kWantedGrasps) << "force-closure grasps found in " << attempts << " attempts";
  std::cout << "[ LpCrossCheck ] " << name << ": " << grasps << " force-closure grasps (" << attempts
            << " attempts), " << ows.rows() << " OWS points, " << kSampledPoints
            << " sampled + the minimizer each; max relative difference " << worst << "\n";
}

TEST(LpCrossCheck, SphereMesh) {
  checkRealMesh("sphere.off", 5);
}

TEST(LpCrossCheck, HelmetMesh) {
  checkRealMesh("helmet.off", 6);
}

}  // namespace
}  // namespace graspq::testing
