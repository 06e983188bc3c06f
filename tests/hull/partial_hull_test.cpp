// The partial QuickHull engine against qhull (convexHull6): grown to completion it must find the
// same facet hyperplanes and the same vertices, on generic and on degenerate point sets.
#include "graspq/hull/partial_hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspq/hull/convex_hull.h"
#include "graspq/wrench/wrench_space.h"

namespace graspq {
namespace {

/// Starts `hull` on `points` and grows it to the whole hull: the first status that is not kOk, or kOk.
PartialHullStatus buildCompletely(PartialHull& hull, const WrenchPoints& points) {
  const PartialHullStatus status = hull.reset(points);
  return status == PartialHullStatus::kOk ? hull.growToCompletion() : status;
}

/// Starts `hull` on `points`, puts the origin inside and minimizes the offset: the minimum must be
/// qhull's smallest facet offset (to 1e-12). `qhull_facets`, if given, receives qhull's facet count.
void expectQhullsSmallestOffset(PartialHull& hull, const WrenchPoints& points, std::size_t* qhull_facets = nullptr) {
  const ConvexHull reference = convexHull6(points);
  ASSERT_EQ(reference.status, ConvexHullStatus::kOk);
  if (qhull_facets != nullptr) *qhull_facets = reference.facetCount();
  ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
  ASSERT_EQ(hull.containOrigin(1e-10), PartialHullStatus::kOk);
  const MinimizeResult r = hull.minimize(OffsetKey{});
  ASSERT_EQ(r.status, PartialHullStatus::kOk) << hull.message();
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.key, reference.offsets.minCoeff(), 1e-12);
}

WrenchPoints gaussianPoints(int n, std::mt19937_64& random) {
  std::normal_distribution<double> g;
  WrenchPoints p(n, 6);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k) p(i, k) = g(random);
  return p;
}

/// `n` Gaussian points drawn from a generator seeded with `seed`.
WrenchPoints gaussianPoints(int n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  return gaussianPoints(n, random);
}

WrenchPoints cubePoints(int n, std::mt19937_64& random) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  WrenchPoints p(n, 6);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k) p(i, k) = u(random);
  return p;
}

Eigen::Vector3d randomUnit(std::mt19937_64& random) {
  std::normal_distribution<double> g;
  return Eigen::Vector3d(g(random), g(random), g(random)).normalized();
}

// GWS-like: n contacts on the unit sphere, each with d unit cone edges around the inward normal,
// wrench [f; p x f]. Each contact's d points lie on an ellipse in a 2-D affine plane of R^6.
WrenchPoints gwsLike(int n, int d, double mu, std::mt19937_64& random, double normal_noise = 0.0) {
  std::normal_distribution<double> g;
  WrenchPoints w(n * d, 6);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = randomUnit(random);
    const Eigen::Vector3d outward =
        (p + normal_noise * Eigen::Vector3d(g(random), g(random), g(random))).normalized();
    const Eigen::Vector3d u = -outward;
    const Eigen::Vector3d t1 = u.unitOrthogonal();
    const Eigen::Vector3d t2 = u.cross(t1);
    for (int j = 0; j < d; ++j) {
      const double th = 2.0 * M_PI * j / d;
      const Eigen::Vector3d f = (u + mu * (std::cos(th) * t1 + std::sin(th) * t2)).normalized();
      w.row(i * d + j).head<3>() = f.transpose();
      w.row(i * d + j).tail<3>() = p.cross(f).transpose();
    }
  }
  return w;
}

struct Plane {
  Wrench normal;
  double offset;
};

// Distinct hyperplanes (qhull "Qt" and the engine triangulate a non-simplicial facet differently,
// but the hyperplanes of the pieces are the facet's).
std::vector<Plane> distinctPlanes(const std::vector<Plane>& planes, double tol) {
  std::vector<Plane> out;
  for (const Plane& p : planes) {
    bool seen = false;
    for (const Plane& q : out) {
      if ((p.normal - q.normal).norm() < tol && std::abs(p.offset - q.offset) < tol) {
        seen = true;
        break;
      }
    }
    if (!seen) out.push_back(p);
  }
  return out;
}

std::vector<Plane> enginePlanes(const PartialHull& hull) {
  std::vector<Plane> planes;
  for (FacetId id : hull.aliveFacets()) planes.push_back({hull.facet(id).normal, hull.facet(id).offset});
  return planes;
}

std::vector<Plane> qhullPlanes(const ConvexHull& hull) {
  std::vector<Plane> planes;
  for (Eigen::Index j = 0; j < hull.normals.rows(); ++j) {
    planes.push_back({hull.normals.row(j).transpose(), hull.offsets(j)});
  }
  return planes;
}

// Distinct vertex coordinates (duplicated input points may be represented by either copy).
std::vector<Wrench> distinctCoordinates(const WrenchPoints& points, const std::vector<int>& indices) {
  std::vector<Wrench> out;
  for (int i : indices) {
    const Wrench x = points.row(i).transpose();
    if (std::none_of(out.begin(), out.end(), [&](const Wrench& y) { return (x - y).norm() < 1e-12; }))
      out.push_back(x);
  }
  return out;
}

// Grows the engine's hull to completion and compares it with qhull's.
void expectSameHullAsQhull(const WrenchPoints& points, const std::string& what) {
  SCOPED_TRACE(what);
  ConvexHullOptions qhull_options;
  qhull_options.want_vertices = true;
  const ConvexHull reference = convexHull6(points, qhull_options);
  ASSERT_EQ(reference.status, ConvexHullStatus::kOk) << reference.message;

  PartialHull hull;
  ASSERT_EQ(buildCompletely(hull, points), PartialHullStatus::kOk) << hull.message();
  EXPECT_EQ(hull.validate(), "");

  const double tol = 1e-8 * (1.0 + hull.scale());
  const std::vector<Plane> ours = distinctPlanes(enginePlanes(hull), tol);
  const std::vector<Plane> theirs = distinctPlanes(qhullPlanes(reference), tol);
  EXPECT_EQ(ours.size(), theirs.size()) << "distinct hyperplanes: engine " << ours.size() << ", qhull "
                                        << theirs.size();
  auto contains = [tol](const std::vector<Plane>& set, const Plane& p) {
    return std::any_of(set.begin(), set.end(), [&](const Plane& q) {
      return (p.normal - q.normal).norm() < tol && std::abs(p.offset - q.offset) < tol;
    });
  };
  int missing = 0, extra = 0;
  for (const Plane& p : theirs) missing += contains(ours, p) ? 0 : 1;
  for (const Plane& p : ours) extra += contains(theirs, p) ? 0 : 1;
  EXPECT_EQ(missing, 0) << "qhull hyperplanes the engine lacks";
  EXPECT_EQ(extra, 0) << "engine hyperplanes qhull lacks";

  std::vector<int> our_vertices;
  for (std::int32_t v : hull.vertexIndices()) our_vertices.push_back(v);
  const std::vector<Wrench> a = distinctCoordinates(points, our_vertices);
  const std::vector<Wrench> b = distinctCoordinates(points, reference.vertices);
  EXPECT_EQ(a.size(), b.size()) << "distinct hull vertices";
  for (const Wrench& x : a) {
    EXPECT_TRUE(std::any_of(b.begin(), b.end(), [&](const Wrench& y) { return (x - y).norm() < 1e-12; }))
        << "an engine vertex is not a qhull vertex";
  }
  // Every point is inside every facet (to the tolerance): the hull is complete.
  for (FacetId id : hull.aliveFacets()) {
    const HullFacet& f = hull.facet(id);
    const double above = (points * f.normal).maxCoeff() - f.offset;
    EXPECT_LE(above, 4 * hull.distanceTolerance());
  }
}

TEST(PartialHull, InitialSimplexHasSevenFacetsAroundItsCentroid) {
  std::mt19937_64 random(1);
  const WrenchPoints points = gaussianPoints(30, random);
  PartialHull hull;
  ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
  EXPECT_EQ(hull.aliveFacetCount(), 7u);
  EXPECT_EQ(hull.facetsBuilt(), 7u);
  EXPECT_EQ(hull.vertexIndices().size(), 7u);
  EXPECT_EQ(hull.validate(), "");
  for (FacetId id : hull.aliveFacets()) {
    const HullFacet& f = hull.facet(id);
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-14);
    EXPECT_LT(f.normal.dot(hull.interiorPoint()), f.offset);
  }
}

TEST(PartialHull, MatchesQhullOnGaussianPoints) {
  std::mt19937_64 random(2);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 20 + 4 * trial;  // 20..64
    expectSameHullAsQhull(gaussianPoints(n, random), "gaussian n=" + std::to_string(n));
  }
}

TEST(PartialHull, MatchesQhullOnPointsInACube) {
  std::mt19937_64 random(3);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 20 + 4 * trial;
    expectSameHullAsQhull(cubePoints(n, random), "cube n=" + std::to_string(n));
  }
}

TEST(PartialHull, MatchesQhullOnGwsLikePointsOnEllipses) {
  // Groups of d points on an ellipse in a 2-D affine plane: facets through 3 of a group contain
  // the whole group.
  std::mt19937_64 random(4);
  const int ds[] = {4, 6, 8, 16};
  const double mus[] = {0.2, 0.5, 1.0};
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 3 + trial % 4;
    const int d = ds[trial % 4];
    const double mu = mus[trial % 3];
    if (n * d > 64) continue;  // keep qhull's full hull small
    const WrenchPoints points = gwsLike(n, d, mu, random, trial % 2 == 0 ? 0.0 : 0.5);
    if (numericalRank(points, 1e-10) < 6) continue;
    expectSameHullAsQhull(points, "gws-like n=" + std::to_string(n) + " d=" + std::to_string(d) +
                                      " mu=" + std::to_string(mu));
  }
}

TEST(PartialHull, MatchesQhullWithDuplicatedPoints) {
  std::mt19937_64 random(5);
  for (int trial = 0; trial < 6; ++trial) {
    WrenchPoints base = trial % 2 == 0 ? gaussianPoints(25, random) : gwsLike(4, 8, 0.5, random);
    WrenchPoints points(base.rows() * 2 + 3, 6);
    points.topRows(base.rows()) = base;
    points.middleRows(base.rows(), base.rows()) = base;  // every point twice
    points.bottomRows(3) = base.topRows(3);              // and three of them three times
    expectSameHullAsQhull(points, "duplicated, trial " + std::to_string(trial));
  }
}

TEST(PartialHull, MatchesQhullOnHypercubeVerticesAndLatticePoints) {
  // Vertices of the 6-cube: 12 facets, each containing 32 points (a 5-cube), so almost every
  // 6-subset of a facet is coplanar.
  WrenchPoints cube(64, 6);
  for (int i = 0; i < 64; ++i)
    for (int k = 0; k < 6; ++k) cube(i, k) = ((i >> k) & 1) ? 1.0 : -1.0;
  expectSameHullAsQhull(cube, "6-cube vertices");

  // Random points of the lattice {-1, 0, 1}^6 plus the cube's vertices: many points lie on
  // facets and on lower faces.
  std::mt19937_64 random(6);
  std::uniform_int_distribution<int> coordinate(-1, 1);
  WrenchPoints lattice(64 + 40, 6);
  lattice.topRows(64) = cube;
  for (int i = 64; i < lattice.rows(); ++i)
    for (int k = 0; k < 6; ++k) lattice(i, k) = coordinate(random);
  expectSameHullAsQhull(lattice, "6-cube with lattice points");

  // The cross-polytope (64 simplicial facets) with points on its edges' midpoints.
  WrenchPoints cross(12 + 20, 6);
  cross.setZero();
  for (int k = 0; k < 6; ++k) {
    cross(2 * k, k) = 1.0;
    cross(2 * k + 1, k) = -1.0;
  }
  for (int i = 12; i < cross.rows(); ++i) {
    const int a = static_cast<int>(random() % 12), b = static_cast<int>(random() % 12);
    cross.row(i) = 0.5 * (cross.row(a) + cross.row(b));
  }
  expectSameHullAsQhull(cross, "cross-polytope with midpoints");
}

TEST(PartialHull, RankDeficientInputIsAStatusNotAHull) {
  std::mt19937_64 random(7);
  PartialHull hull;
  // Rank 5 through the origin: the last coordinate is a combination of the others.
  WrenchPoints flat = gaussianPoints(40, random);
  flat.col(5) = 0.3 * flat.col(0) - 0.7 * flat.col(2);
  EXPECT_EQ(hull.reset(flat), PartialHullStatus::kRankDeficient);
  EXPECT_FALSE(hull.message().empty());
  EXPECT_EQ(hull.growToCompletion(), PartialHullStatus::kRankDeficient);
  EXPECT_EQ(hull.containOrigin(1e-10), PartialHullStatus::kRankDeficient);
  // An affine hyperplane that misses the origin.
  flat.col(5).setConstant(2.0);
  EXPECT_EQ(hull.reset(flat), PartialHullStatus::kRankDeficient);
  // Rank 3.
  WrenchPoints low = gaussianPoints(40, random);
  low.rightCols(3).setZero();
  EXPECT_EQ(hull.reset(low), PartialHullStatus::kRankDeficient);
  // Two contacts: rank <= 5 after the affine span (the torque about their axis is 0).
  WrenchPoints two = gwsLike(2, 8, 0.5, random);
  EXPECT_EQ(hull.reset(two), PartialHullStatus::kRankDeficient);
  // Too few points, and all points equal.
  EXPECT_EQ(hull.reset(gaussianPoints(6, random)), PartialHullStatus::kRankDeficient);
  WrenchPoints same(20, 6);
  same.rowwise() = gaussianPoints(1, random).row(0);
  EXPECT_EQ(hull.reset(same), PartialHullStatus::kRankDeficient);
  // The same engine is usable again afterwards.
  EXPECT_EQ(hull.reset(gaussianPoints(20, random)), PartialHullStatus::kOk);
  EXPECT_EQ(hull.growToCompletion(), PartialHullStatus::kOk);
}

TEST(PartialHull, RejectsNonFiniteCoordinates) {
  std::mt19937_64 random(8);
  WrenchPoints points = gaussianPoints(20, random);
  points(3, 2) = std::numeric_limits<double>::quiet_NaN();
  PartialHull hull;
  EXPECT_THROW(hull.reset(points), InputError);
  points(3, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(hull.reset(points), InputError);
}

TEST(PartialHull, MinimumOffsetWithEarlyStopIsQhullsSmallestOffset) {
  std::mt19937_64 random(9);
  PartialHull hull;
  for (int trial = 0; trial < 20; ++trial) {
    const WrenchPoints points = gaussianPoints(30 + trial, random);  // around the origin
    std::size_t qhull_facets = 0;
    ASSERT_NO_FATAL_FAILURE(expectQhullsSmallestOffset(hull, points, &qhull_facets));
    EXPECT_LT(hull.facetsBuilt(), 2 * qhull_facets);
    EXPECT_EQ(hull.validate(), "");
  }
}

// Under an OffsetKey, facets far above the smallest offset wait outside the queue with their
// outside sets not computed. Whatever waits, top() and minimize() must report the smallest offset
// of every alive facet, the minimum must be qhull's, and the later keys (here the full hull by
// FarthestPointKey, which reads the outside sets) must see every facet.
TEST(PartialHull, FacetsLeftOutOfTheQueueNeverHideTheSmallestOffset) {
  std::mt19937_64 random(21);
  PartialHull hull;
  std::size_t waiting = 0;  // alive facets without a computed outside set, over all trials
  int minimized = 0;
  const auto smallestAliveOffset = [&hull]() {
    double smallest = std::numeric_limits<double>::infinity();
    for (FacetId id : hull.aliveFacets()) smallest = std::min(smallest, hull.facet(id).offset);
    return smallest;
  };
  for (int trial = 0; trial < 60; ++trial) {
    const WrenchPoints points =
        trial % 2 == 0 ? gwsLike(3 + trial % 3, 6 + trial % 4, 0.5, random) : gaussianPoints(40 + trial, random);
    const ConvexHull reference = convexHull6(points);
    ASSERT_EQ(reference.status, ConvexHullStatus::kOk);
    ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
    const PartialHullStatus inside = hull.containOrigin(1e-10);
    ASSERT_TRUE(inside == PartialHullStatus::kOk || inside == PartialHullStatus::kOriginOutside) << hull.message();
    const MinimizeResult top = hull.top();
    EXPECT_EQ(top.key, smallestAliveOffset()) << "trial " << trial;
    EXPECT_NE(hull.facet(top.facet).farthest_point, kUnresolvedPoint);
    for (FacetId id : hull.aliveFacets()) waiting += hull.facet(id).farthest_point == kUnresolvedPoint ? 1 : 0;
    EXPECT_EQ(hull.validate(), "") << "trial " << trial;
    if (inside == PartialHullStatus::kOk) {  // Q1's minimum: over the facets when the origin is inside
      const MinimizeResult r = hull.minimize(OffsetKey{});
      ASSERT_EQ(r.status, PartialHullStatus::kOk) << hull.message();
      ASSERT_TRUE(r.converged);
      EXPECT_EQ(r.key, smallestAliveOffset()) << "trial " << trial;
      EXPECT_FALSE(hull.facet(r.facet).hasOutside());
      EXPECT_NEAR(r.key, reference.offsets.minCoeff(), 1e-12) << "trial " << trial;
      EXPECT_EQ(hull.validate(), "") << "trial " << trial;
      ++minimized;
    }
    ASSERT_EQ(hull.growToCompletion(), PartialHullStatus::kOk) << hull.message();
    // the same hull as qhull's (compared by distinct hyperplanes: on the GWS-like sets, facets
    // through 3 points of an ellipse are not simplicial and each side triangulates them its own way)
    const double tol = 1e-8 * (1.0 + hull.scale());
    EXPECT_EQ(distinctPlanes(enginePlanes(hull), tol).size(), distinctPlanes(qhullPlanes(reference), tol).size())
        << "trial " << trial;
    for (FacetId id : hull.aliveFacets()) EXPECT_EQ(hull.facet(id).farthest_point, -1);
    EXPECT_EQ(hull.validate(), "") << "trial " << trial;
  }
  EXPECT_GT(waiting, 0U);  // the case under test happened
  EXPECT_GT(minimized, 40);
}

TEST(PartialHull, OriginOutsideIsDetected) {
  std::mt19937_64 random(10);
  PartialHull hull;
  for (int trial = 0; trial < 10; ++trial) {
    WrenchPoints points = cubePoints(30, random);
    points.col(0).array() += 1.5;  // every point has x0 > 0.5: the origin is outside
    ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
    EXPECT_EQ(hull.containOrigin(1e-10), PartialHullStatus::kOriginOutside);
    // The engine stays usable: the finished hull is still qhull's.
    EXPECT_EQ(hull.status(), PartialHullStatus::kOk);
    ASSERT_EQ(hull.growToCompletion(), PartialHullStatus::kOk);
    EXPECT_EQ(hull.validate(), "");
    EXPECT_EQ(hull.aliveFacetCount(), convexHull6(points).facetCount());
  }
  // The origin on the boundary (a vertex) is not strictly inside either.
  WrenchPoints with_origin = cubePoints(30, random);
  with_origin.col(0) = with_origin.col(0).cwiseAbs();
  with_origin.row(0).setZero();
  ASSERT_EQ(hull.reset(with_origin), PartialHullStatus::kOk);
  EXPECT_EQ(hull.containOrigin(1e-10), PartialHullStatus::kOriginOutside);
}

TEST(PartialHull, EngineReuseGivesIdenticalResults) {
  std::mt19937_64 random(11);
  std::vector<WrenchPoints> sets;
  // 32, 40 and 100 points: outside sets of one and of two words, so the kept slots change width
  for (int i = 0; i < 6; ++i) {
    sets.push_back(i % 3 == 2 ? gaussianPoints(100, random) : i % 2 ? gaussianPoints(40, random) : gwsLike(4, 8, 0.5, random));
  }
  PartialHull reused;
  for (int round = 0; round < 2; ++round) {
    for (const WrenchPoints& points : sets) {
      PartialHull fresh;
      ASSERT_EQ(buildCompletely(fresh, points), PartialHullStatus::kOk);
      ASSERT_EQ(buildCompletely(reused, points), PartialHullStatus::kOk);
      EXPECT_EQ(fresh.aliveFacetCount(), reused.aliveFacetCount());
      EXPECT_EQ(fresh.facetsBuilt(), reused.facetsBuilt());
      EXPECT_EQ(fresh.vertexIndices(), reused.vertexIndices());
      EXPECT_EQ(reused.validate(), "");
    }
  }
}

TEST(PartialHull, FreedSlotsAreReused) {
  const WrenchPoints points = gaussianPoints(60, 12);
  PartialHull hull;
  ASSERT_EQ(buildCompletely(hull, points), PartialHullStatus::kOk);
  // Facets were deleted along the way; the pool is far smaller than the facets ever built.
  EXPECT_GT(hull.facetsBuilt(), hull.aliveFacetCount());
  EXPECT_LT(hull.facetSlots(), hull.facetsBuilt());
  EXPECT_GE(hull.facetSlots(), hull.aliveFacetCount());
}

TEST(PartialHull, LimitsAreStatuses) {
  const WrenchPoints points = gaussianPoints(60, 13);
  PartialHull hull({.max_iterations = 3});
  ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
  EXPECT_EQ(hull.growToCompletion(), PartialHullStatus::kIterationLimit);
  EXPECT_EQ(hull.iterations(), 3u);
  hull.setOptions({.max_facets = 40});
  ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
  EXPECT_EQ(hull.growToCompletion(), PartialHullStatus::kFacetLimit);
  EXPECT_LE(hull.aliveFacetCount(), 40u);
  EXPECT_FALSE(hull.message().empty());
}

TEST(PartialHull, CustomKeyOrdersTheExpansion) {
  // A key that never prefers anything (constant) still ends with a certified facet, and
  // FarthestPointKey builds the whole hull.
  class ConstantKey final : public FacetKey {
   public:
    double operator()(const HullFacet&) const override { return 1.0; }
  };
  std::mt19937_64 random(14);
  const WrenchPoints points = gaussianPoints(40, random);
  PartialHull hull;
  ASSERT_EQ(hull.reset(points), PartialHullStatus::kOk);
  const MinimizeResult r = hull.minimize(ConstantKey{});
  ASSERT_EQ(r.status, PartialHullStatus::kOk);
  ASSERT_TRUE(r.converged);
  const HullFacet& f = hull.facet(r.facet);
  EXPECT_FALSE(f.hasOutside());
  EXPECT_LE((points * f.normal).maxCoeff() - f.offset, hull.distanceTolerance());
  const MinimizeResult full = hull.minimize(FarthestPointKey{});
  ASSERT_TRUE(full.converged);
  EXPECT_EQ(hull.aliveFacetCount(), convexHull6(points).facetCount());
}

// Numerical robustness on many GWS-like sets: growing to completion never fails and always
// passes the full consistency check.
TEST(PartialHull, GwsLikeSetsGrowWithoutNumericalFailure) {
  std::mt19937_64 random(15);
  const int ds[] = {4, 6, 8, 16};
  const double mus[] = {0.2, 0.5, 1.0};
  PartialHull hull;
  int built = 0, failures = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 3 + static_cast<int>(random() % 4);
    const int d = ds[random() % 4];
    const double mu = mus[random() % 3];
    const WrenchPoints points = gwsLike(n, d, mu, random, trial % 3 == 0 ? 0.4 : 0.0);
    const PartialHullStatus s = hull.reset(points);
    if (s == PartialHullStatus::kRankDeficient) continue;
    ASSERT_EQ(s, PartialHullStatus::kOk);
    const PartialHullStatus g = hull.growToCompletion();
    if (g != PartialHullStatus::kOk) {
      ++failures;
      ADD_FAILURE() << "n=" << n << " d=" << d << " mu=" << mu << ": " << toString(g) << " "
                    << hull.message();
      continue;
    }
    ++built;
    EXPECT_EQ(hull.validate(), "") << "n=" << n << " d=" << d << " mu=" << mu;
  }
  EXPECT_GT(built, 100);
  EXPECT_EQ(failures, 0);
}

// Two pairs of contacts pressing one flat side each, their normals tilted apart by t: the GWS has
// facets that are coplanar but for t, and a new point barely above two of them (by less than
// the distance tolerance above one). Taking that neighbour as hidden left a ridge concave by far
// more than the tolerance (1.6e-7 at t = 1e-6), and the engine failed where qhull did not. The
// engine must build the hull, to qhull's smallest offset, for every tilt here, exact ties
// included. (With t about the distance tolerance, 1e-11 to 2e-11, it may still fail, depending on
// the rest of the geometry, and the methods then fall back to qhull:
// SupportMethod.NearlyDegenerateInputFailsSafelyOrFallsBackToQhull.)
TEST(PartialHull, NearlyCoplanarNeighboursOfTheVisibleFacetsKeepTheHullConvex) {
  const double x = 0.032994795633228, z = 0.006598959126646, rho = 0.065;
  PartialHull hull;
  for (const double t : {0.0, 1e-12, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4}) {
    char tilt[32];
    std::snprintf(tilt, sizeof tilt, "tilt %g", t);
    SCOPED_TRACE(tilt);
    std::vector<Contact> contacts;
    for (const double side : {1.0, -1.0}) {
      for (const double up : {1.0, -1.0}) {
        contacts.push_back({Eigen::Vector3d(side * x, 0.0, up * z), Eigen::Vector3d(side, 0.0, up * t).normalized()});
      }
    }
    const WrenchPoints points = graspWrenchPoints(contacts, Eigen::Vector3d::Zero(), FrictionModel{0.5, 8}, rho);
    ASSERT_NO_FATAL_FAILURE(expectQhullsSmallestOffset(hull, points));
    EXPECT_EQ(hull.growToCompletion(), PartialHullStatus::kOk) << hull.message();
    EXPECT_EQ(hull.validate(), "");
  }
}

}  // namespace
}  // namespace graspq
