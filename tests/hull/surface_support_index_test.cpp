#include "graspq/hull/surface_support_index.h"

#include <gtest/gtest.h>

#include <random>

#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/wrench/wrench_space.h"
#include "support/evaluation.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using testing::randomDirection;

// Random unit directions, a third of them force-dominated (like most GWS facet normals) and a third
// torque-dominated.
WrenchPoints mixedDirections(Eigen::Index count, std::mt19937_64& random) {
  WrenchPoints directions(count, 6);
  for (Eigen::Index j = 0; j < directions.rows(); ++j) {
    Wrench n = randomDirection(random);
    if (j % 3 == 1) n.tail<3>() *= 1e-3;
    if (j % 3 == 2) n.head<3>() *= 1e-3;
    directions.row(j) = n.normalized().transpose();
  }
  return directions;
}

// Exact against a scan, for random directions, every leaf size, bounded searches and hints.
void expectExactAgainstScan(const GraspedObject& object, const FrictionModel& model, int directions_count,
                            std::uint64_t seed) {
  std::mt19937_64 random(seed);
  const double s = object.properties().rho;
  const WrenchPoints ows = objectWrenchPoints(object.mesh(), object.properties(), model, s);
  const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s);
  const WrenchPoints directions = mixedDirections(directions_count, random);
  const Eigen::VectorXd scan = supportFunction(ows, directions);
  const double tolerance = 1e-13 * (1.0 + ows.cwiseAbs().maxCoeff());
  for (int leaf : {1, 8, 32}) {
    const SurfaceSupportIndex index(ows, model.cone_edges, arms, {.leaf_vertices = leaf});
    ASSERT_EQ(index.size(), static_cast<std::size_t>(ows.rows()));
    for (Eigen::Index j = 0; j < directions.rows(); ++j) {
      const Wrench n = directions.row(j).transpose();
      const SupportBound exact = index.query(n);
      ASSERT_TRUE(exact.exact());
      EXPECT_NEAR(exact.upper, scan(j), tolerance) << "leaf " << leaf << " direction " << j;
      EXPECT_NEAR(ows.row(exact.argmax).dot(n.transpose()), scan(j), tolerance);
      for (std::size_t budget : {1, 2, 5, 8, 32}) {
        const SupportBound partial = index.query(n, budget);
        EXPECT_LE(partial.lower, scan(j) + tolerance);
        EXPECT_GE(partial.upper, scan(j) - tolerance) << "a bounded search must bound from above";
        // A visit bounds a group of up to 4 patches: a budget of k patches is ceil(k / 4) visits.
        EXPECT_LE(partial.nodes_visited, (budget + 3) / 4) << "budget " << budget;
      }
      const int hint = static_cast<int>(random() % static_cast<unsigned>(ows.rows()));
      EXPECT_NEAR(index.query(n, 0, hint).upper, scan(j), tolerance) << "hint";
    }
  }
}

TEST(SurfaceSupportIndex, ExactOnGeneratedShapes) {
  expectExactAgainstScan(GraspedObject(testing::ellipsoid(3, 1.0, 0.6, 0.4)), {0.5, 8}, 200, 1);
  // Sharp edges and flat faces: many vertices share a normal, the cones of a box's corners are wide.
  expectExactAgainstScan(GraspedObject(testing::box(0.5, 0.3, 0.2, 5)), {1.0, 4}, 200, 2);
  expectExactAgainstScan(GraspedObject(testing::icosphere(2, 0.01)), {0.2, 16}, 200, 3);  // tiny object
}

TEST(SurfaceSupportIndex, ExactOnDataMeshes) {
  for (const char* name : {"elephant.off", "gearwheel.stl", "mesh_with_border.off"}) {
    SCOPED_TRACE(name);
    expectExactAgainstScan(GraspedObject(loadMesh(testing::dataDir() / "meshes" / name).mesh), {0.5, 8}, 100, 4);
  }
}

// Friction cones of even d are stored as opposite pairs (a centre and d/2 half-differences), odd d
// and cones whose edges are not opposite in pairs as they are; every form, flat or tree, is exact.
TEST(SurfaceSupportIndex, PairedFormForOppositeEdgesAndExactInEveryForm) {
  std::mt19937_64 random(37);
  const GraspedObject object(testing::ellipsoid(2, 1.0, 0.6, 0.4));
  const double s = object.properties().rho;
  const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s);
  const auto check = [&](const WrenchPoints& ows, int d, bool paired) {
    const WrenchPoints directions = mixedDirections(60, random);
    const Eigen::VectorXd scan = supportFunction(ows, directions);
    const double tolerance = 1e-13 * (1.0 + ows.cwiseAbs().maxCoeff());
    const SurfaceSupportIndex flat(ows, d, arms, {.flat_scan_points = static_cast<std::size_t>(ows.rows())});
    const SurfaceSupportIndex tree(ows, d, arms, {.leaf_vertices = 8, .flat_scan_points = 0, .flat_probe_bytes = 0});
    ASSERT_TRUE(flat.scansFlat());
    ASSERT_FALSE(tree.scansFlat());
    EXPECT_EQ(flat.pairedForm(), paired);
    EXPECT_EQ(tree.pairedForm(), paired);
    // the field arrays: arms and the edges' rows (3 + 3 d/2 paired, 3 d otherwise) a vertex
    const auto columns = static_cast<std::size_t>(arms.rows() + 7);
    const std::size_t field_bytes = columns * (3 + (paired ? 3 + 3 * (d / 2) : 3 * d)) * sizeof(double);
    EXPECT_GE(tree.memoryBytes(), field_bytes);
    for (Eigen::Index j = 0; j < directions.rows(); ++j) {
      const Wrench n = directions.row(j).transpose();
      for (const SurfaceSupportIndex* index : {&flat, &tree}) {
        const int hint = static_cast<int>(random() % static_cast<unsigned>(ows.rows()));
        const SupportBound exact = index->query(n, 0, j % 2 == 0 ? hint : -1);
        ASSERT_TRUE(exact.exact());
        EXPECT_NEAR(exact.upper, scan(j), tolerance) << "d " << d << " direction " << j;
        EXPECT_NEAR(ows.row(exact.argmax).dot(n.transpose()), scan(j), tolerance);
        EXPECT_GE(index->query(n, 2).upper, scan(j) - tolerance);
      }
    }
  };
  for (int d : {3, 4, 5, 6, 7, 8, 16}) {
    SCOPED_TRACE("friction cone, d = " + std::to_string(d));
    check(objectWrenchPoints(object.mesh(), object.properties(), {0.5, d}, s), d, d % 2 == 0);
  }
  // Even d whose edges are not opposite in pairs: the angles jittered, vertex by vertex.
  const int d = 8;
  WrenchPoints irregular(arms.rows() * d, 6);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (Eigen::Index k = 0; k < arms.rows(); ++k) {
    const Eigen::Vector3d r = arms.row(k).transpose(), u = -r.normalized();
    const Eigen::Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
    for (int j = 0; j < d; ++j) {
      const double th = 2.0 * M_PI * j / d + jitter(random);
      const Eigen::Vector3d f = (u + 0.5 * (std::cos(th) * t1 + std::sin(th) * t2)).normalized();
      irregular.row(k * d + j) << f.transpose(), r.cross(f).transpose();
    }
  }
  SCOPED_TRACE("irregular cones, d = 8");
  check(irregular, d, false);
}

// Groups of d edges that share an arm, with arms repeated across groups and normals unrelated to
// the arms (a "face" OWS, or a round object whose points nearly all tie): exact for every leaf size,
// bounded searches bound from above.
TEST(SurfaceSupportIndex, ExactWithRepeatedArmsAndAnyNormals) {
  std::mt19937_64 random(13);
  std::normal_distribution<double> normal;
  auto unit = [&] { return Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized(); };
  const int d = 6, groups = 400;
  WrenchPoints ows(groups * d, 6);
  Points3 arms(groups, 3);
  for (int k = 0; k < groups; ++k) {
    const Eigen::Vector3d r = k % 4 == 3 ? Eigen::Vector3d(arms.row(static_cast<Eigen::Index>(random() % static_cast<unsigned>(k))).transpose())
                                         : Eigen::Vector3d(0.8 * unit());
    arms.row(k) = r.transpose();
    const Eigen::Vector3d u = k % 2 ? Eigen::Vector3d(-r.normalized()) : unit();
    const Eigen::Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
    for (int j = 0; j < d; ++j) {
      const double th = 2.0 * M_PI * j / d;
      const Eigen::Vector3d f = (u + 0.5 * (std::cos(th) * t1 + std::sin(th) * t2)).normalized();
      ows.row(k * d + j) << f.transpose(), r.cross(f).transpose();
    }
  }
  const WrenchPoints directions = mixedDirections(300, random);
  const Eigen::VectorXd scan = supportFunction(ows, directions);
  for (int leaf : {1, 8, 32}) {
    const SurfaceSupportIndex index(ows, d, arms, {.leaf_vertices = leaf});
    for (Eigen::Index j = 0; j < directions.rows(); ++j) {
      const Wrench n = directions.row(j).transpose();
      const SupportBound exact = index.query(n, 0, static_cast<int>(random() % static_cast<unsigned>(ows.rows())));
      ASSERT_TRUE(exact.exact());
      EXPECT_NEAR(exact.upper, scan(j), 1e-13) << "leaf " << leaf << " direction " << j;
      EXPECT_NEAR(ows.row(exact.argmax).dot(n.transpose()), scan(j), 1e-13);
      for (std::size_t budget : {1, 3, 8}) EXPECT_GE(index.query(n, budget).upper, scan(j) - 1e-13);
    }
  }
}

// OWS-like sets of groups of d unit edges around a normal u_k at arm r_k, including degenerate
// ones: every point equal, arms on a line, centrally symmetric sets (every point tied with its
// mirror image for directions that respect the symmetry).
struct GroupedSet {
  WrenchPoints ows;
  Points3 arms;
};

GroupedSet groupedSet(int kind, int groups, int d, std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  auto unit = [&] { return Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized(); };
  GroupedSet set{WrenchPoints(groups * d, 6), Points3(groups, 3)};
  const Eigen::Vector3d fixed_arm = 0.7 * unit(), fixed_normal = unit(), line = unit();
  for (int k = 0; k < groups; ++k) {
    Eigen::Vector3d r, u;
    switch (kind) {
      case 0: r = 0.8 * unit(); u = -r.normalized(); break;                    // a round object
      case 1: r = fixed_arm; u = fixed_normal; break;                          // every point equal
      case 2: r = normal(random) * line; u = k % 2 ? line : unit(); break;     // arms on a line
      default: {                                                               // symmetric pairs
        if (k % 2 == 0) {
          r = 0.8 * unit();
          u = -r.normalized();
        } else {
          r = -Eigen::Vector3d(set.arms.row(k - 1).transpose());
          u = -r.normalized();
        }
      }
    }
    set.arms.row(k) = r.transpose();
    const Eigen::Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
    for (int j = 0; j < d; ++j) {
      const double th = 2.0 * M_PI * j / d;
      const Eigen::Vector3d f = kind == 1 ? u : Eigen::Vector3d((u + 0.5 * (std::cos(th) * t1 + std::sin(th) * t2)).normalized());
      set.ows.row(k * d + j) << f.transpose(), r.cross(f).transpose();
    }
  }
  return set;
}

// The flat scan of small sets and the tree both equal a plain scan, on random and degenerate sets,
// with bounded searches before and after exact ones (the per-thread cache of the last exact answer
// must never answer for another direction or another index).
TEST(SurfaceSupportIndex, FlatScanAndTreeExactOnDegenerateSets) {
  std::mt19937_64 random(29);
  for (int kind = 0; kind < 4; ++kind) {
    for (int groups : {1, 7, 9, 16, 17, 60, 250}) {
      const int d = kind == 2 ? 4 : 8;
      const GroupedSet set = groupedSet(kind, groups, d, random);
      const GroupedSet other = groupedSet(0, 5, d, random);
      WrenchPoints directions(60, 6);
      for (Eigen::Index j = 0; j < directions.rows(); ++j) {
        Wrench n = randomDirection(random);
        if (j % 4 == 1) n.tail<3>().setZero();  // pure force: mirror images tie exactly
        if (j % 4 == 2) n.head<3>() *= 1e-3;
        directions.row(j) = n.normalized().transpose();
      }
      const Eigen::VectorXd scan = supportFunction(set.ows, directions);
      const Eigen::VectorXd other_scan = supportFunction(other.ows, directions);
      for (std::size_t flat : {std::size_t{0}, std::size_t{1} << 30}) {
        for (int leaf : {1, 8}) {
          SCOPED_TRACE("kind " + std::to_string(kind) + ", groups " + std::to_string(groups) + ", flat " +
                       std::to_string(flat) + ", leaf " + std::to_string(leaf));
          const SurfaceSupportIndexOptions options{.leaf_vertices = leaf, .flat_scan_points = flat, .flat_probe_bytes = 0};
          const SurfaceSupportIndex index(set.ows, d, set.arms, options);
          const SurfaceSupportIndex other_index(other.ows, d, other.arms, options);
          ASSERT_EQ(index.scansFlat(), flat > 0);
          for (Eigen::Index j = 0; j < directions.rows(); ++j) {
            const Wrench n = directions.row(j).transpose();
            for (std::size_t budget : {1, 2, 5}) EXPECT_GE(index.query(n, budget).upper, scan(j) - 1e-13);
            const int hint = static_cast<int>(random() % static_cast<unsigned>(set.ows.rows()));
            for (int repeat = 0; repeat < 2; ++repeat) {
              const SupportBound exact = index.query(n, 0, hint);
              ASSERT_TRUE(exact.exact());
              EXPECT_NEAR(exact.upper, scan(j), 1e-13) << "direction " << j;
              ASSERT_GE(exact.argmax, 0);
              EXPECT_NEAR(set.ows.row(exact.argmax).dot(n.transpose()), scan(j), 1e-13);
              EXPECT_GE(index.query(n, 1).upper, scan(j) - 1e-13);
            }
            // The same direction on another index right after: its own answer, not the cached one.
            EXPECT_NEAR(other_index.query(n).upper, other_scan(j), 1e-13) << "direction " << j;
            const SupportBound again = index.query(n, 3);
            EXPECT_GE(again.upper, scan(j) - 1e-13) << "direction " << j;
            EXPECT_LE(again.lower, scan(j) + 1e-13) << "direction " << j;
          }
        }
      }
    }
  }
}

// The single-precision first pass changes nothing: the same value and maximiser, to the bit, as
// the double scan alone, flat and at the leaves, on meshes in both field forms, on sets of
// repeated arms where points tie exactly (pure-force directions mirror them), and on a set whose
// points differ by less than float can tell (1e-9 relative).
TEST(SurfaceSupportIndex, SinglePrecisionFilterGivesTheDoubleScansBits) {
  std::mt19937_64 random(43);
  const auto compare = [&](const WrenchPoints& ows, int d, const Points3& arms, const std::string& what) {
    WrenchPoints directions = mixedDirections(90, random);
    for (Eigen::Index j = 0; j < directions.rows(); j += 5) {  // pure forces and pure torques too
      directions.row(j).tail<3>().setZero();
      if (j % 10 == 0) directions.row(j) << 0, 0, 0, directions.row(j + 1).tail<3>().normalized();
      directions.row(j).normalize();
    }
    for (std::size_t flat : {std::size_t{0}, std::size_t{1} << 30}) {
      for (int leaf : {1, 8, 48}) {
        SCOPED_TRACE(what + ", flat " + std::to_string(flat > 0) + ", leaf " + std::to_string(leaf));
        SurfaceSupportIndexOptions options{.leaf_vertices = leaf, .flat_scan_points = flat, .flat_probe_bytes = 0};
        const SurfaceSupportIndex filtered(ows, d, arms, options);
        options.single_precision_filter = false;
        const SurfaceSupportIndex plain(ows, d, arms, options);
        for (Eigen::Index j = 0; j < directions.rows(); ++j) {
          const Wrench n = directions.row(j).transpose();
          const SupportBound a = filtered.query(n), b = plain.query(n);
          ASSERT_EQ(a.upper, b.upper) << "direction " << j;
          ASSERT_EQ(a.lower, b.lower) << "direction " << j;
          ASSERT_EQ(a.argmax, b.argmax) << "direction " << j;
          EXPECT_EQ(a.points_scanned, b.points_scanned) << "the same leaves: the work counts do not change";
        }
      }
    }
  };
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "knot1.off").mesh);
  const double s = object.properties().rho;
  const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s);
  for (int d : {5, 8}) {
    compare(objectWrenchPoints(object.mesh(), object.properties(), {0.5, d}, s), d, arms, "knot1, d " + std::to_string(d));
  }
  for (int kind = 0; kind < 4; ++kind) {
    const int d = kind == 2 ? 4 : 8;
    const GroupedSet set = groupedSet(kind, 40, d, random);
    compare(set.ows, d, set.arms, "grouped set " + std::to_string(kind));
  }
  // Near ties: one set of 8 edges repeated at arms 1e-9 apart, so that every lane's float maximum
  // is the same and only the double pass separates them.
  const GroupedSet base = groupedSet(0, 1, 8, random);
  const int copies = 200;
  Points3 near_arms(copies, 3);
  WrenchPoints near(copies * 8, 6);
  for (int k = 0; k < copies; ++k) {
    near_arms.row(k) = base.arms.row(0) * (1.0 + 1e-9 * static_cast<double>(k % 17) - 5e-10 * static_cast<double>(k % 5));
    for (int j = 0; j < 8; ++j) {
      const Eigen::Vector3d f = base.ows.row(j).head<3>().transpose(), r = near_arms.row(k).transpose();
      near.row(k * 8 + j) << f.transpose(), r.cross(f).transpose();
    }
  }
  compare(near, 8, near_arms, "near ties");
}

// NormBound: above every value the index computes (and every point's value) on meshes, round and
// degenerate sets, in the paired and the plain form; never looser than F |a| + T |b| with F and T
// the points' largest force and torque norms; and equal to a point's value where that point has
// both largest norms and n points along its two halves.
TEST(SurfaceSupportIndex, NormBoundHoldsAndIsTheForceAndTorqueNorms) {
  std::mt19937_64 random(31);
  const auto expectNormBound = [&](const WrenchPoints& ows, const Points3& arms, int d) {
    const double force = ows.leftCols<3>().rowwise().norm().maxCoeff();
    const double torque = ows.rightCols<3>().rowwise().norm().maxCoeff();
    const WrenchPoints directions = mixedDirections(150, random);
    const Eigen::VectorXd scan = supportFunction(ows, directions);
    for (std::size_t flat : {std::size_t{0}, std::size_t{1} << 30}) {
      const SurfaceSupportIndex index(ows, d, arms, {.flat_scan_points = flat, .flat_probe_bytes = 0});
      for (Eigen::Index j = 0; j < directions.rows(); ++j) {
        const Wrench n = directions.row(j).transpose();
        const double bound = index.normBound(n);
        EXPECT_GE(bound, index.query(n).upper) << "direction " << j;
        EXPECT_GE(bound, scan(j)) << "direction " << j;
        EXPECT_LE(bound, (force * n.head<3>().norm() + torque * n.tail<3>().norm()) * (1.0 + 1e-9)) << "direction " << j;
      }
    }
  };
  for (const char* name : {"sphere.off", "elephant.off"}) {
    SCOPED_TRACE(name);
    const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / name).mesh);
    const double s = object.properties().rho;
    for (int d : {8, 7}) {
      const FrictionModel model{0.5, d};
      expectNormBound(objectWrenchPoints(object.mesh(), object.properties(), model, s),
                      objectWrenchArms(object.mesh(), object.properties(), s), d);
    }
  }
  for (int kind = 0; kind < 4; ++kind) {
    SCOPED_TRACE("kind " + std::to_string(kind));
    const GroupedSet set = groupedSet(kind, 40, kind == 2 ? 4 : 8, random);
    expectNormBound(set.ows, set.arms, kind == 2 ? 4 : 8);
  }
  // Every point equal, w = (f, t): for n = (f / |f|, t / |t|) / sqrt(2), h(n) = (|f| + |t|) / sqrt(2)
  // = F |a| + T |b|, so the bound is h up to its slack.
  const GroupedSet same = groupedSet(1, 9, 8, random);
  const Eigen::Vector3d f = same.ows.row(0).head<3>().transpose(), t = same.ows.row(0).tail<3>().transpose();
  ASSERT_GT(t.norm(), 0.1);
  Wrench n;
  n << f.normalized(), t.normalized();
  n /= std::sqrt(2.0);
  const SurfaceSupportIndex index(same.ows, 8, same.arms);
  const double h = same.ows.row(0).dot(n.transpose());
  EXPECT_NEAR(index.normBound(n), h, 1e-10);
  EXPECT_GE(index.normBound(n), index.query(n).upper);
}

// A flat index remembers the exact answers of its thread's last 16 queries: a direction asked
// again within them (a facet's next bound level or its exact key, after other facets' queries) is
// answered without a scan and with the same bits, one asked 17 queries later is scanned again, and
// another index never takes an answer that is not its own.
TEST(SurfaceSupportIndex, FlatIndexRemembersItsRecentExactAnswers) {
  std::mt19937_64 random(37);
  const GroupedSet set = groupedSet(0, 60, 8, random);
  const GroupedSet other = groupedSet(0, 60, 8, random);
  const SurfaceSupportIndexOptions options{.flat_scan_points = std::size_t{1} << 30};
  const SurfaceSupportIndex index(set.ows, 8, set.arms, options), other_index(other.ows, 8, other.arms, options);
  ASSERT_TRUE(index.scansFlat());
  const WrenchPoints directions = mixedDirections(40, random);
  const Eigen::VectorXd scan = supportFunction(set.ows, directions);
  const Eigen::VectorXd other_scan = supportFunction(other.ows, directions);
  const auto direction = [&](Eigen::Index j) { return Wrench(directions.row(j).transpose()); };
  for (Eigen::Index j = 0; j < 16; ++j) {
    const SupportBound first = index.query(direction(j), 8);
    ASSERT_TRUE(first.exact());
    EXPECT_EQ(first.points_scanned, index.size());
    EXPECT_NEAR(first.upper, scan(j), 1e-13);
  }
  for (Eigen::Index j = 15; j >= 0; --j) {  // every one of the 16 still remembered, in any order
    const SupportBound again = index.query(direction(j), j % 2 == 0 ? 0 : 32);
    EXPECT_EQ(again.points_scanned, 0u) << "direction " << j;
    EXPECT_NEAR(again.upper, scan(j), 1e-13);
    EXPECT_EQ(again.argmax, index.query(direction(j)).argmax);
  }
  // The other index, for a direction this one remembers: its own answer, by its own scan.
  const SupportBound own = other_index.query(direction(3));
  EXPECT_EQ(own.points_scanned, other_index.size());
  EXPECT_NEAR(own.upper, other_scan(3), 1e-13);
  for (Eigen::Index j = 16; j < 33; ++j) index.query(direction(j));  // 17 queries of other directions
  const SupportBound forgotten = index.query(direction(2));
  EXPECT_EQ(forgotten.points_scanned, index.size());
  EXPECT_NEAR(forgotten.upper, scan(2), 1e-13);
  // A 1-node budget (the root bound, looked up only in the last answer) is still an upper bound.
  EXPECT_GE(index.query(direction(20), 1).upper, scan(20) - 1e-13);
}

// A search stopped by its budget is resumed when the same direction comes back with a larger
// budget or none (a facet's bound levels, then its exact key). Exact and the same bits as a fresh
// search, with the bound levels of several directions interleaved (more directions than the kept
// searches, so some are resumed and some start again) and another index's queries in between.
TEST(SurfaceSupportIndex, ResumedSearchesStayExact) {
  const GraspedObject object(loadMesh(testing::sourceDir() / "data/meshes/knot1.off").mesh);
  const double s = object.properties().rho;
  const WrenchPoints ows = objectWrenchPoints(object.mesh(), object.properties(), {0.5, 8}, s);
  const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s);
  const SurfaceSupportIndex index(ows, 8, arms, {.flat_probe_bytes = 0});
  const SurfaceSupportIndex fresh(ows, 8, arms, {.flat_probe_bytes = 0});
  ASSERT_FALSE(index.scansFlat());
  std::mt19937_64 random(47);
  for (int round = 0; round < 6; ++round) {
    const int count = 1 + 2 * round;  // 1 to 11 directions in flight
    WrenchPoints directions(count, 6);
    for (Eigen::Index j = 0; j < directions.rows(); ++j) {
      Wrench n = randomDirection(random);
      if (j % 3 == 1) n.tail<3>() *= 1e-2;
      directions.row(j) = n.normalized().transpose();
    }
    const Eigen::VectorXd scan = supportFunction(ows, directions);
    std::vector<std::size_t> visits(static_cast<std::size_t>(count), 0);
    for (std::size_t budget : {1, 8, 32, 128}) {
      for (Eigen::Index j = 0; j < directions.rows(); ++j) {
        const Wrench n = directions.row(j).transpose();
        const SupportBound partial = index.query(n, budget);
        EXPECT_GE(partial.upper, scan(j) - 1e-13) << "round " << round << " direction " << j << " budget " << budget;
        EXPECT_LE(partial.lower, scan(j) + 1e-13);
        visits[static_cast<std::size_t>(j)] += partial.nodes_visited;
        // Resumed or not, the visits of one direction so far stay within the budget's.
        if (count <= 4) {
          EXPECT_LE(visits[static_cast<std::size_t>(j)], (budget + 3) / 4) << "direction " << j;
        }
        if (j % 4 == 3) fresh.query(n, budget);  // another index in between
      }
    }
    for (Eigen::Index j = directions.rows() - 1; j >= 0; --j) {
      const Wrench n = directions.row(j).transpose();
      const SupportBound exact = index.query(n);
      ASSERT_TRUE(exact.exact());
      EXPECT_NEAR(exact.upper, scan(j), 1e-13) << "round " << round << " direction " << j;
      EXPECT_EQ(exact.upper, fresh.query(n).upper) << "round " << round << " direction " << j;
      ASSERT_GE(exact.argmax, 0);
      EXPECT_NEAR(ows.row(exact.argmax).dot(n.transpose()), scan(j), 1e-13);
    }
  }
}

// Above flat_scan_points the build probes the tree and may keep the flat scan: exact either way,
// on random and degenerate sets (sets where every point ties choose flat, round ones the tree),
// with bounded searches around the exact ones; without the probe's memory it is always the tree.
TEST(SurfaceSupportIndex, ProbeChoosesFlatOrTreeAndStaysExact) {
  std::mt19937_64 random(31);
  int chose_flat = 0, chose_tree = 0;
  for (int kind = 0; kind < 4; ++kind) {
    for (int groups : {9, 60, 250, 700}) {
      const int d = kind == 2 ? 4 : 8;
      const GroupedSet set = groupedSet(kind, groups, d, random);
      WrenchPoints directions(40, 6);
      for (Eigen::Index j = 0; j < directions.rows(); ++j) {
        Wrench n = randomDirection(random);
        if (j % 4 == 1) n.tail<3>().setZero();
        if (j % 4 == 2) n.head<3>() *= 1e-3;
        directions.row(j) = n.normalized().transpose();
      }
      const Eigen::VectorXd scan = supportFunction(set.ows, directions);
      const auto size = static_cast<std::size_t>(set.ows.rows());
      for (int leaf : {1, 8}) {
        SCOPED_TRACE("kind " + std::to_string(kind) + ", groups " + std::to_string(groups) + ", leaf " + std::to_string(leaf));
        const SurfaceSupportIndex index(set.ows, d, set.arms, {.leaf_vertices = leaf, .flat_scan_points = 0});
        const SurfaceSupportIndex tree(set.ows, d, set.arms, {.leaf_vertices = leaf, .flat_scan_points = 0, .flat_probe_bytes = 0});
        ASSERT_FALSE(tree.scansFlat());
        (index.scansFlat() ? chose_flat : chose_tree) += 1;
        // every index holds the field arrays (3 + 3 + 3 d/2 doubles a vertex for these cones of
        // opposite edges, and a lane of padding): the leaves read them as the flat scan does
        ASSERT_TRUE(tree.pairedForm());
        const std::size_t field_bytes = static_cast<std::size_t>(groups + 7) * (6 + 3 * (d / 2)) * sizeof(double);
        EXPECT_EQ(index.memoryBytes(), tree.memoryBytes());
        EXPECT_GE(tree.memoryBytes(), field_bytes);
        for (Eigen::Index j = 0; j < directions.rows(); ++j) {
          const Wrench n = directions.row(j).transpose();
          EXPECT_GE(index.query(n, 1).upper, scan(j) - 1e-13);
          const int hint = static_cast<int>(random() % static_cast<unsigned>(size));
          const SupportBound exact = index.query(n, 0, j % 2 == 0 ? hint : -1);
          ASSERT_TRUE(exact.exact());
          EXPECT_NEAR(exact.upper, scan(j), 1e-13) << "direction " << j;
          ASSERT_GE(exact.argmax, 0);
          EXPECT_NEAR(set.ows.row(exact.argmax).dot(n.transpose()), scan(j), 1e-13);
          if (index.scansFlat()) {
            EXPECT_EQ(exact.points_scanned, size);
          }
          const SupportBound by_tree = tree.query(n);
          EXPECT_NEAR(by_tree.upper, scan(j), 1e-13) << "direction " << j;
          EXPECT_LE(by_tree.points_scanned, size);
          const SupportBound again = index.query(n, 3);
          EXPECT_GE(again.upper, scan(j) - 1e-13) << "direction " << j;
          EXPECT_LE(again.lower, scan(j) + 1e-13) << "direction " << j;
        }
      }
    }
  }
  EXPECT_GT(chose_flat, 0);
  EXPECT_GT(chose_tree, 0);
}

// The bundled ellipsoid (5,136 points at d = 8) is scanned flat by the probe's choice, the knot
// (25,600) searches the tree; the memory cap keeps the flat arrays away from larger meshes.
TEST(SurfaceSupportIndex, ProbeChoiceOnMeshes) {
  for (const auto& [file, flat] : {std::pair{"examples/ellipsoid.off", true}, std::pair{"data/meshes/knot1.off", false}}) {
    const GraspedObject object(loadMesh(testing::sourceDir() / file).mesh);
    const double s = object.properties().rho;
    const WrenchPoints ows = objectWrenchPoints(object.mesh(), object.properties(), {0.5, 8}, s);
    const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s);
    EXPECT_EQ(SurfaceSupportIndex(ows, 8, arms).scansFlat(), flat) << file;
    EXPECT_FALSE(SurfaceSupportIndex(ows, 8, arms, {.flat_probe_bytes = 1000}).scansFlat()) << file;
  }
}

// The point of the index: a query visits a small part of the tree.
TEST(SurfaceSupportIndex, PrunesMostOfAnOws) {
  std::mt19937_64 random(5);
  const GraspedObject object(testing::ellipsoid(4, 1.0, 0.6, 0.4));  // 2562 vertices, 20496 points
  const double s = object.properties().rho;
  const WrenchPoints ows = objectWrenchPoints(object.mesh(), object.properties(), {0.5, 8}, s);
  const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s);
  // with leaves of up to 8 vertices, a query scans under 5% of the points; with the default
  // leaves (up to 48 vertices, 6 lanes of the scan kernel) under 25%, in fewer visits
  const SurfaceSupportIndex small_leaves(ows, 8, arms, {.leaf_vertices = 8, .flat_scan_points = 0, .flat_probe_bytes = 0});
  const SurfaceSupportIndex index(ows, 8, arms, {.flat_scan_points = 0, .flat_probe_bytes = 0});
  std::size_t scanned = 0, scanned_small = 0, visits = 0, visits_small = 0;
  for (int j = 0; j < 100; ++j) {
    const Wrench n = randomDirection(random);
    const SupportBound small = small_leaves.query(n), bound = index.query(n);
    EXPECT_EQ(small.upper, bound.upper);  // the same kernel: the same bits
    scanned_small += small.points_scanned;
    visits_small += small.nodes_visited;
    scanned += bound.points_scanned;
    visits += bound.nodes_visited;
  }
  EXPECT_LT(static_cast<double>(scanned_small) / 100.0, 0.05 * static_cast<double>(ows.rows()));
  EXPECT_LT(static_cast<double>(scanned) / 100.0, 0.25 * static_cast<double>(ows.rows()));
  EXPECT_LT(visits, visits_small);
}

TEST(SurfaceSupportIndex, RejectsPointsOfTheWrongForm) {
  const GraspedObject object(testing::icosphere(1));
  const double s = object.properties().rho;
  WrenchPoints ows = objectWrenchPoints(object.mesh(), object.properties(), {0.5, 8}, s);
  const Points3 arms = objectWrenchArms(object.mesh(), object.properties(), s);
  EXPECT_THROW(SurfaceSupportIndex(ows, 6, arms), InputError) << "row count is not vertices * d";
  EXPECT_THROW(SurfaceSupportIndex(ows.topRows(0), 8, arms.topRows(0)), InputError) << "empty";
  WrenchPoints shifted = ows;
  shifted(17, 4) += 1e-3;  // a torque that is not arm x f
  EXPECT_THROW(SurfaceSupportIndex(shifted, 8, arms), InputError);
  WrenchPoints long_force = ows;
  long_force.row(3).head<3>() *= 2.0;
  EXPECT_THROW(SurfaceSupportIndex(long_force, 8, arms), InputError);
  EXPECT_THROW(SurfaceSupportIndex(ows, 8, arms, {.leaf_vertices = 0}), InputError);
}

// GraspedObject builds the surface index for its OWS (not the generic 6-D tree).
TEST(SurfaceSupportIndex, IsWhatGraspedObjectUses) {
  const GraspedObject object(testing::icosphere(2));
  const SupportQueries& index = object.objectWrenchSpace({0.5, 8}, object.properties().rho).supportIndex();
  EXPECT_NE(dynamic_cast<const SurfaceSupportIndex*>(&index), nullptr);
}

// The unit-normal-component convention has edges longer than 1: the surface bound does not apply,
// so GraspedObject falls back to the generic index, and `support` still equals `brute`.
TEST(SurfaceSupportIndex, UnitNormalConventionUsesTheGenericIndexAndStaysExact) {
  const GraspedObject object(testing::ellipsoid(2, 1.0, 0.7, 0.5));
  FrictionModel model{0.5, 8};
  model.convention = ConeConvention::kUnitNormalComponent;
  const SupportQueries& index = object.objectWrenchSpace(model, object.properties().rho).supportIndex();
  EXPECT_NE(dynamic_cast<const SupportIndex*>(&index), nullptr);
  std::mt19937_64 random(8);
  const std::vector<testing::ReferenceGrasp> grasps = testing::forceClosureGrasps(object, model, 4, 5, 100, random);
  for (const auto& [contacts, brute] : grasps) {
    EvaluationOptions options;
    options.method = Method::kSupport;
    const GraspQuality support = object.evaluate(contacts, ::graspq::testing::withModel(options, model));
    ASSERT_EQ(support.status, QualityStatus::kOk) << support.message;
    EXPECT_NEAR(support.qows, brute.qows, 1e-9 * brute.qows);
    EXPECT_NEAR(support.q1, brute.q1, 1e-9 * brute.q1);
  }
  EXPECT_EQ(grasps.size(), 5u);
}

}  // namespace
}  // namespace graspq
