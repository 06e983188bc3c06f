#include "graspq/hull/support_index.h"

#include <gtest/gtest.h>

#include <random>

#include "graspq/grasp/grasped_object.h"
#include "graspq/metrics/brute_force.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using testing::randomDirection;

// The index gives exactly the scan's maximum, on an OWS and on unstructured point sets.
TEST(SupportIndex, ExactAgainstScan) {
  std::mt19937_64 random(3);
  const GraspedObject object(testing::ellipsoid(3, 1.0, 0.6, 0.4));
  std::normal_distribution<double> normal;
  WrenchPoints gaussian(3001, 6);
  for (Eigen::Index i = 0; i < gaussian.rows(); ++i) {
    for (int k = 0; k < 6; ++k) gaussian(i, k) = normal(random);
  }
  WrenchPoints duplicated(200, 6);  // many identical points, a degenerate tree
  for (Eigen::Index i = 0; i < duplicated.rows(); ++i) duplicated.row(i) = gaussian.row(i % 7);
  const WrenchPoints& ows = object.objectWrenchPoints({0.5, 8}, object.properties().rho);
  for (const WrenchPoints* points : std::initializer_list<const WrenchPoints*>{&ows, &gaussian, &duplicated}) {
    for (int leaf : {1, 4, 16, 64}) {
      const SupportIndex index(*points, {.leaf_size = leaf});
      const double force = points->leftCols<3>().rowwise().norm().maxCoeff();
      const double torque = points->rightCols<3>().rowwise().norm().maxCoeff();
      WrenchPoints directions(50, 6);
      for (Eigen::Index j = 0; j < directions.rows(); ++j) directions.row(j) = randomDirection(random).transpose();
      const Eigen::VectorXd scan = supportFunction(*points, directions);
      for (Eigen::Index j = 0; j < directions.rows(); ++j) {
        const Wrench n = directions.row(j).transpose();
        const SupportBound exact = index.query(n);
        ASSERT_TRUE(exact.exact());
        EXPECT_NEAR(exact.upper, scan(j), 1e-14);  // summation order only
        EXPECT_NEAR(points->row(exact.argmax).dot(n.transpose()), scan(j), 1e-14);
        const SupportBound partial = index.query(n, 5);
        EXPECT_LE(partial.lower, scan(j) + 1e-14);
        EXPECT_GE(partial.upper, scan(j) - 1e-14);
        EXPECT_GE(index.upperBound(n), scan(j) - 1e-14);
        const double norms = force * n.head<3>().norm() + torque * n.tail<3>().norm();
        EXPECT_GE(index.normBound(n), scan(j)) << "F |a| + T |b| bounds every point's value";
        EXPECT_LE(index.normBound(n), norms * (1.0 + 1e-9)) << "and no more loosely";
        EXPECT_NEAR(index.query(n, 0, static_cast<int>(j) % static_cast<int>(points->rows())).upper, scan(j), 1e-14) << "hint";
      }
    }
  }
}

TEST(SupportIndex, PrunesMostOfAnOws) {
  std::mt19937_64 random(4);
  const GraspedObject object(testing::ellipsoid(4, 1.0, 0.6, 0.4));  // 2562 vertices, 20496 points
  const WrenchPoints& ows = object.objectWrenchPoints({0.5, 8}, object.properties().rho);
  const SupportIndex index(ows);
  std::size_t scanned = 0;
  const int queries = 200;
  for (int q = 0; q < queries; ++q) scanned += index.query(randomDirection(random)).points_scanned;
  EXPECT_LT(static_cast<double>(scanned) / queries, 0.1 * static_cast<double>(ows.rows()));
}

TEST(SupportIndex, RejectsEmptyInput) { EXPECT_THROW(SupportIndex(WrenchPoints(0, 6)), InputError); }

}  // namespace
}  // namespace graspq
