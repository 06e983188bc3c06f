// The disturbance-force surface (Figs. 7 and 8 of Liu and Carpin, "A fast algorithm for grasp
// quality evaluation using the object wrench space", IEEE CASE 2015) and the Q_OWS check at the OWS
// edge directions: I(u) against ray-shooting LPs (GLPK), mirror symmetry, the exact statements
// of include/graspq/metrics/disturbance_surface.h against the reference method `brute`.
#include "graspq/metrics/disturbance_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "support/evaluation.h"
#include "support/lp_ray.h"
#include "support/paths.h"
#include "support/shapes.h"

namespace graspq {
namespace {

using testing::relativeDifference;

EvaluationOptions bruteOptions() {
  EvaluationOptions options;
  options.method = Method::kBrute;
  return options;
}

/// The first force-closure grasp of `n` random contacts (by the reference method), deterministic.
std::vector<Contact> forceClosureGrasp(const GraspedObject& object, const FrictionModel& model, int n,
                                       std::mt19937_64& random) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    std::vector<Contact> contacts = testing::randomContacts(object.mesh(), n, random);
    const GraspQuality q = object.evaluate(contacts, ::graspq::testing::withModel(bruteOptions(), model));
    if (q.force_closure && q.q1 > 1e-6) return contacts;
  }
  ADD_FAILURE() << "no force-closure grasp in 1000 attempts";
  return {};
}

/// A seeded force-closure grasp of 4 contacts on the ellipsoid of semi-axes (0.06, 0.04, 0.03)
/// subdivided `subdivisions` times, friction {0.5, 8}, with its disturbance cones and resistance.
struct BlobGrasp {
  BlobGrasp(int subdivisions, std::uint64_t seed)
      : blob(testing::ellipsoid(subdivisions, 0.06, 0.04, 0.03)),
        contacts([&] {
          std::mt19937_64 random(seed);
          return forceClosureGrasp(blob, model, 4, random);
        }()),
        cones(blob.mesh(), blob.properties(), model),
        resistance(cones, contacts) {}
  BlobGrasp(const BlobGrasp&) = delete;  // the cones and the resistance refer to the members
  BlobGrasp& operator=(const BlobGrasp&) = delete;

  const GraspedObject blob;
  const FrictionModel model{0.5, 8};
  const std::vector<Contact> contacts;
  const DisturbanceCones cones;
  const DisturbanceResistance resistance;
};

/// Whether unit u lies in the cone of the d unit edges (rows) around `axis`, decided apart from
/// the library: u is inside iff the point where its ray meets the plane of the edges' tips
/// (axis . x = cos(alpha)) is inside the convex polygon of the tips. Returns the signed
/// distance-like margin (> 0 inside, < 0 outside) so that callers can avoid boundary cases.
double polygonMargin(const Points3& edges, const Eigen::Vector3d& axis, const Eigen::Vector3d& u) {
  const double height = axis.dot(edges.row(0).transpose());
  if (axis.dot(u) <= 0.0) return -1.0;
  const Eigen::Vector3d q = u * (height / axis.dot(u));
  double margin = std::numeric_limits<double>::infinity();
  const Eigen::Index d = edges.rows();
  for (Eigen::Index k = 0; k < d; ++k) {
    const Eigen::Vector3d a = edges.row(k).transpose(), b = edges.row((k + 1) % d).transpose();
    // Counter-clockwise about the axis: (b - a) x (q - a) points along the axis when q is inside.
    margin = std::min(margin, (b - a).cross(q - a).dot(axis) / (b - a).norm());
  }
  return margin;
}

/// I(u) by LPs: the admitting vertices decided here (circular: angle to the axis; polyhedral:
/// polygonMargin), then the smallest LP ray exit scale of their wrenches. `margin_out` is the
/// smallest distance of u to any cone boundary (the test skips directions too close to one).
struct LpIntensity {
  double intensity = std::numeric_limits<double>::quiet_NaN();
  int admitting = 0;
  double boundary_distance = std::numeric_limits<double>::infinity();
};

LpIntensity intensityByLp(const GraspedObject& object, const std::vector<Contact>& contacts, const FrictionModel& model,
                          AdmissibleCone cone, const Eigen::Vector3d& u) {
  const MeshProperties& p = object.properties();
  const WrenchPoints gws = graspWrenchPoints(contacts, p.center_of_mass, model, p.rho);
  testing::RayExitLP lp(gws);
  const double alpha = std::atan(model.friction);
  LpIntensity out;
  out.intensity = std::numeric_limits<double>::infinity();
  for (int v : p.normal_vertices) {
    const Eigen::Vector3d normal = p.vertex_normals.row(v).transpose();
    const Eigen::Vector3d axis = -normal;
    const double angle = std::acos(std::clamp(axis.dot(u), -1.0, 1.0));
    bool admitted = false;
    if (cone == AdmissibleCone::kCircular) {
      out.boundary_distance = std::min(out.boundary_distance, std::abs(angle - alpha));
      admitted = angle <= alpha;
    } else {
      const double margin = polygonMargin(frictionConeEdges(normal, model), axis, u);
      out.boundary_distance = std::min(out.boundary_distance, std::abs(margin));
      admitted = margin >= 0.0;
    }
    if (!admitted) continue;
    ++out.admitting;
    const Wrench w = wrenchOf(u, object.mesh().vertices.row(v).transpose(), p.center_of_mass, p.rho);
    out.intensity = std::min(out.intensity, lp.exitScale(w));
  }
  if (out.admitting == 0) out.intensity = std::numeric_limits<double>::quiet_NaN();
  return out;
}

Eigen::Vector3d randomDirection(std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
}

TEST(Icosphere, CountsOrientationAndValidLevels) {
  for (int level = 0; level <= 4; ++level) {
    const IcosphereDirections s = icosphereDirections(level);
    const auto expected = static_cast<Eigen::Index>(10 * (1 << (2 * level)) + 2);
    ASSERT_EQ(s.directions.rows(), expected);
    ASSERT_EQ(s.triangles.rows(), 2 * (expected - 2));
    EXPECT_EQ(icosphereLevel(static_cast<std::size_t>(expected)), level);
    for (Eigen::Index i = 0; i < s.directions.rows(); ++i) EXPECT_NEAR(s.directions.row(i).norm(), 1.0, 1e-15);
    // Closed and consistently oriented: every directed edge once, its reverse once.
    std::set<std::pair<int, int>> directed;
    double volume = 0.0;
    for (Eigen::Index t = 0; t < s.triangles.rows(); ++t) {
      const Eigen::Vector3d a = s.directions.row(s.triangles(t, 0)).transpose(),
                            b = s.directions.row(s.triangles(t, 1)).transpose(),
                            c = s.directions.row(s.triangles(t, 2)).transpose();
      EXPECT_GT((b - a).cross(c - a).dot(a + b + c), 0.0) << "triangle " << t << " faces inward";
      volume += a.dot(b.cross(c)) / 6.0;
      for (int e = 0; e < 3; ++e) EXPECT_TRUE(directed.insert({s.triangles(t, e), s.triangles(t, (e + 1) % 3)}).second);
    }
    for (const auto& [a, b] : directed) EXPECT_TRUE(directed.count({b, a})) << a << " " << b;
    EXPECT_LT(volume, 4.0 / 3.0 * std::numbers::pi);
    if (level == 4) {
      EXPECT_GT(volume, 0.995 * 4.0 / 3.0 * std::numbers::pi);
    }
  }
  EXPECT_EQ(icosphereLevel(2562), 4);
  try {
    icosphereLevel(2500);
    ADD_FAILURE() << "2500 directions accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("12, 42, 162, 642, 2562, 10242"), std::string::npos) << e.what();
  }
  EXPECT_THROW(icosphereDirections(7), InputError);
}

TEST(DisturbanceOptions, RejectsBadTolerancesAndTheUnitNormalConvention) {
  const GraspedObject sphere(testing::icosphere(1));
  DisturbanceOptions options;
  options.angular_tolerance = 0.0;
  EXPECT_THROW(DisturbanceCones(sphere.mesh(), sphere.properties(), {}, options), InputError);
  options.angular_tolerance = 1e-9;
  options.bucket_resolution = 0;
  EXPECT_THROW(DisturbanceCones(sphere.mesh(), sphere.properties(), {}, options), InputError);
  FrictionModel unit_normal;
  unit_normal.convention = ConeConvention::kUnitNormalComponent;
  EXPECT_THROW(DisturbanceCones(sphere.mesh(), sphere.properties(), unit_normal), InputError);
  EXPECT_THROW(DisturbanceCones(sphere.mesh(), sphere.properties(), {-0.5, 8}), InputError);
}

TEST(DisturbanceCones, EveryVertexAdmitsItsOwnEdgesAndNotTheOppositeDirection) {
  const GraspedObject blob(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  for (AdmissibleCone cone : {AdmissibleCone::kPolyhedral, AdmissibleCone::kCircular}) {
    for (int d : {3, 4, 8}) {
      DisturbanceOptions options;
      options.cone = cone;
      const DisturbanceCones cones(blob.mesh(), blob.properties(), {0.5, d}, options);
      std::vector<int> admitting;
      for (int k = 0; k < cones.vertexCount(); ++k) {
        EXPECT_FALSE(cones.admits(k, -cones.axes().row(k).transpose()));
        EXPECT_TRUE(cones.admits(k, cones.axes().row(k).transpose()));
        for (int j = 0; j < d; ++j) {
          const Eigen::Vector3d f = cones.edges().row(k * d + j).transpose();
          ASSERT_TRUE(cones.admits(k, f)) << "vertex " << k << " edge " << j << " d " << d;
          admitting.clear();
          cones.admittingVertices(f, admitting);  // the buckets must find it too
          EXPECT_TRUE(std::binary_search(admitting.begin(), admitting.end(), k));
        }
      }
      // The buckets return exactly the vertices a scan admits.
      std::mt19937_64 random(7);
      for (int trial = 0; trial < 200; ++trial) {
        const Eigen::Vector3d u = randomDirection(random);
        admitting.clear();
        cones.admittingVertices(u, admitting);
        std::vector<int> scanned;
        for (int k = 0; k < cones.vertexCount(); ++k) {
          if (cones.admits(k, u)) scanned.push_back(k);
        }
        EXPECT_EQ(admitting, scanned);
      }
    }
  }
}

// I(u) = min over admitting vertices of max { t : t w_a(u) in GWS }: every ray exit by a GLPK LP
// (no hull), the admitting vertices decided by an independent point-in-polygon test.
TEST(DisturbanceResistance, IntensityAgreesWithRayShootingLPs) {
  const GraspedObject blob(testing::ellipsoid(2, 0.06, 0.04, 0.03));
  const FrictionModel model{0.5, 8};
  std::mt19937_64 random(11);
  for (AdmissibleCone cone : {AdmissibleCone::kPolyhedral, AdmissibleCone::kCircular}) {
    DisturbanceOptions options;
    options.cone = cone;
    const DisturbanceCones cones(blob.mesh(), blob.properties(), model, options);
    for (int grasp = 0; grasp < 2; ++grasp) {
      const std::vector<Contact> contacts = forceClosureGrasp(blob, model, 4, random);
      const DisturbanceResistance resistance(cones, contacts);
      ASSERT_EQ(resistance.status(), QualityStatus::kOk) << resistance.message();
      int checked = 0, admitted = 0;
      while (checked < 6) {
        const Eigen::Vector3d u = randomDirection(random);
        const LpIntensity lp = intensityByLp(blob, contacts, model, cone, u);
        if (lp.boundary_distance < 1e-6) continue;  // too close to a cone boundary to compare
        ++checked;
        const DirectionResistance r = resistance.resistance(u);
        ASSERT_EQ(r.admitting, lp.admitting) << toString(cone);
        if (lp.admitting == 0) {
          EXPECT_TRUE(std::isnan(r.intensity));
          EXPECT_EQ(r.vertex, -1);
          continue;
        }
        ++admitted;
        EXPECT_LT(relativeDifference(r.intensity, lp.intensity), 1e-9)
            << toString(cone) << " I " << r.intensity << " LP " << lp.intensity;
        // The limiting vertex's own wrench exits at I(u).
        const Wrench w = wrenchOf(u, cones.positions().row(r.vertex).transpose(), blob.properties().center_of_mass,
                                  blob.properties().rho);
        EXPECT_LT(relativeDifference(resistance.rayExit(w), r.intensity), 1e-12);
      }
      EXPECT_GT(admitted, 0);
    }
  }
}

// resistance() visits the admitting vertices in the order of an upper bound of their gauge and
// stops early; a scan of every admitting vertex by rayExit (no bound, no order) must agree.
TEST(DisturbanceResistance, PrunedSearchEqualsTheFullScan) {
  const FrictionModel model{0.5, 8};
  std::mt19937_64 random(31);
  const GraspedObject shapes[] = {GraspedObject(testing::ellipsoid(3, 0.06, 0.04, 0.03)),
                                  GraspedObject(testing::box(0.05, 0.03, 0.02, 3))};
  const IcosphereDirections sphere = icosphereDirections(3);
  for (const GraspedObject& shape : shapes) {
    const MeshProperties& p = shape.properties();
    for (AdmissibleCone cone : {AdmissibleCone::kPolyhedral, AdmissibleCone::kCircular}) {
      DisturbanceOptions options;
      options.cone = cone;
      const DisturbanceCones cones(shape.mesh(), p, model, options);
      for (int grasp = 0; grasp < 2; ++grasp) {
        const DisturbanceResistance resistance(cones, forceClosureGrasp(shape, model, 4, random));
        const std::vector<DirectionResistance> values = resistance.resistances(sphere.directions);
        std::vector<int> admitting;
        for (Eigen::Index i = 0; i < sphere.directions.rows(); ++i) {
          const Eigen::Vector3d u = sphere.directions.row(i).transpose();
          admitting.clear();
          cones.admittingVertices(u, admitting);
          double smallest = std::numeric_limits<double>::infinity();
          for (int k : admitting) {
            smallest = std::min(smallest, resistance.rayExit(wrenchOf(u, cones.positions().row(k).transpose(),
                                                                      p.center_of_mass, p.rho)));
          }
          const DirectionResistance& r = values[static_cast<std::size_t>(i)];
          ASSERT_EQ(r.admitting, static_cast<int>(admitting.size()));
          if (admitting.empty()) continue;
          ASSERT_LT(relativeDifference(r.intensity, smallest), 1e-12) << "direction " << i << " " << toString(cone);
        }
      }
    }
  }
}

/// The index of the direction M u for every direction u (M a coordinate mirror): the icosphere is
/// mapped to itself exactly.
std::vector<int> mirroredIndices(const Points3& directions, const Eigen::Vector3d& mirror) {
  std::map<std::array<double, 3>, int> index;
  for (Eigen::Index i = 0; i < directions.rows(); ++i) {
    index[{directions(i, 0), directions(i, 1), directions(i, 2)}] = static_cast<int>(i);
  }
  std::vector<int> out;
  for (Eigen::Index i = 0; i < directions.rows(); ++i) {
    const Eigen::Vector3d m = directions.row(i).transpose().cwiseProduct(mirror);
    const auto it = index.find({m.x(), m.y(), m.z()});
    out.push_back(it == index.end() ? -1 : it->second);
  }
  return out;
}

/// Largest relative asymmetry |I(M u) - I(u)| over the directions admitted on both sides, and
/// whether admission is symmetric.
struct Asymmetry {
  double largest = 0.0;
  int admission_mismatches = 0;
};

Asymmetry asymmetry(const DisturbanceSurface& surface, const Eigen::Vector3d& mirror) {
  const std::vector<int> image = mirroredIndices(surface.sphere.directions, mirror);
  Asymmetry out;
  for (std::size_t i = 0; i < image.size(); ++i) {
    EXPECT_GE(image[i], 0) << "the icosphere is not mirror symmetric at direction " << i;
    if (image[i] < 0) continue;
    const DirectionResistance& a = surface.values[i];
    const DirectionResistance& b = surface.values[static_cast<std::size_t>(image[i])];
    if (a.admitted() != b.admitted()) {
      ++out.admission_mismatches;
      continue;
    }
    if (a.admitted()) out.largest = std::max(out.largest, relativeDifference(a.intensity, b.intensity));
  }
  return out;
}

/// Six contacts on the box [-a,a] x [-b,b] x [-c,c], in pairs p, -p (outward normals n, -n): the
/// grasp is symmetric under the point reflection x -> -x, which maps the box's triangulation
/// (every square split along the same diagonal) and the icosphere onto themselves. With d even,
/// the cone edges (docs/design.md section 1) of mirrored contacts are the mirrored edges (the
/// tangent basis only depends on the |u_k|), and a reflected force at the reflected point has the same torque.
std::vector<Contact> centrallySymmetricBoxGrasp(double a, double b, double c) {
  const std::vector<Contact> half = {
      {{a, 0.3 * b, 0.2 * c}, {1, 0, 0}}, {{0.4 * a, -b, -0.5 * c}, {0, -1, 0}}, {{0.2 * a, 0.1 * b, c}, {0, 0, 1}}};
  std::vector<Contact> contacts = half;
  for (const Contact& contact : half) contacts.push_back({-contact.position, -contact.normal});
  return contacts;
}

TEST(DisturbanceSurface, SymmetricGraspsGiveSymmetricSurfaces) {
  const double a = 0.05, b = 0.03, c = 0.02;
  const GraspedObject box(testing::box(a, b, c, 4));
  const Eigen::Vector3d point_reflection(-1, -1, -1);
  for (AdmissibleCone cone : {AdmissibleCone::kPolyhedral, AdmissibleCone::kCircular}) {
    DisturbanceOptions options;
    options.cone = cone;
    // mu = 0.3: the 26 vertex normals of a box (faces, edges, corners) leave gaps between cones.
    const DisturbanceCones cones(box.mesh(), box.properties(), {0.3, 8}, options);
    std::vector<Contact> contacts = centrallySymmetricBoxGrasp(a, b, c);
    const DisturbanceResistance symmetric(cones, contacts);
    ASSERT_EQ(symmetric.status(), QualityStatus::kOk) << symmetric.message();
    const DisturbanceSurface surface = disturbanceSurface(symmetric, icosphereDirections(3));
    EXPECT_GT(surface.unadmitted, 0u) << "a box's vertex cones leave gaps";
    EXPECT_FALSE(surface.closed());
    const Asymmetry s = asymmetry(surface, point_reflection);
    EXPECT_EQ(s.admission_mismatches, 0) << toString(cone);
    EXPECT_LT(s.largest, 1e-9) << toString(cone);
    // The check can fail: move one contact and the surface is no longer symmetric.
    contacts[0].position.y() = 0.6 * b;
    const DisturbanceResistance moved(cones, contacts);
    ASSERT_EQ(moved.status(), QualityStatus::kOk) << moved.message();
    EXPECT_GT(asymmetry(disturbanceSurface(moved, icosphereDirections(3)), point_reflection).largest, 1e-3);
  }
  // An ellipsoid (subdivided icosahedron, symmetric under the coordinate mirrors) with a grasp
  // symmetric under y -> -y and z -> -z, hence also under the half-turn about x.
  const GraspedObject blob(testing::ellipsoid(3, 0.06, 0.04, 0.03));
  const MeshProperties& p = blob.properties();
  Eigen::Index first = 0;
  (blob.mesh().vertices.rowwise() - Eigen::RowVector3d(0.03, 0.03, 0.015)).rowwise().squaredNorm().minCoeff(&first);
  const Contact seed{blob.mesh().vertices.row(first).transpose(), p.vertex_normals.row(first).transpose()};
  std::vector<Contact> contacts;
  for (double sy : {1.0, -1.0}) {
    for (double sz : {1.0, -1.0}) {
      const Eigen::Vector3d m(1.0, sy, sz);
      contacts.push_back({seed.position.cwiseProduct(m), seed.normal.cwiseProduct(m)});
    }
  }
  contacts.push_back({{-0.06, 0.0, 0.0}, {-1.0, 0.0, 0.0}});
  const FrictionModel model{0.5, 8};
  const DisturbanceCones cones(blob.mesh(), p, model);
  const DisturbanceResistance resistance(cones, contacts);
  ASSERT_EQ(resistance.status(), QualityStatus::kOk) << resistance.message();
  const DisturbanceSurface surface = disturbanceSurface(resistance, icosphereDirections(3));
  EXPECT_EQ(surface.unadmitted, 0u);
  EXPECT_TRUE(surface.closed());
  for (const Eigen::Vector3d& mirror :
       {Eigen::Vector3d(1, -1, 1), Eigen::Vector3d(1, 1, -1), Eigen::Vector3d(1, -1, -1)}) {
    const Asymmetry s = asymmetry(surface, mirror);
    EXPECT_EQ(s.admission_mismatches, 0);
    EXPECT_LT(s.largest, 1e-9) << mirror.transpose();
  }
  // Not symmetric under x -> -x (the fifth contact has no mirror image): the check sees it.
  EXPECT_GT(asymmetry(surface, Eigen::Vector3d(-1, 1, 1)).largest, 1e-3);
}

/// The statements of the header at the OWS edge directions E, on one grasp. `exhaustive` also
/// evaluates I at every direction of E (small meshes) to check the pruned search.
void expectOwsEdgeStatements(const GraspedObject& object, const std::vector<Contact>& contacts,
                             const FrictionModel& model, AdmissibleCone cone, bool exhaustive,
                             double* min_over_qows = nullptr) {
  DisturbanceOptions options;
  options.cone = cone;
  const DisturbanceCones cones(object.mesh(), object.properties(), model, options);
  const DisturbanceResistance resistance(cones, contacts);
  ASSERT_EQ(resistance.status(), QualityStatus::kOk) << resistance.message();
  const GraspQuality brute = object.evaluate(contacts, ::graspq::testing::withModel(bruteOptions(), model));
  ASSERT_TRUE(brute.force_closure);
  const OwsEdgeCheck check = resistance.owsEdgeCheck();
  ASSERT_EQ(check.directions, static_cast<std::size_t>(cones.vertexCount() * model.cone_edges));
  // (1) own edges: exactly Q_OWS.
  EXPECT_LT(relativeDifference(check.qows, brute.qows), 1e-9) << check.qows << " vs brute " << brute.qows;
  EXPECT_LT(relativeDifference(resistance.qows(), brute.qows), 1e-9);
  // (2) the minimum over E of I is at most Q_OWS.
  EXPECT_LE(check.min_intensity, check.qows * (1.0 + 1e-12));
  // (3) polyhedral: and at least Q_OWS cos(alpha).
  if (cone == AdmissibleCone::kPolyhedral) {
    EXPECT_NEAR(check.lower_bound, brute.qows / std::sqrt(1.0 + model.friction * model.friction), 1e-9 * brute.qows);
    EXPECT_GE(check.min_intensity, check.lower_bound * (1.0 - 1e-9));
  } else {
    EXPECT_TRUE(std::isnan(check.lower_bound));
  }
  // The pair reported attains the minimum: I at that direction, at that vertex.
  const Eigen::Vector3d u = cones.edges().row(check.direction).transpose();
  EXPECT_TRUE(cones.admits(check.vertex, u));
  const Wrench w = wrenchOf(u, cones.positions().row(check.vertex).transpose(), object.properties().center_of_mass,
                            object.properties().rho);
  EXPECT_LT(relativeDifference(resistance.rayExit(w), check.min_intensity), 1e-12);
  if (exhaustive) {
    const std::vector<DirectionResistance> all = resistance.resistances(cones.edges());
    double smallest = std::numeric_limits<double>::infinity();
    for (const DirectionResistance& r : all) {
      ASSERT_TRUE(r.admitted());
      smallest = std::min(smallest, r.intensity);
    }
    EXPECT_LT(relativeDifference(smallest, check.min_intensity), 1e-12) << "pruned search " << check.min_intensity;
  }
  if (min_over_qows != nullptr) *min_over_qows = check.min_intensity / check.qows;
}

TEST(OwsEdgeCheck, StatementsHoldOnGeneratedShapes) {
  std::mt19937_64 random(5);
  const FrictionModel models[] = {{0.5, 8}, {0.3, 4}, {1.0, 6}};
  const GraspedObject shapes[] = {GraspedObject(testing::ellipsoid(2, 0.06, 0.04, 0.03)),
                                  GraspedObject(testing::box(0.05, 0.03, 0.02, 3))};
  int strict = 0;
  for (const GraspedObject& shape : shapes) {
    for (const FrictionModel& model : models) {
      const std::vector<Contact> contacts = forceClosureGrasp(shape, model, 4, random);
      for (AdmissibleCone cone : {AdmissibleCone::kPolyhedral, AdmissibleCone::kCircular}) {
        double ratio = 1.0;
        expectOwsEdgeStatements(shape, contacts, model, cone, true, &ratio);
        if (ratio < 1.0 - 1e-6) ++strict;
      }
    }
  }
  // The inequality (2) is not an equality in general: a unit force strictly inside a neighbour's
  // cone weighs Lambda > 1 OWS points. On these shapes it is strict in most cases.
  EXPECT_GT(strict, 0);
}

// When the vertex cones are pairwise disjoint (icosahedron, neighbouring normals 63.4 degrees
// apart, 2 alpha = 53.1 degrees for mu = 0.5), each edge direction is admitted by its own vertex
// only, and the minimum over E equals Q_OWS.
TEST(OwsEdgeCheck, EqualsQowsWhenTheConesAreDisjoint) {
  const GraspedObject icosahedron(testing::icosphere(0, 0.05));
  const FrictionModel model{0.5, 8};
  const MeshProperties& p = icosahedron.properties();
  for (int a : p.normal_vertices) {
    for (int b : p.normal_vertices) {
      if (a == b) continue;
      const double angle = std::acos(std::clamp(p.vertex_normals.row(a).dot(p.vertex_normals.row(b)), -1.0, 1.0));
      ASSERT_GT(angle, 2.0 * std::atan(model.friction) + 1e-3);
    }
  }
  std::mt19937_64 random(3);
  int grasps = 0;
  for (int attempt = 0; attempt < 400 && grasps < 3; ++attempt) {
    const std::vector<Contact> contacts = testing::randomContacts(icosahedron.mesh(), 5, random);
    if (!icosahedron.evaluate(contacts, ::graspq::testing::withModel(bruteOptions(), model)).force_closure) continue;
    ++grasps;
    for (AdmissibleCone cone : {AdmissibleCone::kPolyhedral, AdmissibleCone::kCircular}) {
      double ratio = 0.0;
      expectOwsEdgeStatements(icosahedron, contacts, model, cone, true, &ratio);
      EXPECT_NEAR(ratio, 1.0, 1e-12) << toString(cone);
    }
  }
  EXPECT_EQ(grasps, 3);
}

TEST(DisturbanceSurface, PolyhedralIntensityIsAtLeastQowsCosAlphaEverywhere) {
  const BlobGrasp grasp(3, 17);
  const auto& [blob, model, contacts, cones, resistance] = grasp;
  ASSERT_EQ(resistance.status(), QualityStatus::kOk);
  const double qows = blob.evaluate(contacts, ::graspq::testing::withModel(bruteOptions(), model)).qows;
  const DisturbanceSurface surface = disturbanceSurface(resistance, icosphereDirections(3));
  const double cos_alpha = 1.0 / std::sqrt(1.25);
  std::vector<int> admitting;
  for (std::size_t i = 0; i < surface.values.size(); ++i) {
    const DirectionResistance& r = surface.values[i];
    if (!r.admitted()) continue;
    const Eigen::Vector3d u = surface.sphere.directions.row(static_cast<Eigen::Index>(i)).transpose();
    admitting.clear();
    cones.admittingVertices(u, admitting);
    double largest_lambda = 0.0;
    for (int k : admitting) largest_lambda = std::max(largest_lambda, cones.axes().row(k).dot(u) / cos_alpha);
    EXPECT_GE(r.intensity, qows / largest_lambda * (1.0 - 1e-9)) << "direction " << i;
  }
  ASSERT_GE(surface.min_direction, 0);
  EXPECT_GE(surface.values[static_cast<std::size_t>(surface.min_direction)].intensity, qows * cos_alpha * (1.0 - 1e-9));
  // Volume: the surface lies between the spheres of radius min I and max I.
  const double lo = surface.values[static_cast<std::size_t>(surface.min_direction)].intensity;
  const double hi = surface.values[static_cast<std::size_t>(surface.max_direction)].intensity;
  EXPECT_TRUE(surface.closed());
  EXPECT_GT(surface.volume, 0.95 * 4.0 / 3.0 * std::numbers::pi * lo * lo * lo);
  EXPECT_LT(surface.volume, 4.0 / 3.0 * std::numbers::pi * hi * hi * hi);
}

TEST(DisturbanceSurface, InvariantUnderUniformScalingOfTheObject) {
  const TriangleMesh mesh = testing::ellipsoid(2, 0.06, 0.04, 0.03);
  const FrictionModel model{0.5, 8};
  std::mt19937_64 random(23);
  const GraspedObject object(mesh);
  std::vector<Contact> contacts = forceClosureGrasp(object, model, 4, random);
  const double scale = 37.0;
  const GraspedObject scaled(testing::transformed(mesh, scale * Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()));
  std::vector<Contact> scaled_contacts = contacts;
  for (Contact& c : scaled_contacts) c.position *= scale;
  const DisturbanceCones cones(object.mesh(), object.properties(), model),
      scaled_cones(scaled.mesh(), scaled.properties(), model);
  const DisturbanceResistance r(cones, contacts), rs(scaled_cones, scaled_contacts);
  ASSERT_TRUE(r.forceClosure() && rs.forceClosure());
  const IcosphereDirections sphere = icosphereDirections(2);
  const std::vector<DirectionResistance> a = r.resistances(sphere.directions), b = rs.resistances(sphere.directions);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].admitting, b[i].admitting);
    if (a[i].admitted()) {
      EXPECT_LT(relativeDifference(a[i].intensity, b[i].intensity), 1e-9);
    }
  }
  EXPECT_LT(relativeDifference(r.qows(), rs.qows()), 1e-9);
}

TEST(DisturbanceResistance, NotForceClosureIsAStatusAndQueriesRefuse) {
  const GraspedObject blob(testing::ellipsoid(1, 0.06, 0.04, 0.03));
  const DisturbanceCones cones(blob.mesh(), blob.properties(), {0.5, 8});
  const std::vector<Contact> pinch = {{{0.06, 0, 0}, {1, 0, 0}}, {{-0.06, 0, 0}, {-1, 0, 0}}};
  const DisturbanceResistance resistance(cones, pinch);
  EXPECT_EQ(resistance.status(), QualityStatus::kNotForceClosure);
  EXPECT_FALSE(resistance.message().empty());
  EXPECT_THROW(resistance.resistance(Eigen::Vector3d::UnitX()), InputError);
  EXPECT_THROW(resistance.qows(), InputError);
  EXPECT_THROW(disturbanceSurface(resistance, icosphereDirections(1)), InputError);
  EXPECT_THROW(DisturbanceResistance(cones, std::vector<Contact>{}), InputError);
}

// The limiting disturbance (Fig. 6): the OWS point attaining Q_OWS lies on the GWS boundary at
// intensity Q_OWS, on the facet reported.
TEST(DisturbanceResistance, LimitingDisturbanceLiesOnItsFacet) {
  const BlobGrasp grasp(2, 29);
  const auto& [blob, model, contacts, cones, resistance] = grasp;
  const LimitingDisturbance limit = resistance.limiting();
  const GraspQuality brute = blob.evaluate(contacts, ::graspq::testing::withModel(bruteOptions(), model));
  EXPECT_LT(relativeDifference(limit.qows, brute.qows), 1e-9);
  const MeshProperties& p = blob.properties();
  EXPECT_EQ(limit.position, blob.mesh().vertices.row(limit.mesh_vertex).transpose());
  EXPECT_EQ(limit.direction,
            frictionConeEdges(p.vertex_normals.row(limit.mesh_vertex).transpose(), model).row(limit.edge).transpose());
  // The scaled limiting wrench is on the facet plane: n . (w with torque / rho) = o.
  const WrenchPoints gws = graspWrenchPoints(contacts, p.center_of_mass, model, p.rho);
  const ConvexHull hull = convexHull6(gws);
  ASSERT_LT(limit.facet, static_cast<int>(hull.facetCount()));
  Wrench scaled = limit.wrench;
  scaled.tail<3>() /= p.rho;
  EXPECT_NEAR(hull.normals.row(limit.facet).dot(scaled.transpose()), limit.facet_offset, 1e-12);
  EXPECT_NEAR(hull.offsets(limit.facet), limit.facet_offset, 1e-15);
  // And every OWS point scaled by Q_OWS is inside the GWS (LP, independent of the hull).
  testing::RayExitLP lp(gws);
  Wrench v = scaled / limit.qows;
  EXPECT_LT(relativeDifference(lp.exitScale(v), limit.qows), 1e-9);
}

// Real meshes: the statements against `brute` on the reference grasps.
TEST(OwsEdgeCheck, StatementsHoldOnRealMeshes) {
  struct Case {
    const char* mesh;
    const char* grasps;
    int count;
  };
  for (const Case& c :
       {Case{"elephant.off", "elephant-fc.grasps.jsonl", 3}, Case{"bunny.off", "bunny-mixed.grasps.jsonl", 3}}) {
    const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / c.mesh).mesh);
    const std::vector<GraspLine> lines = readGraspFile(testing::dataDir() / "reference" / c.grasps);
    int done = 0;
    for (const GraspLine& line : lines) {
      if (done == c.count) break;
      ASSERT_TRUE(line.grasp) << line.error;
      FrictionModel model{line.grasp->friction.value_or(0.5), line.grasp->cone_edges.value_or(8)};
      if (!object.evaluate(line.grasp->contacts, ::graspq::testing::withModel(bruteOptions(), model)).force_closure) continue;
      ++done;
      for (AdmissibleCone cone : {AdmissibleCone::kPolyhedral, AdmissibleCone::kCircular}) {
        SCOPED_TRACE(std::string(c.mesh) + " " + line.id + " " + std::string(toString(cone)));
        expectOwsEdgeStatements(object, line.grasp->contacts, model, cone, false);
      }
    }
    EXPECT_EQ(done, c.count) << c.mesh;
  }
}

}  // namespace
}  // namespace graspq
