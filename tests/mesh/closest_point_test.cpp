// SurfaceLocator (the AABB tree) against brute-force scans over every triangle.
#include "graspq/mesh/closest_point.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

struct Corners {
  Eigen::Vector3d a, b, c;
};

Corners corners(const TriangleMesh& mesh, const MeshProperties& properties, Eigen::Index t) {
  const Triangles& f = properties.oriented_triangles;
  return {mesh.vertices.row(f(t, 0)), mesh.vertices.row(f(t, 1)), mesh.vertices.row(f(t, 2))};
}

bool hasArea(const Corners& t) { return (t.b - t.a).cross(t.c - t.a).norm() != 0.0; }

/// The closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5):
/// Voronoi regions of the vertices, then the edges, then the face.
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Corners& t) {
  const Eigen::Vector3d ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return t.a;
  const Eigen::Vector3d bp = p - t.b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return t.b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return t.a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - t.c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return t.c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return t.a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return t.b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (t.c - t.b);
  const double denom = 1.0 / (va + vb + vc);
  return t.a + ab * (vb * denom) + ac * (vc * denom);
}

/// The smallest distance from p to a triangle of non-zero area, by a scan over all of them.
double bruteForceDistance(const TriangleMesh& mesh, const MeshProperties& properties, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index t = 0; t < properties.oriented_triangles.rows(); ++t) {
    const Corners c = corners(mesh, properties, t);
    if (hasArea(c)) best = std::min(best, (p - closestOnTriangle(p, c)).norm());
  }
  return best;
}

/// Every t > min_distance at which the ray o + t u (u unit) crosses a triangle of non-zero area
/// (Moller-Trumbore), sorted.
std::vector<double> bruteForceRayDistances(const TriangleMesh& mesh, const MeshProperties& properties,
                                           const Eigen::Vector3d& o, const Eigen::Vector3d& u, double min_distance) {
  std::vector<double> hits;
  for (Eigen::Index t = 0; t < properties.oriented_triangles.rows(); ++t) {
    const Corners c = corners(mesh, properties, t);
    if (!hasArea(c)) continue;
    const Eigen::Vector3d e1 = c.b - c.a, e2 = c.c - c.a, h = u.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-300) continue;
    const Eigen::Vector3d s = o - c.a;
    const double bu = s.dot(h) / det;
    const Eigen::Vector3d q = s.cross(e1);
    const double bv = u.dot(q) / det;
    if (bu < 0 || bv < 0 || bu + bv > 1) continue;
    const double distance = e2.dot(q) / det;
    if (distance > min_distance) hits.push_back(distance);
  }
  std::sort(hits.begin(), hits.end());
  return hits;
}

/// Random query points: uniform in the bounding box grown by half its size, and points close to
/// the surface on both sides (where the closest triangle is hardest to get right).
std::vector<Eigen::Vector3d> queryPoints(const TriangleMesh& mesh, const MeshProperties& properties, int count,
                                         std::mt19937_64& random) {
  const Eigen::Vector3d lo = mesh.vertices.colwise().minCoeff(), hi = mesh.vertices.colwise().maxCoeff();
  const Eigen::Vector3d size = hi - lo;
  std::uniform_real_distribution<double> unit(0.0, 1.0), signed_unit(-1.0, 1.0);
  const SurfaceSampler sampler(mesh, properties);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    if (i % 2 == 0) {
      const Eigen::Vector3d r(unit(random), unit(random), unit(random));
      points.push_back(lo - 0.5 * size + 2.0 * size.cwiseProduct(r));
    } else {
      const SurfacePoint s = sampler.sample(random);
      points.push_back(s.position + 0.02 * size.norm() * signed_unit(random) * s.normal);
    }
  }
  return points;
}

/// Checks `count` random queries against the brute-force scan: same distance, a point on the
/// triangle returned, that triangle's outward normal.
void expectClosestMatchesBruteForce(const TriangleMesh& mesh, int count, std::uint64_t seed) {
  const MeshProperties properties = computeMeshProperties(mesh);
  const SurfaceLocator locator(mesh, properties);
  const double scale = (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
  const double tolerance = 1e-12 * scale;
  std::mt19937_64 random(seed);
  for (const Eigen::Vector3d& q : queryPoints(mesh, properties, count, random)) {
    const ClosestPoint found = locator.closest(q);
    SCOPED_TRACE(::testing::Message() << "query " << q.transpose());
    EXPECT_NEAR(found.distance, bruteForceDistance(mesh, properties, q), tolerance);
    EXPECT_NEAR(found.distance, (q - found.point.position).norm(), tolerance);
    ASSERT_GE(found.point.triangle, 0);
    const Corners t = corners(mesh, properties, found.point.triangle);
    // On that triangle, to a looser tolerance: CGAL projects onto the triangle's plane, which for
    // a needle (gearwheel.stl has 24.9 x 0.08 triangles) leaves ~1e-12 of its length off it.
    EXPECT_LE((found.point.position - closestOnTriangle(found.point.position, t)).norm(), 100 * tolerance);
    const Eigen::Vector3d normal = (t.b - t.a).cross(t.c - t.a).normalized();
    EXPECT_LE((found.point.normal - normal).norm(), 1e-15);
  }
}

TEST(SurfaceLocator, ClosestPointMatchesBruteForceOnGeneratedShapes) {
  std::mt19937_64 random(11);
  const Eigen::Matrix3d rotation = testing::randomRotation(random);
  expectClosestMatchesBruteForce(testing::icosphere(3, 0.05), 1000, 1);
  expectClosestMatchesBruteForce(testing::ellipsoid(2, 0.06, 0.04, 0.03), 1000, 2);
  expectClosestMatchesBruteForce(testing::box(0.1, 0.02, 0.05, 3), 1000, 3);
  expectClosestMatchesBruteForce(
      testing::transformed(testing::box(1.0, 2.0, 3.0, 2), rotation, Eigen::Vector3d(10.0, -5.0, 2.0)), 1000, 4);
}

TEST(SurfaceLocator, ClosestPointMatchesBruteForceOnEveryDataMesh) {
  for (const auto& entry : std::filesystem::directory_iterator(testing::dataDir() / "meshes")) {
    SCOPED_TRACE(entry.path().string());
    const TriangleMesh mesh = loadMesh(entry.path()).mesh;
    // A scan of bunny-70k costs 70k triangles per query: fewer queries there.
    expectClosestMatchesBruteForce(mesh, mesh.triangles.rows() > 20000 ? 60 : 200, 5);
  }
}

TEST(SurfaceLocator, PointsOnTheSurfaceAreTheirOwnClosestPoint) {
  const TriangleMesh mesh = testing::ellipsoid(3, 0.06, 0.04, 0.03);
  const MeshProperties properties = computeMeshProperties(mesh);
  const SurfaceLocator locator(mesh, properties);
  const SurfaceSampler sampler(mesh, properties);
  std::mt19937_64 random(3);
  int same_triangle = 0;
  for (int i = 0; i < 500; ++i) {
    const SurfacePoint s = sampler.sample(random);
    const ClosestPoint found = locator.closest(s.position);
    EXPECT_LT(found.distance, 1e-15);
    // A sampled point is inside its triangle (almost surely not on an edge): the same triangle,
    // the same normal.
    if (found.point.triangle == s.triangle) {
      ++same_triangle;
      EXPECT_LE((found.point.normal - s.normal).norm(), 1e-15);
    }
    // Outward on a convex shape centred at the origin.
    EXPECT_GT(found.point.normal.dot(s.position), 0.0);
  }
  EXPECT_GE(same_triangle, 495);
}

TEST(SurfaceLocator, RayHitsMatchBruteForce) {
  const TriangleMesh sphere = testing::icosphere(3, 1.0);
  const TriangleMesh shifted_box = testing::transformed(testing::box(1.0, 0.5, 0.25, 3), Eigen::Matrix3d::Identity(),
                                                        Eigen::Vector3d(0.1, 0.2, 0.3));
  std::mt19937_64 random(8);
  std::normal_distribution<double> gaussian;
  for (const TriangleMesh* mesh : {&sphere, &shifted_box}) {
    const MeshProperties properties = computeMeshProperties(*mesh);
    const SurfaceLocator locator(*mesh, properties);
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d origin(1.5 * gaussian(random), 1.5 * gaussian(random), 1.5 * gaussian(random));
      const Eigen::Vector3d direction =
          Eigen::Vector3d(gaussian(random), gaussian(random), gaussian(random)).normalized();
      const std::vector<RayHit> hits =
          locator.rayHits(origin, 2.5 * direction);  // any length: distances along the unit
      const std::vector<double> expected = bruteForceRayDistances(*mesh, properties, origin, direction, 0.0);
      ASSERT_EQ(hits.size(), expected.size()) << "ray " << origin.transpose() << " -> " << direction.transpose();
      for (std::size_t k = 0; k < hits.size(); ++k) {
        EXPECT_NEAR(hits[k].distance, expected[k], 1e-12);
        EXPECT_LE((hits[k].point.position - (origin + expected[k] * direction)).norm(), 1e-12);
        // The ray crosses a closed surface: the last crossing leaves (normal along the ray), the
        // one before enters, and so on.
        EXPECT_EQ(hits[k].point.normal.dot(direction) > 0, k % 2 == (hits.size() - 1) % 2) << k;
      }
    }
  }
}

TEST(SurfaceLocator, RayFromInsideTheBoxLeavesThroughTheFaceAhead) {
  const TriangleMesh mesh = testing::box(1.0, 2.0, 3.0, 2);
  const SurfaceLocator locator(mesh, computeMeshProperties(mesh));
  const std::vector<RayHit> hits = locator.rayHits(Eigen::Vector3d(0.13, 0.71, 0.3), Eigen::Vector3d(0, 0, 1));
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].distance, 2.7, 1e-15);
  EXPECT_EQ(hits[0].point.normal, Eigen::Vector3d(0, 0, 1));
  // min_distance drops the hits before it; a ray pointing away finds nothing.
  EXPECT_TRUE(locator.rayHits(Eigen::Vector3d(0.13, 0.71, 0.3), Eigen::Vector3d(0, 0, 1), 2.8).empty());
  EXPECT_TRUE(locator.rayHits(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(0, 0, 1)).empty());
}

TEST(SurfaceLocator, ZeroAreaTrianglesAreLeftOut) {
  const TriangleMesh mesh = loadMesh(testing::dataDir() / "meshes" / "degtri_sliding.off").mesh;
  const MeshProperties properties = computeMeshProperties(mesh);
  ASSERT_GT(properties.degenerate_triangles, 0u);
  const SurfaceLocator locator(mesh, properties);
  EXPECT_EQ(locator.triangleCount(), static_cast<std::size_t>(mesh.triangles.rows()) - properties.degenerate_triangles);
  std::mt19937_64 random(4);
  std::uniform_real_distribution<double> coordinate(-3.0, 8.0);
  for (int i = 0; i < 300; ++i) {
    const ClosestPoint found = locator.closest({coordinate(random), coordinate(random), coordinate(random)});
    const Corners t = corners(mesh, properties, found.point.triangle);
    EXPECT_TRUE(hasArea(t));
    EXPECT_TRUE(found.point.normal.allFinite());
    EXPECT_NEAR(found.point.normal.norm(), 1.0, 1e-15);
  }
}

TEST(SurfaceLocator, BadQueriesAreInputErrors) {
  const TriangleMesh mesh = testing::icosphere(1);
  const SurfaceLocator locator(mesh, computeMeshProperties(mesh));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(locator.closest({nan, 0, 0}), InputError);
  EXPECT_THROW(locator.closest({std::numeric_limits<double>::infinity(), 0, 0}), InputError);
  EXPECT_THROW(locator.rayHits({0, 0, 0}, {0, 0, 0}), InputError);
  EXPECT_THROW(locator.rayHits({0, nan, 0}, {0, 0, 1}), InputError);
}

TEST(SurfaceLocator, ConcurrentQueriesAgreeWithSerialOnes) {
  const TriangleMesh mesh = testing::ellipsoid(3, 3.0, 2.0, 1.0);
  const GraspedObject object(mesh);
  std::mt19937_64 random(6);
  const std::vector<Eigen::Vector3d> queries = queryPoints(object.mesh(), object.properties(), 2000, random);
  // Both threads ask the object for its locator at once: it is built once.
  std::vector<ClosestPoint> first(queries.size()), second(queries.size());
  const SurfaceLocator* seen[2] = {nullptr, nullptr};
  auto work = [&](int thread, std::vector<ClosestPoint>& out) {
    seen[thread] = &object.surfaceLocator();
    for (std::size_t i = 0; i < queries.size(); ++i) out[i] = seen[thread]->closest(queries[i]);
  };
  std::thread a(work, 0, std::ref(first)), b(work, 1, std::ref(second));
  a.join();
  b.join();
  EXPECT_EQ(seen[0], seen[1]);
  const SurfaceLocator serial(object.mesh(), object.properties());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const ClosestPoint expected = serial.closest(queries[i]);
    for (const ClosestPoint* got : {&first[i], &second[i]}) {
      EXPECT_EQ(got->point.triangle, expected.point.triangle);
      EXPECT_EQ(got->point.position, expected.point.position);
      EXPECT_EQ(got->distance, expected.distance);
    }
  }
}

TEST(SurfaceLocator, SnappingMovesContactsWithoutNormalOntoTheSurface) {
  const GraspedObject object(testing::box(1.0, 2.0, 3.0, 2));
  GraspSpec grasp = parseGrasp(nlohmann::json::parse(R"({"id": "s", "contacts": [
      {"position": [1.25, 0.5, -1.0]},
      {"position": [-1, 0, 0], "normal": [-1, 0, 0]},
      {"position": [0.2, -0.3, 2.9]}]})"),
                               "test", "s");
  ASSERT_EQ(grasp.contacts_without_normal, (std::vector<std::size_t>{0, 2}));
  const std::vector<SnappedContact> snapped = snapContactsWithoutNormal(grasp, object.surfaceLocator());
  ASSERT_EQ(snapped.size(), 2u);
  EXPECT_EQ(snapped[0].contact, 0u);
  EXPECT_NEAR(snapped[0].distance, 0.25, 1e-15);
  EXPECT_EQ(grasp.contacts[0].normal, Eigen::Vector3d(1, 0, 0));
  EXPECT_LE((grasp.contacts[0].position - Eigen::Vector3d(1.0, 0.5, -1.0)).norm(), 1e-15);
  EXPECT_EQ(snapped[1].contact, 2u);
  EXPECT_NEAR(snapped[1].distance, 0.1, 1e-15);  // from inside, to the nearest face z = 3
  EXPECT_EQ(grasp.contacts[2].normal, Eigen::Vector3d(0, 0, 1));
  // The contact that had a normal is untouched, and nothing is left to snap.
  EXPECT_EQ(grasp.contacts[1].position, Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(grasp.contacts[1].normal, Eigen::Vector3d(-1, 0, 0));
  EXPECT_TRUE(grasp.contacts_without_normal.empty());
  EXPECT_TRUE(snapContactsWithoutNormal(grasp, object.surfaceLocator()).empty());
}

}  // namespace
}  // namespace graspq
