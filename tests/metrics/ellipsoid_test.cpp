#include "graspq/metrics/ellipsoid.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "graspq/grasp/grasped_object.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

WrenchPoints gaussianPoints(Eigen::Index count, std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  WrenchPoints points(count, 6);
  for (Eigen::Index i = 0; i < count; ++i) {
    for (int k = 0; k < 6; ++k) points(i, k) = normal(random);
  }
  return points;
}

/// v_i^T A v_i for every point.
Eigen::VectorXd quadraticForm(const WrenchPoints& points, const Matrix6& a) {
  return (points * a).cwiseProduct(points).rowwise().sum();
}

/// M(u) = sum_k u_k v_k v_k^T over the design the result reports.
Matrix6 designMatrix(const WrenchPoints& points, const OriginEllipsoid& e) {
  Matrix6 m = Matrix6::Zero();
  for (std::size_t k = 0; k < e.support.size(); ++k) {
    const Wrench v = points.row(e.support[k]).transpose();
    m += e.weights(static_cast<Eigen::Index>(k)) * v * v.transpose();
  }
  return m;
}

double relativeError(const Matrix6& a, const Matrix6& b) { return (a - b).norm() / b.norm(); }

/// The enclosing and optimality (Kiefer-Wolfowitz) conditions of a converged result, with the
/// parametrisation of OriginEllipsoid: A = M(u)^-1 / g_max and A^-1 = g_max M(u), where at the
/// optimum g_max = n = 6, i.e. A* = M(u*)^-1 / 6.
void expectOptimal(const WrenchPoints& points, const OriginEllipsoid& e, double epsilon) {
  ASSERT_EQ(e.status, EllipsoidStatus::kConverged) << e.message;
  ASSERT_TRUE(e.valid());
  // Enclosing, and touching: max_i v_i^T A v_i = 1.
  const Eigen::VectorXd q = quadraticForm(points, e.shape);
  EXPECT_LE(q.maxCoeff(), 1.0 + 1e-12);
  EXPECT_GE(q.maxCoeff(), 1.0 - 1e-12);
  // A design: weights >= 0 summing to 1, on valid indices.
  ASSERT_EQ(e.support.size(), static_cast<std::size_t>(e.weights.size()));
  ASSERT_GE(e.support.size(), 6u);
  EXPECT_GT(e.weights.minCoeff(), 0.0);
  EXPECT_NEAR(e.weights.sum(), 1.0, 1e-12);
  EXPECT_TRUE(std::is_sorted(e.support.begin(), e.support.end()));
  EXPECT_GE(e.support.front(), 0);
  EXPECT_LT(e.support.back(), points.rows());
  // Kiefer-Wolfowitz: with M = M(u), g_i = v_i^T M^-1 v_i <= n (1 + eps) for all i, and
  // g_i >= n (1 - eps) on the support; A^-1 = n M to eps.
  const Matrix6 m = designMatrix(points, e);
  const Matrix6 m_inverse = m.inverse();
  const Eigen::VectorXd g = quadraticForm(points, m_inverse);
  EXPECT_LE(g.maxCoeff(), 6.0 * (1.0 + epsilon) * (1.0 + 1e-12));
  EXPECT_GE(g.maxCoeff(), 6.0 * (1.0 - 1e-12)) << "sum_i u_i g_i = n, so max g >= n";
  for (int i : e.support) EXPECT_GE(g(i), 6.0 * (1.0 - epsilon) * (1.0 - 1e-12)) << "support point " << i;
  EXPECT_LT(relativeError(e.shape_inverse, 6.0 * m), epsilon * (1.0 + 1e-6) + 1e-12);
  EXPECT_LT(relativeError(e.shape_inverse, e.max_mahalanobis * m), 1e-12);
  EXPECT_LT(relativeError(e.shape * e.shape_inverse, Matrix6::Identity()), 1e-10);
  // The duality certificate: vol(E) / vol(MVEE) <= det(A)^(-1/2) / det(n M)^(1/2) <= (1+eps)^3.
  const double log_ratio = -0.5 * std::log(e.shape.determinant()) - 0.5 * std::log((6.0 * m).determinant());
  EXPECT_GE(log_ratio, -1e-10);
  EXPECT_LE(log_ratio, 3.0 * std::log1p(epsilon) + 1e-10);
  EXPECT_NEAR(std::log(e.volume_ratio_bound), log_ratio, 1e-9);
  EXPECT_NEAR(e.log_det_shape, std::log(e.shape.determinant()), 1e-9);
  EXPECT_NEAR(e.log_volume, std::log(std::pow(std::numbers::pi, 3) / 6.0) - 0.5 * e.log_det_shape, 1e-12);
}

/// The 12 vertices +-a_k e_k of an axis-aligned cross-polytope.
WrenchPoints crossPolytope(const Wrench& a) {
  WrenchPoints points = WrenchPoints::Zero(12, 6);
  for (int k = 0; k < 6; ++k) {
    points(2 * k, k) = a(k);
    points(2 * k + 1, k) = -a(k);
  }
  return points;
}

// The MVEE of +-a_k e_k is x^T diag(1/a_k^2) x <= 1: it touches every vertex, and the design
// u = 1/6 on each axis (split between +-) satisfies Kiefer-Wolfowitz with equality everywhere.
TEST(EllipsoidMvee, CrossPolytopeClosedForm) {
  const Wrench a = (Wrench() << 1.0, 0.5, 2.0, 0.1, 3.0, 0.7).finished();
  const Matrix6 expected = a.cwiseAbs2().cwiseInverse().asDiagonal();
  const WrenchPoints points = crossPolytope(a);
  const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(points);
  expectOptimal(points, e, EllipsoidOptions{}.epsilon);
  EXPECT_LT(relativeError(e.shape, expected), 1e-12);
  EXPECT_LT(relativeError(e.shape_inverse, Matrix6(a.cwiseAbs2().asDiagonal())), 1e-12);
  // Each axis carries weight 1/6 in total (+a_k e_k and -a_k e_k give the same v v^T).
  Wrench axis_weight = Wrench::Zero();
  for (std::size_t k = 0; k < e.support.size(); ++k) axis_weight(e.support[k] / 2) += e.weights(static_cast<Eigen::Index>(k));
  EXPECT_LT((axis_weight - Wrench::Constant(1.0 / 6.0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(e.log_det_shape, -2.0 * a.array().log().sum(), 1e-12);
}

// Points strictly inside the MVEE do not change it: a cross-polytope, mapped by a random linear
// map L, plus 5,000 points inside its ellipsoid (some very close to the boundary, many longer
// than some vertices, so the spanning start picks interior points) still gives
// A = L^-T diag(1/a_k^2) L^-1, found through the working set and the full passes.
TEST(EllipsoidMvee, InteriorPointsDoNotChangeTheClosedForm) {
  std::mt19937_64 random(3);
  const Wrench a = (Wrench() << 1.0, 0.97, 1.03, 0.99, 1.02, 0.95).finished();
  EllipsoidOptions options;
  options.epsilon = 1e-10;
  long steps = 0;
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    WrenchPoints inside = gaussianPoints(5000, random).rowwise().normalized();
    std::uniform_real_distribution<double> radius(0.9, 0.999);
    for (Eigen::Index i = 0; i < inside.rows(); ++i) inside.row(i) *= radius(random);
    WrenchPoints points(inside.rows() + 12, 6);
    points.topRows(inside.rows()) = inside * Matrix6(a.asDiagonal());  // x^T diag(1/a^2) x < 1
    points.bottomRows(12) = crossPolytope(a);
    Matrix6 l = gaussianPoints(6, random);
    l += 3.0 * Matrix6::Identity();
    points = (points * l.transpose()).eval();  // rows x -> L x
    const Matrix6 l_inverse = l.inverse();
    const Matrix6 expected = l_inverse.transpose() * Matrix6(a.cwiseAbs2().cwiseInverse().asDiagonal()) * l_inverse;
    const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(points, options);
    expectOptimal(points, e, options.epsilon);
    // log det is strongly concave around the unique optimum: A is within ~sqrt(gap) of it.
    EXPECT_LT(relativeError(e.shape, expected), 1e-5);
    for (int i : e.support) EXPECT_GE(i, inside.rows()) << "an interior point got weight";
    steps += e.iterations;
  }
  EXPECT_GT(steps, 0) << "the test should exercise the iteration, not only the spanning start";
}

// The vertices {-1, 1}^6 of the cube: by its symmetry group the MVEE is the ball of radius
// sqrt(6), A = I / 6 (the optimal design is not unique: the uniform one is one of many).
TEST(EllipsoidMvee, HypercubeClosedForm) {
  WrenchPoints points(64, 6);
  for (int i = 0; i < 64; ++i) {
    for (int k = 0; k < 6; ++k) points(i, k) = (i >> k & 1) ? 1.0 : -1.0;
  }
  EllipsoidOptions options;
  options.epsilon = 1e-10;
  const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(points, options);
  expectOptimal(points, e, options.epsilon);
  EXPECT_LT(relativeError(e.shape, Matrix6::Identity() / 6.0), 1e-5);
}

// Six linearly independent points: the MVEE is the image of the cross-polytope case with a = 1,
// A = (L L^T)^-1 for the points as columns of L, all six with weight 1/6.
TEST(EllipsoidMvee, SixPointsGiveTheImageOfTheUnitCrossPolytope) {
  std::mt19937_64 random(4);
  const WrenchPoints points = gaussianPoints(6, random);  // rows: L^T
  const Matrix6 l = points.transpose();
  const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(points);
  expectOptimal(points, e, EllipsoidOptions{}.epsilon);
  EXPECT_LT(relativeError(e.shape_inverse, l * l.transpose()), 1e-10);
  EXPECT_LT((e.weights - Eigen::VectorXd::Constant(6, 1.0 / 6.0)).cwiseAbs().maxCoeff(), 1e-12);
}

// MVEE(L P) = L MVEE(P): A_LP = L^-T A_P L^-1 and A_LP^-1 = L A_P^-1 L^T.
TEST(EllipsoidMvee, CovariantUnderLinearMaps) {
  std::mt19937_64 random(5);
  EllipsoidOptions options;
  options.epsilon = 1e-10;
  for (int trial = 0; trial < 5; ++trial) {
    SCOPED_TRACE(trial);
    const WrenchPoints points = gaussianPoints(2000, random);
    Matrix6 l = gaussianPoints(6, random);
    l += 3.0 * Matrix6::Identity();  // comfortably invertible
    const WrenchPoints mapped = points * l.transpose();  // rows x -> L x
    const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(points, options);
    const OriginEllipsoid f = minimumVolumeEnclosingEllipsoid(mapped, options);
    expectOptimal(points, e, options.epsilon);
    expectOptimal(mapped, f, options.epsilon);
    EXPECT_LT(relativeError(f.shape_inverse, l * e.shape_inverse * l.transpose()), 1e-5);
    EXPECT_NEAR(f.log_det_shape, e.log_det_shape - 2.0 * std::log(std::abs(l.determinant())), 1e-5);
  }
}

// Varied clouds (Gaussian, on a sphere, heavy-tailed, anisotropic, with duplicates): enclosing,
// touching, and the Kiefer-Wolfowitz conditions to the default epsilon.
TEST(EllipsoidMvee, EnclosingAndOptimalOnRandomClouds) {
  std::mt19937_64 random(6);
  std::vector<WrenchPoints> clouds;
  clouds.push_back(gaussianPoints(3000, random));
  clouds.push_back(gaussianPoints(3000, random).rowwise().normalized());
  WrenchPoints heavy = gaussianPoints(3000, random);
  std::cauchy_distribution<double> cauchy;
  for (Eigen::Index i = 0; i < heavy.rows(); ++i) heavy.row(i) *= std::min(100.0, std::abs(cauchy(random)));
  clouds.push_back(heavy);
  const Wrench scales = (Wrench() << 1e3, 1.0, 1e-3, 10.0, 0.1, 1.0).finished();
  clouds.push_back(gaussianPoints(3000, random) * Matrix6(scales.asDiagonal()));
  WrenchPoints duplicated(4000, 6);
  duplicated.topRows(2000) = gaussianPoints(2000, random);
  duplicated.bottomRows(2000) = -duplicated.topRows(2000);
  clouds.push_back(duplicated);
  for (std::size_t c = 0; c < clouds.size(); ++c) {
    SCOPED_TRACE("cloud " + std::to_string(c));
    const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(clouds[c]);
    expectOptimal(clouds[c], e, EllipsoidOptions{}.epsilon);
    // Dual form of enclosing: h_E(n) >= max_i |v_i . n| in every direction.
    const WrenchPoints directions = gaussianPoints(50, random).rowwise().normalized();
    const Eigen::VectorXd h = ellipsoidSupportFunction(e, directions);
    const Eigen::VectorXd h_points = supportFunction(clouds[c], directions);
    const Eigen::VectorXd h_minus = supportFunction(-clouds[c], directions);
    for (Eigen::Index j = 0; j < directions.rows(); ++j) {
      EXPECT_GE(h(j), std::max(h_points(j), h_minus(j)) * (1.0 - 1e-12));
      EXPECT_NEAR(h(j), e.supportFunction(directions.row(j).transpose()), 1e-12 * h(j));
    }
  }
}

// Plain Wolfe-Atwood (no Newton steps) reaches the same ellipsoid, more slowly.
TEST(EllipsoidMvee, NewtonStepsChangeTheSpeedNotTheAnswer) {
  std::mt19937_64 random(7);
  const WrenchPoints points = gaussianPoints(2000, random);
  EllipsoidOptions plain;
  plain.epsilon = 1e-9;
  plain.newton_interval = 0;
  EllipsoidOptions newton = plain;
  newton.newton_interval = 10;
  const OriginEllipsoid a = minimumVolumeEnclosingEllipsoid(points, plain);
  const OriginEllipsoid b = minimumVolumeEnclosingEllipsoid(points, newton);
  expectOptimal(points, a, plain.epsilon);
  expectOptimal(points, b, newton.epsilon);
  EXPECT_EQ(a.newton_steps, 0);
  EXPECT_GT(b.newton_steps, 0);
  EXPECT_LT(relativeError(a.shape, b.shape), 1e-4);
  EXPECT_LT(b.iterations, a.iterations);
}

// The OWS of a generated mesh (1,296 points at d = 8) converges with few full passes.
TEST(EllipsoidMvee, ObjectWrenchSpaceOfAGeneratedMesh) {
  const GraspedObject object(testing::ellipsoid(2, 1.0, 0.6, 0.4));
  const WrenchPoints& ows = object.objectWrenchPoints({0.5, 8}, object.properties().rho);
  ASSERT_EQ(ows.rows(), 162 * 8);
  const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(ows);
  expectOptimal(ows, e, EllipsoidOptions{}.epsilon);
  EXPECT_LT(e.passes, 20);
  EXPECT_LT(e.working_set_size, ows.rows());
}

// Stopped early, the ellipsoid still encloses every point (A = M^-1 / g_max) and says how far
// from minimal it may be.
TEST(EllipsoidMvee, IterationLimitStillEncloses) {
  std::mt19937_64 random(8);
  const WrenchPoints points = gaussianPoints(2000, random);
  for (long limit : {0L, 1L, 5L}) {
    SCOPED_TRACE(limit);
    EllipsoidOptions options;
    options.max_iterations = limit;
    const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(points, options);
    ASSERT_EQ(e.status, EllipsoidStatus::kIterationLimit);
    EXPECT_TRUE(e.valid());
    EXPECT_FALSE(e.message.empty());
    EXPECT_LE(e.iterations, limit);
    const Eigen::VectorXd q = quadraticForm(points, e.shape);
    EXPECT_LE(q.maxCoeff(), 1.0 + 1e-12);
    EXPECT_GE(q.maxCoeff(), 1.0 - 1e-12);
    EXPECT_GT(e.volume_ratio_bound, 1.0 + EllipsoidOptions{}.epsilon);
    EXPECT_NEAR(e.weights.sum(), 1.0, 1e-12);
  }
}

// Points on a 5-D subspace: no bounded origin-centred ellipsoid is the smallest around them.
TEST(EllipsoidMvee, RankDeficientPointsGiveAStatus) {
  std::mt19937_64 random(9);
  const Eigen::Matrix<double, Eigen::Dynamic, 5> low = gaussianPoints(500, random).leftCols(5);
  const Eigen::Matrix<double, 5, 6> embed = gaussianPoints(5, random);
  const WrenchPoints flat = low * embed;
  const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(flat);
  EXPECT_EQ(e.status, EllipsoidStatus::kRankDeficient);
  EXPECT_EQ(e.rank, 5);
  EXPECT_FALSE(e.valid());
  EXPECT_FALSE(e.message.empty());
  EXPECT_TRUE(e.shape.isZero());
  EXPECT_THROW(ellipsoidSupportFunction(e, flat.topRows(3)), InputError);

  EXPECT_EQ(minimumVolumeEnclosingEllipsoid(WrenchPoints(0, 6)).status, EllipsoidStatus::kRankDeficient);
  EXPECT_EQ(minimumVolumeEnclosingEllipsoid(WrenchPoints(0, 6)).rank, 0);
  EXPECT_EQ(minimumVolumeEnclosingEllipsoid(WrenchPoints::Zero(10, 6)).rank, 0);
  EXPECT_EQ(minimumVolumeEnclosingEllipsoid(gaussianPoints(5, random)).rank, 5);
  // A perturbation of relative size 1e-13 out of the subspace is still below rank_tolerance.
  WrenchPoints nearly = flat;
  nearly += 1e-13 * gaussianPoints(flat.rows(), random);
  EXPECT_EQ(minimumVolumeEnclosingEllipsoid(nearly).status, EllipsoidStatus::kRankDeficient);
}

// An affine hyperplane that misses the origin is flat for qhull but has full linear rank: the
// origin-centred ellipsoid of +-points is bounded.
TEST(EllipsoidMvee, AffineHyperplaneMissingTheOriginIsFine) {
  std::mt19937_64 random(10);
  WrenchPoints points = gaussianPoints(400, random);
  points.col(5).setConstant(1.0);
  const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(points);
  EXPECT_EQ(e.rank, 6);
  expectOptimal(points, e, EllipsoidOptions{}.epsilon);
}

TEST(EllipsoidMvee, InvalidInputThrows) {
  std::mt19937_64 random(11);
  WrenchPoints points = gaussianPoints(20, random);
  points(7, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(points), InputError);
  points(7, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(points), InputError);
  const WrenchPoints good = gaussianPoints(20, random);
  const auto with = [](auto change) {
    EllipsoidOptions options;
    change(options);
    return options;
  };
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(good, with([](EllipsoidOptions& o) { o.epsilon = 0.0; })), InputError);
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(good, with([](EllipsoidOptions& o) { o.epsilon = 1.0; })), InputError);
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(good, with([](EllipsoidOptions& o) { o.epsilon = NAN; })), InputError);
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(good, with([](EllipsoidOptions& o) { o.max_iterations = -1; })), InputError);
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(good, with([](EllipsoidOptions& o) { o.rank_tolerance = -1; })), InputError);
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(good, with([](EllipsoidOptions& o) { o.working_set_growth = 0; })), InputError);
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(good, with([](EllipsoidOptions& o) { o.refresh_interval = 0; })), InputError);
  EXPECT_THROW(minimumVolumeEnclosingEllipsoid(good, with([](EllipsoidOptions& o) { o.newton_interval = -1; })), InputError);
}

/// Q_E computed without the formula o_j / h_E(n_j): the map x -> A^(1/2) x sends E to the unit
/// ball, so Q_E(GWS) = Q1(A^(1/2) GWS), from a different hull.
double qellipsoidByWhitening(const WrenchPoints& gws, const OriginEllipsoid& e) {
  const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(e.shape);
  const Matrix6 root = eigen.operatorSqrt();
  const WrenchPoints whitened = gws * root;  // rows: (A^(1/2) x)^T, A^(1/2) symmetric
  const GraspQuality q = bruteForceQuality(whitened, WrenchPoints(0, 6), {true, false});
  return q.force_closure ? q.q1 : -1.0;
}

struct TestObject {
  std::string name;
  TriangleMesh mesh;
};

// The ellipsoid encloses the OWS, so h_E >= h_OWS and Q_E <= Q_OWS for every force-closure grasp.
// Also Q_E >= Q_{+-OWS} / sqrt(g_max): h_E(n)^2 = g_max n^T M n = g_max sum_i u_i (v_i . n)^2
// <= g_max max_i (v_i . n)^2. Force closure and Q1 agree with `brute` exactly (same hull).
TEST(EllipsoidQuality, NeverExceedsQowsOnRandomGrasps) {
  std::mt19937_64 random(12);
  const std::vector<TestObject> objects = {
      {"ellipsoid", testing::ellipsoid(2, 1.0, 0.6, 0.4)},
      {"box", testing::box(0.5, 0.3, 0.2, 3)},
      {"sphere", testing::icosphere(1, 0.7)},
  };
  const FrictionModel model{0.5, 8};
  int force_closure = 0, checked_whitening = 0;
  double smallest_ratio = 1.0, largest_ratio = 0.0;
  for (const TestObject& object_spec : objects) {
    SCOPED_TRACE(object_spec.name);
    const GraspedObject object(object_spec.mesh);
    const double scale = object.properties().rho;
    const WrenchPoints& ows = object.objectWrenchPoints(model, scale);
    WrenchPoints symmetric(2 * ows.rows(), 6);
    symmetric.topRows(ows.rows()) = ows;
    symmetric.bottomRows(ows.rows()) = -ows;
    const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(ows);
    ASSERT_EQ(e.status, EllipsoidStatus::kConverged) << e.message;
    int here = 0;
    for (int trial = 0; trial < 400 && here < 20; ++trial) {
      const std::vector<Contact> contacts = testing::randomContacts(object_spec.mesh, 4, random);
      const WrenchPoints gws = graspWrenchPoints(contacts, object.properties().center_of_mass, model, scale);
      const GraspQuality brute = bruteForceQuality(gws, ows, {});
      const GraspQuality q = ellipsoidQualityFullHull(gws, e);
      EXPECT_EQ(q.method, Method::kEllipsoidQhull);
      ASSERT_EQ(q.status, brute.status) << q.message;
      ASSERT_EQ(q.force_closure, brute.force_closure);
      EXPECT_EQ(q.full_hull_facets, brute.full_hull_facets);
      if (!brute.force_closure) {
        EXPECT_EQ(q.qellipsoid, 0.0);
        EXPECT_EQ(q.q1, 0.0);
        continue;
      }
      ++here;
      ++force_closure;
      EXPECT_EQ(q.q1, brute.q1);
      EXPECT_GT(q.qellipsoid, 0.0);
      EXPECT_LE(q.qellipsoid, brute.qows * (1.0 + 1e-12)) << "trial " << trial;
      const GraspQuality symmetric_q = bruteForceQuality(gws, symmetric, {false, true});
      EXPECT_GE(q.qellipsoid, symmetric_q.qows / std::sqrt(e.max_mahalanobis) * (1.0 - 1e-12));
      smallest_ratio = std::min(smallest_ratio, q.qellipsoid / brute.qows);
      largest_ratio = std::max(largest_ratio, q.qellipsoid / brute.qows);
      if (checked_whitening < 10) {
        EXPECT_NEAR(qellipsoidByWhitening(gws, e), q.qellipsoid, 1e-9 * q.qellipsoid);
        ++checked_whitening;
      }
    }
    EXPECT_GE(here, 15) << "too few force-closure grasps sampled";
  }
  EXPECT_GE(force_closure, 50);
  // Approximate by design: strictly conservative, but not absurdly so.
  EXPECT_LT(largest_ratio, 1.0);
  EXPECT_GT(smallest_ratio, 0.2);
}

// Q_E is invariant under the torque scale when GWS and OWS (hence the ellipsoid) are scaled
// alike, like Q_OWS.
TEST(EllipsoidQuality, InvariantUnderTorqueScale) {
  const TriangleMesh mesh = testing::ellipsoid(2, 1.0, 0.7, 0.5);
  const GraspedObject object(mesh);
  const FrictionModel model{0.4, 6};
  const double rho = object.properties().rho;
  // A tight epsilon: both ellipsoids must be the MVEE itself, not two approximations of it
  // (A within ~sqrt(epsilon) of the optimum, hence the 1e-6 below).
  EllipsoidOptions tight;
  tight.epsilon = 1e-12;
  const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(object.objectWrenchPoints(model, rho), tight);
  ASSERT_EQ(e.status, EllipsoidStatus::kConverged);
  int checked = 0;
  for (double torque_scale : {0.01, 1.0, 250.0}) {
    const OriginEllipsoid f = minimumVolumeEnclosingEllipsoid(object.objectWrenchPoints(model, torque_scale), tight);
    ASSERT_EQ(f.status, EllipsoidStatus::kConverged);
    std::mt19937_64 grasps(14);
    int here = 0;
    for (int trial = 0; trial < 200 && here < 5; ++trial) {
      const std::vector<Contact> contacts = testing::randomContacts(mesh, 4, grasps);
      const Eigen::Vector3d& c = object.properties().center_of_mass;
      const GraspQuality a = ellipsoidQualityFullHull(graspWrenchPoints(contacts, c, model, rho), e);
      if (!a.force_closure) continue;
      const GraspQuality b = ellipsoidQualityFullHull(graspWrenchPoints(contacts, c, model, torque_scale), f);
      ASSERT_TRUE(b.force_closure);
      EXPECT_NEAR(b.qellipsoid, a.qellipsoid, 1e-6 * a.qellipsoid) << "torque scale " << torque_scale;
      ++here;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 15);
}

TEST(EllipsoidQuality, NotForceClosureAndDegenerateEllipsoid) {
  const TriangleMesh sphere = testing::icosphere(2);
  const GraspedObject object(sphere);
  const FrictionModel model{0.5, 8};
  const double rho = object.properties().rho;
  const OriginEllipsoid e = minimumVolumeEnclosingEllipsoid(object.objectWrenchPoints(model, rho));
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d& c = object.properties().center_of_mass;
  {
    const std::vector<Contact> two{{x, x}, {-x, -x}};  // rank < 6
    const GraspQuality q = ellipsoidQualityFullHull(graspWrenchPoints(two, c, model, rho), e);
    EXPECT_EQ(q.status, QualityStatus::kNotForceClosure);
    EXPECT_FALSE(q.force_closure);
    EXPECT_EQ(q.qellipsoid, 0.0);
    EXPECT_NE(q.message.find("rank"), std::string::npos) << q.message;
  }
  {
    // Every edge force f has f . (1,1,1) < 0 (mu = 0.5): the plane of that pure force separates
    // the origin from the GWS, which has rank 6.
    const Eigen::Vector3d d = Eigen::Vector3d::Ones().normalized();
    const std::vector<Contact> one_side{{x, x}, {y, y}, {z, z}, {d, d}};
    const GraspQuality q = ellipsoidQualityFullHull(graspWrenchPoints(one_side, c, model, rho), e);
    EXPECT_EQ(q.status, QualityStatus::kNotForceClosure) << q.message;
    EXPECT_EQ(q.qellipsoid, 0.0);
  }
  {
    OriginEllipsoid flat;  // default: rank deficient
    const std::vector<Contact> three{{x, x}, {-x, -x}, {z, z}};
    const GraspQuality q = ellipsoidQualityFullHull(graspWrenchPoints(three, c, model, rho), flat);
    EXPECT_EQ(q.status, QualityStatus::kDegenerateInput);
    EXPECT_EQ(q.method, Method::kEllipsoidQhull);
    EXPECT_FALSE(q.message.empty());
  }
}

// An ellipsoid stopped at its iteration limit still encloses the OWS, so the metric stays a
// conservative bound of Q_OWS (and the message says it is not the minimum-volume ellipsoid).
TEST(EllipsoidQuality, IterationLimitEllipsoidIsStillConservative) {
  std::mt19937_64 random(15);
  const TriangleMesh mesh = testing::box(0.5, 0.3, 0.2, 3);
  const GraspedObject object(mesh);
  const FrictionModel model{0.5, 8};
  const double rho = object.properties().rho;
  const WrenchPoints& ows = object.objectWrenchPoints(model, rho);
  EllipsoidOptions options;
  options.max_iterations = 3;
  const OriginEllipsoid rough = minimumVolumeEnclosingEllipsoid(ows, options);
  ASSERT_EQ(rough.status, EllipsoidStatus::kIterationLimit);
  const OriginEllipsoid best = minimumVolumeEnclosingEllipsoid(ows);
  int checked = 0;
  for (int trial = 0; trial < 300 && checked < 5; ++trial) {
    const WrenchPoints gws = graspWrenchPoints(testing::randomContacts(mesh, 4, random), object.properties().center_of_mass, model, rho);
    const GraspQuality q = ellipsoidQualityFullHull(gws, rough);
    if (!q.force_closure) continue;
    EXPECT_EQ(q.status, QualityStatus::kOk);
    EXPECT_FALSE(q.message.empty());
    const GraspQuality brute = bruteForceQuality(gws, ows, {});
    EXPECT_LE(q.qellipsoid, brute.qows * (1.0 + 1e-12));
    EXPECT_GT(q.qellipsoid, 0.0);
    EXPECT_TRUE(ellipsoidQualityFullHull(gws, best).message.empty());
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

}  // namespace
}  // namespace graspq
