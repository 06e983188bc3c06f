#include "graspq/wrench/friction_cone.h"

#include <gtest/gtest.h>

#include <cmath>

namespace graspq {
namespace {

TEST(TangentBasis, FollowsTheSmallestComponentRuleWithFirstOnTies) {
  Eigen::Vector3d t1, t2;
  // u = -e_z: |u| = (0, 0, 1), the smallest is x (first of the tie x, y): e = e_x.
  tangentBasis(-Eigen::Vector3d::UnitZ(), t1, t2);
  EXPECT_LT((t1 - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_LT((t2 - (-Eigen::Vector3d::UnitZ()).cross(Eigen::Vector3d::UnitX())).norm(), 1e-15);
  // u = (0.6, 0.0, -0.8)/1: smallest is y.
  tangentBasis(Eigen::Vector3d(0.6, 0.0, -0.8), t1, t2);
  EXPECT_LT((t1 - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // u with all components equal in magnitude: the first, x.
  const Eigen::Vector3d u = Eigen::Vector3d(-1, 1, -1).normalized();
  tangentBasis(u, t1, t2);
  const Eigen::Vector3d expected = (Eigen::Vector3d::UnitX() - u.x() * u).normalized();
  EXPECT_LT((t1 - expected).norm(), 1e-15);
  EXPECT_NEAR(t1.dot(u), 0.0, 1e-15);
  EXPECT_NEAR(t2.dot(u), 0.0, 1e-15);
  EXPECT_NEAR(t1.dot(t2), 0.0, 1e-15);
  EXPECT_LT((t1.cross(t2) - u).norm(), 1e-15) << "right-handed (t1, t2, u)";
}

TEST(FrictionCone, UnitEdgesAtTheFrictionAngleAroundTheInwardNormal) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.5, 0.7).normalized();
  for (double mu : {0.2, 0.5, 1.0}) {
    for (int d : {3, 4, 8, 16}) {
      const Points3 edges = frictionConeEdges(n, {mu, d, ConeConvention::kUnitEdges});
      ASSERT_EQ(edges.rows(), d);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int j = 0; j < d; ++j) {
        const Eigen::Vector3d f = edges.row(j).transpose();
        EXPECT_NEAR(f.norm(), 1.0, 1e-15);
        EXPECT_NEAR(std::acos(f.dot(-n)), std::atan(mu), 1e-12);
        sum += f;
      }
      EXPECT_LT((sum.normalized() + n).norm(), 1e-12) << "edges symmetric around -n";
    }
  }
  // Edge 0 lies along t1.
  Eigen::Vector3d t1, t2;
  tangentBasis(-n, t1, t2);
  const Points3 edges = frictionConeEdges(n, {0.5, 8});
  EXPECT_LT((edges.row(0).transpose() - (-n + 0.5 * t1).normalized()).norm(), 1e-15);
  EXPECT_LT((edges.row(2).transpose() - (-n + 0.5 * t2).normalized()).norm(), 1e-15);
}

TEST(FrictionCone, UnitNormalComponentConvention) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  const Points3 edges = frictionConeEdges(n, {0.5, 6, ConeConvention::kUnitNormalComponent});
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(edges.row(j).dot(-n.transpose()), 1.0, 1e-15);
    EXPECT_NEAR(edges.row(j).norm(), std::sqrt(1.25), 1e-15);
  }
}

TEST(FrictionModel, RejectsBadParameters) {
  EXPECT_THROW(validateFrictionModel({0.0, 8}), InputError);
  EXPECT_THROW(validateFrictionModel({-1.0, 8}), InputError);
  EXPECT_THROW(validateFrictionModel({std::nan(""), 8}), InputError);
  EXPECT_THROW(validateFrictionModel({0.5, 2}), InputError);
  EXPECT_NO_THROW(validateFrictionModel({0.5, 3}));
}

}  // namespace
}  // namespace graspq
