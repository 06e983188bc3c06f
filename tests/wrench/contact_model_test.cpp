// Contact models (docs/design.md section 1, "Contact models"): the GWS points of hard, soft and
// frictionless contacts, bad values refused, known cases (a soft antipodal pinch of a cylinder is
// force closure, six frictionless contacts never are), and an exactness sweep of every exact
// method against `brute` on seeded grasps over data/ meshes, with force closure also decided by
// LP (GLPK). GRASPQ_CONTACT_MODEL_GRASPS=5000 runs the sweep at soak size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/grasp/evaluation.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/surface_sampling.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/wrench/wrench_space.h"
#include "support/lp_ray.h"
#include "support/grasp_sweep.h"
#include "support/paths.h"
#include "support/evaluation.h"

namespace graspq {
namespace {

using testing::relativeDifference;

/// A closed cylinder of radius r about the z axis, z in [-h, h], `segments` sides.
TriangleMesh cylinder(double r, double h, int segments) {
  TriangleMesh mesh;
  mesh.vertices.resize(2 * segments + 2, 3);
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    mesh.vertices.row(i) << r * std::cos(a), r * std::sin(a), -h;
    mesh.vertices.row(segments + i) << r * std::cos(a), r * std::sin(a), h;
  }
  mesh.vertices.row(2 * segments) << 0, 0, -h;
  mesh.vertices.row(2 * segments + 1) << 0, 0, h;
  mesh.triangles.resize(4 * segments, 3);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    mesh.triangles.row(4 * i) << i, j, segments + j;
    mesh.triangles.row(4 * i + 1) << i, segments + j, segments + i;
    mesh.triangles.row(4 * i + 2) << 2 * segments, j, i;
    mesh.triangles.row(4 * i + 3) << 2 * segments + 1, segments + i, segments + j;
  }
  return mesh;
}

EvaluationOptions options(Method method, const FrictionModel& model) {
  EvaluationOptions o = defaultEvaluationOptions(method);
  o.friction = model;
  return o;
}

TEST(ContactModel, NamesParseBothWaysAndUnknownNamesAreRefused) {
  for (const auto& row : contactModelNames()) EXPECT_EQ(parseContactModel(row.name), row.value);
  EXPECT_EQ(toString(ContactModel::kSoft), "soft");
  try {
    parseContactModel("sticky");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown contact model 'sticky' (available: hard, soft, frictionless)");
  }
}

TEST(ContactModel, BadValuesAreRefusedClearly) {
  FrictionModel model;
  model.torsional_friction = -0.1;
  EXPECT_THROW(
      {
        try {
          validateFrictionModel(model);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("torsional friction must be finite and >= 0"), std::string::npos) << e.what();
          throw;
        }
      },
      InputError);
  model.torsional_friction = std::nan("");
  EXPECT_THROW(validateFrictionModel(model), InputError);
  model.torsional_friction = 0.0;  // valid: a soft contact with gamma = 0 is a hard one
  EXPECT_NO_THROW(validateFrictionModel(model));
  // mu = 0: refused for hard and soft contacts, valid for frictionless ones.
  model.friction = 0.0;
  EXPECT_THROW(validateFrictionModel(model), InputError);
  model.contact = ContactModel::kFrictionless;
  EXPECT_NO_THROW(validateFrictionModel(model));
  model.friction = -1.0;
  EXPECT_THROW(validateFrictionModel(model), InputError);
  // A frictionless grasp with mu = 0 whose contact asks to be hard: refused, naming the contact.
  model.friction = 0.0;
  std::vector<Contact> contacts = {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0)},
                                   {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(-1, 0, 0), ContactModel::kHard}};
  try {
    graspWrenchPoints(contacts, Eigen::Vector3d::Zero(), model, 1.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact 1: a hard contact needs a friction coefficient > 0"), std::string::npos)
        << e.what();
  }
  contacts[1].model.reset();
  EXPECT_EQ(graspWrenchPoints(contacts, Eigen::Vector3d::Zero(), model, 1.0).rows(), 2);
}

TEST(ContactModel, GraspFileKeysPerGraspAndPerContact) {
  const std::vector<GraspLine> lines = readGraspText(
      R"({"id": "a", "contact_model": "soft", "torsional_friction": 0.02, "contacts": [{"position": [1, 0, 0], "normal": [1, 0, 0], "contact_model": "frictionless"}, {"position": [-1, 0, 0], "normal": [-1, 0, 0]}]}
{"id": "b", "contact_model": "frictionless", "friction": 0, "contacts": [{"position": [1, 0, 0], "normal": [1, 0, 0]}]}
{"id": "c", "contact_model": "sticky", "contacts": [{"position": [1, 0, 0], "normal": [1, 0, 0]}]}
{"id": "d", "contacts": [{"position": [1, 0, 0], "normal": [1, 0, 0], "contact_model": 3}]}
{"id": "e", "torsional_friction": -1, "contacts": [{"position": [1, 0, 0], "normal": [1, 0, 0]}]}
{"id": "f", "friction": 0, "contacts": [{"position": [1, 0, 0], "normal": [1, 0, 0]}]})",
      "g.jsonl");
  ASSERT_EQ(lines.size(), 6u);
  ASSERT_TRUE(lines[0].grasp) << lines[0].error;
  EXPECT_EQ(lines[0].grasp->contact_model, ContactModel::kSoft);
  EXPECT_EQ(lines[0].grasp->torsional_friction, 0.02);
  EXPECT_EQ(lines[0].grasp->contacts[0].model, ContactModel::kFrictionless);
  EXPECT_FALSE(lines[0].grasp->contacts[1].model.has_value());
  const EvaluationOptions resolved = resolveGraspOptions(*lines[0].grasp, EvaluationOptions{});
  EXPECT_EQ(resolved.friction.contact, ContactModel::kSoft);
  EXPECT_EQ(resolved.friction.torsional_friction, 0.02);
  ASSERT_TRUE(lines[1].grasp) << lines[1].error;
  EXPECT_EQ(*lines[1].grasp->friction, 0.0);
  EXPECT_NE(lines[2].error.find("unknown contact model 'sticky' (available: hard, soft, frictionless)"), std::string::npos)
      << lines[2].error;
  EXPECT_NE(lines[3].error.find("contact 0: \"contact_model\" must be a string"), std::string::npos) << lines[3].error;
  EXPECT_NE(lines[4].error.find("\"torsional_friction\" must be in [0, 1e9], got -1"), std::string::npos) << lines[4].error;
  EXPECT_NE(lines[5].error.find("\"friction\" must be in (0, 1e6], got 0"), std::string::npos) << lines[5].error;
  // The keys survive a round trip through the input format.
  const GraspSpec again = parseGrasp(graspToJson(*lines[0].grasp), "again", "x");
  EXPECT_EQ(again.contact_model, ContactModel::kSoft);
  EXPECT_EQ(again.contacts[0].model, ContactModel::kFrictionless);
  EXPECT_EQ(again.torsional_friction, 0.02);
}

TEST(ContactModel, WrenchPointsOfEachModel) {
  const Eigen::Vector3d center(0.1, -0.2, 0.3);
  const double scale = 2.5;
  FrictionModel model{0.4, 6};
  model.torsional_friction = 0.3;
  for (ConeConvention convention : {ConeConvention::kUnitEdges, ConeConvention::kUnitNormalComponent}) {
    model.convention = convention;
    const Contact hard{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.3, -0.4, 0.5)};
    Contact soft = hard, frictionless = hard;
    soft.model = ContactModel::kSoft;
    frictionless.model = ContactModel::kFrictionless;
    const std::vector<Contact> contacts = {hard, soft, frictionless};
    const WrenchPoints points = graspWrenchPoints(contacts, center, model, scale);
    ASSERT_EQ(points.rows(), 6 + 12 + 1);
    const Eigen::Vector3d n = hard.normal.normalized(), u = -n;
    const Points3 edges = frictionConeEdges(n, model);
    for (int j = 0; j < 6; ++j) {
      const Wrench w = wrenchOf(edges.row(j).transpose(), hard.position, center, scale);
      EXPECT_EQ(points.row(j), w.transpose()) << "hard rows are today's edge wrenches, bit for bit";
      const double fn = edges.row(j).dot(u);
      for (int sign : {0, 1}) {
        const Wrench s = points.row(6 + 2 * j + sign).transpose();
        EXPECT_EQ(s.head<3>(), w.head<3>());
        const Eigen::Vector3d torsion = (s.tail<3>() - w.tail<3>()) * scale;  // unscaled
        EXPECT_LT((torsion - (sign == 0 ? 1.0 : -1.0) * *model.torsional_friction * fn * u).norm(), 1e-14);
      }
    }
    const Wrench f = wrenchOf(u, hard.position, center, scale);
    EXPECT_LT((points.row(18).transpose() - f).norm(), 1e-15) << "the unit normal force";
  }
}

TEST(ContactModel, SoftAntipodalPinchOfACylinderIsForceClosure) {
  const GraspedObject object(cylinder(1.0, 2.0, 64));
  // Two fingers on opposite sides of the cylinder, through its axis (at vertices of the mesh).
  const std::vector<Contact> pinch = {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0)},
                                      {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(-1, 0, 0)}};
  FrictionModel model{0.5, 8};
  for (Method method : {Method::kBrute, Method::kSupport, Method::kPqh, Method::kPaper}) {
    SCOPED_TRACE(toString(method));
    model.contact = ContactModel::kHard;
    const GraspQuality hard = object.evaluate(pinch, options(method, model));
    EXPECT_FALSE(hard.force_closure) << "two hard contacts span 5 dimensions";
    model.contact = ContactModel::kSoft;
    model.torsional_friction = 0.05;
    const GraspQuality soft = object.evaluate(pinch, options(method, model));
    EXPECT_TRUE(soft.force_closure) << soft.message;
    EXPECT_EQ(soft.status, QualityStatus::kOk);
    if (method != Method::kPaper) {
      EXPECT_GT(soft.q1, 0.0);
    }
    if (method != Method::kPqh) {
      EXPECT_GT(soft.qows, 0.0);
    }
  }
  // Q1 of the pinch is limited by torsion: it grows with gamma while gamma is small.
  model.contact = ContactModel::kSoft;
  double previous = 0.0;
  for (double gamma : {0.001, 0.01, 0.05}) {
    model.torsional_friction = gamma;
    const GraspQuality q = object.evaluate(pinch, options(Method::kBrute, model));
    ASSERT_TRUE(q.force_closure);
    EXPECT_GT(q.q1, previous);
    previous = q.q1;
  }
  // gamma = 0: the torsion points coincide with the hard ones; no force closure.
  model.torsional_friction = 0.0;
  EXPECT_FALSE(object.evaluate(pinch, options(Method::kSupport, model)).force_closure);
  // The same with the grasp's model set per contact.
  model.contact = ContactModel::kHard;
  model.torsional_friction = 0.05;
  std::vector<Contact> per_contact = pinch;
  for (Contact& c : per_contact) c.model = ContactModel::kSoft;
  EXPECT_TRUE(object.evaluate(per_contact, options(Method::kSupport, model)).force_closure);
  per_contact[1].model = ContactModel::kHard;  // one soft finger is not enough: no moment about the axis from the other
  EXPECT_TRUE(object.evaluate(per_contact, options(Method::kSupport, model)).force_closure ==
              object.evaluate(per_contact, options(Method::kBrute, model)).force_closure);
}

// Not given, gamma is 1% of the object's rho: soft qualities then do not depend on the mesh's
// unit, as hard ones do not (torques divided by rho). A given gamma is a length in that unit.
TEST(ContactModel, TheDefaultTorsionalFrictionIsOnePercentOfRhoInAnyUnit) {
  const TriangleMesh metres = loadMesh(testing::dataDir() / "meshes" / "closed-cylinder.off").mesh;
  TriangleMesh millimetres = metres;
  millimetres.vertices *= 1000.0;
  const GraspedObject m(metres), mm(millimetres);
  ASSERT_LT(relativeDifference(mm.properties().rho, 1000.0 * m.properties().rho), 1e-14);
  // A soft pinch through the axis and a soft tripod, on the surface (radius 0.03, z in [-0.05, 0.05]).
  const double third = 2.0 * std::numbers::pi / 3.0;
  std::vector<std::vector<Contact>> grasps = {
      {{Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(1, 0, 0)}, {Eigen::Vector3d(-0.03, 0, 0), Eigen::Vector3d(-1, 0, 0)}}};
  grasps.emplace_back();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d n(std::cos(k * third), std::sin(k * third), 0.0);
    grasps.back().push_back({0.03 * n + Eigen::Vector3d(0, 0, 0.01 * k), n});
  }
  FrictionModel model{0.5, 8};
  model.contact = ContactModel::kSoft;
  ASSERT_FALSE(model.torsional_friction.has_value()) << "not set unless given";
  for (Method method : {Method::kBrute, Method::kSupport, Method::kPqh}) {
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      SCOPED_TRACE(std::string(toString(method)) + ", grasp " + std::to_string(g));
      std::vector<Contact> scaled = grasps[g];
      for (Contact& c : scaled) c.position *= 1000.0;
      const GraspQuality in_m = m.evaluate(grasps[g], options(method, model));
      const GraspQuality in_mm = mm.evaluate(scaled, options(method, model));
      ASSERT_TRUE(in_m.force_closure) << in_m.message;
      ASSERT_TRUE(in_mm.force_closure) << in_mm.message;
      EXPECT_LT(relativeDifference(in_m.q1, in_mm.q1), 1e-9);
      if (method != Method::kPqh) {
        EXPECT_LT(relativeDifference(in_m.qows, in_mm.qows), 1e-9);
      }
      // The default is exactly the explicit 0.01 rho, to the bit.
      FrictionModel given = model;
      given.torsional_friction = 0.01 * m.properties().rho;
      const GraspQuality explicit_gamma = m.evaluate(grasps[g], options(method, given));
      EXPECT_EQ(explicit_gamma.q1, in_m.q1);
      EXPECT_EQ(explicit_gamma.qows, in_m.qows);
      // A given gamma is a length: the same number in millimetres is a thousand times less torsion.
      given.torsional_friction = 0.005;
      const GraspQuality given_m = m.evaluate(grasps[g], options(method, given));
      const GraspQuality given_mm = mm.evaluate(scaled, options(method, given));
      EXPECT_GT(relativeDifference(given_m.q1, given_mm.q1), 1e-3);
    }
  }
  // What evaluateGrasp() says it used, as its record writes it.
  GraspSpec spec;
  spec.id = "pinch";
  spec.contacts = grasps[0];
  EvaluationOptions defaults = options(Method::kSupport, model);
  const GraspEvaluation e = evaluateGrasp(m, spec, defaults);
  ASSERT_TRUE(e.model.torsional_friction.has_value());
  EXPECT_EQ(*e.model.torsional_friction, FrictionModel::kDefaultTorsionalFrictionOfRho * m.properties().rho);
  EXPECT_EQ(evaluationRecord(e, defaults.metrics)["torsional_friction"].get<double>(), *e.model.torsional_friction);
  // graspWrenchPoints has no object: a soft contact needs gamma set.
  try {
    graspWrenchPoints(grasps[0], m.properties().center_of_mass, model, m.properties().rho);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("contact 0 is soft and the torsional friction is not set"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(graspWrenchPoints(grasps[0], m.properties().center_of_mass, withTorsionalFriction(model, m.properties().rho),
                              m.properties().rho)
                .rows(),
            32);
}

TEST(ContactModel, FrictionlessKnownCases) {
  const GraspedObject object(cylinder(1.0, 2.0, 64));
  FrictionModel model{0.0, 8};
  model.contact = ContactModel::kFrictionless;
  // Six contacts make six wrenches: the origin cannot be strictly inside the hull of 6 points
  // in R^6. Never force closure, whatever the contacts.
  std::mt19937_64 random(7);
  const SurfaceSampler sampler(object.mesh(), object.properties());
  for (int g = 0; g < 50; ++g) {
    std::vector<Contact> contacts;
    for (int i = 0; i < 6; ++i) {
      const SurfacePoint p = sampler.sample(random);
      contacts.push_back({p.position, p.normal});
    }
    EXPECT_FALSE(object.evaluate(contacts, options(Method::kBrute, model)).force_closure);
    EXPECT_FALSE(object.evaluate(contacts, options(Method::kSupport, model)).force_closure);
  }
  // A box held frictionlessly by 12 contacts, two per face, offset in a pinwheel (each pair
  // makes a moment about the face's axis, opposite faces opposite): force closure, by brute, by
  // support and by LP, with the same Q1.
  std::vector<Contact> pinwheel;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (int side : {-1, 1}) {
      for (int k : {-1, 1}) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
        p[axis] = side;
        n[axis] = side;
        p[a] = 0.5 * k;
        p[b] = 0.5 * k * side;
        pinwheel.push_back({p, n});
      }
    }
  }
  TriangleMesh cube;  // the unit cube [-1, 1]^3 as 12 triangles
  cube.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) cube.vertices.row(i) << (i & 1 ? 1 : -1), (i & 2 ? 1 : -1), (i & 4 ? 1 : -1);
  cube.triangles.resize(12, 3);
  cube.triangles << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5,
      3, 7, 5;
  const GraspedObject box(cube);
  const GraspQuality brute = box.evaluate(pinwheel, options(Method::kBrute, model));
  const GraspQuality support = box.evaluate(pinwheel, options(Method::kSupport, model));
  ASSERT_TRUE(brute.force_closure) << brute.message;
  ASSERT_TRUE(support.force_closure) << support.message;
  EXPECT_LE(relativeDifference(support.q1, brute.q1), 1e-12);
  EXPECT_LE(relativeDifference(support.qows, brute.qows), 1e-12);
  const WrenchPoints gws = graspWrenchPoints(pinwheel, box.properties().center_of_mass, model, box.properties().rho);
  EXPECT_EQ(gws.rows(), 12);
  EXPECT_TRUE(testing::originStrictlyInsideLP(gws, 1e-9));
  // Without the offsets (every contact at a face centre) nothing resists a moment.
  for (Contact& c : pinwheel) c.position = c.normal;
  EXPECT_FALSE(box.evaluate(pinwheel, options(Method::kBrute, model)).force_closure);
  EXPECT_FALSE(box.evaluate(pinwheel, options(Method::kSupport, model)).force_closure);
}

// ---- the exactness sweep -------------------------------------------------------------------

/// The brute reference from joggled input. qhull builds the 6-D hull with merged facets ("Qt" and
/// its defaults "Qx C-0"); the 2 d points of a soft contact come in pairs w +- gamma f_n [0; u],
/// coplanar with the cone's other points in many ways, and merging them can fail (a wide merge or
/// a duplicated ridge, about 1 grasp in 5,000). Option QJ moves every input coordinate at random
/// by at most about 1e-11 of the largest (qhull's default joggle, repeated larger if needed) so
/// that no facet needs merging: the hull is of points within that distance of the true ones, so Q1
/// and Q_OWS move by about 1e-11 relative, far inside the sweep's 1e-9 tolerance.
GraspQuality bruteOnJoggledInput(const GraspedObject& object, const std::vector<Contact>& contacts,
                                 const FrictionModel& model) {
  EvaluationOptions o = options(Method::kBrute, model);
  o.brute.hull.qhull_options = "QJ";
  return object.evaluate(contacts, o);
}

TEST(ContactModelSweep, EveryExactMethodAgreesWithBruteAndTheLp) {
  const std::size_t total = testing::sweepSize("GRASPQ_CONTACT_MODEL_GRASPS", 500);
  const std::vector<std::string> names = {"joint.off", "oblong.off", "anchor.off", "spool.off", "rotor.off", "elephant.off"};
  std::mt19937_64 random(20261216);
  const int edges[] = {4, 6, 8};
  const double frictions[] = {0.2, 0.5, 1.0};
  const double gammas[] = {0.002, 0.02, 0.2};  // times rho
  std::size_t grasps = 0, force_closure = 0, lp_checked = 0, lp_failed = 0, qhull_failures = 0;
  double worst_q1 = 0.0, worst_qows = 0.0;
  std::size_t by_model[4] = {0, 0, 0, 0}, fc_by_model[4] = {0, 0, 0, 0};
  for (std::size_t m = 0; m < names.size(); ++m) {
    const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / names[m]).mesh);
    const SurfaceSampler sampler(object.mesh(), object.properties());
    const double rho = object.properties().rho;
    const std::size_t share = total / names.size() + (m < total % names.size() ? 1 : 0);
    for (std::size_t g = 0; g < share; ++g) {
      // kind 0 soft, 1 frictionless, 2 mixed (each contact its own model), 3 soft with 2 contacts
      const int kind = static_cast<int>(random() % 4);
      FrictionModel model{frictions[random() % 3], edges[random() % 3]};
      model.torsional_friction = gammas[random() % 3] * rho;
      int n = 0;
      switch (kind) {
        case 0: model.contact = ContactModel::kSoft; n = 2 + static_cast<int>(random() % 3); break;
        case 1: model.contact = ContactModel::kFrictionless; n = 7 + static_cast<int>(random() % 6); break;
        case 2: n = 2 + static_cast<int>(random() % 4); break;
        default: model.contact = ContactModel::kSoft; n = 2; break;
      }
      if (kind == 1 && random() % 2) model.friction = 0.0;
      std::vector<Contact> contacts;
      for (int i = 0; i < n; ++i) {
        const SurfacePoint p = sampler.sample(random);
        contacts.push_back({p.position, p.normal});
        if (kind == 2) contacts.back().model = static_cast<ContactModel>(random() % 3);
      }
      if (kind == 3) {  // a pinch: the second finger where the inward normal ray leaves the object
        const std::vector<RayHit> hits =
            object.surfaceLocator().rayHits(contacts[0].position, -contacts[0].normal, 1e-9 * rho);
        if (!hits.empty()) contacts[1] = {hits.back().point.position, hits.back().point.normal};
      }
      ++grasps;
      ++by_model[kind];
      GraspQuality reference = object.evaluate(contacts, options(Method::kBrute, model));
      if (reference.status == QualityStatus::kNumericalFailure) {
        // qhull's merged 6-D hull (Qt with its defaults Qx C-0) gave up (see bruteOnJoggledInput):
        // the reference is the hull of the joggled points instead, never a skipped grasp.
        ++qhull_failures;
        std::printf("qhull failed on %s grasp %zu (kind %d, n=%d, d=%d, mu=%g, gamma=%g): %s; joggled input (QJ) "
                    "used\n",
                    names[m].c_str(), g, kind, n, model.cone_edges, model.friction, model.torsional_friction.value_or(-1.0),
                    reference.message.c_str());
        reference = bruteOnJoggledInput(object, contacts, model);
        ASSERT_NE(reference.status, QualityStatus::kNumericalFailure) << "QJ failed too: " << reference.message;
      }
      SCOPED_TRACE(names[m] + " grasp " + std::to_string(g) + " kind " + std::to_string(kind) + " n=" +
                   std::to_string(n) + " d=" + std::to_string(model.cone_edges) + " mu=" + std::to_string(model.friction));
      if (reference.force_closure) {
        ++force_closure;
        ++fc_by_model[kind];
      }
      for (Method method : {Method::kSupport, Method::kPqh, Method::kPaper}) {
        const GraspQuality q = object.evaluate(contacts, options(method, model));
        ASSERT_EQ(q.force_closure, reference.force_closure) << toString(method) << ": " << q.message;
        if (!q.force_closure) continue;
        ASSERT_EQ(q.status, QualityStatus::kOk) << q.message;
        if (method != Method::kPaper) {
          const double e = relativeDifference(q.q1, reference.q1);
          worst_q1 = std::max(worst_q1, e);
          EXPECT_LE(e, 1e-9) << toString(method) << " q1 " << q.q1 << " vs " << reference.q1;
        }
        if (method != Method::kPqh) {
          const double e = relativeDifference(q.qows, reference.qows);
          worst_qows = std::max(worst_qows, e);
          EXPECT_LE(e, 1e-9) << toString(method) << " qows " << q.qows << " vs " << reference.qows;
        }
      }
      // Force closure by LP (no hull), away from the boundary band where the two tolerances differ.
      if (g % 5 == 0) {
        const WrenchPoints gws = graspWrenchPoints(contacts, object.properties().center_of_mass, model, rho);
        // Each of the 12 axis rays by its own LP (no warm start: the soft points come in pairs
        // 2 gamma f_n apart, which GLPK's warm-started simplex handles badly).
        double margin = std::numeric_limits<double>::infinity();
        bool solved = true;
        for (int k = 0; k < 12 && solved; ++k) {
          try {
            margin = std::min(margin, testing::rayExitScaleLP(gws, (k % 2 ? -1.0 : 1.0) * Wrench::Unit(k / 2),
                                                              {.time_limit_ms = 2000}));
          } catch (const std::runtime_error&) {
            solved = false;
          }
        }
        if (!solved) ++lp_failed;
        if (solved && std::abs(margin) > 1e-8 && (!reference.force_closure || reference.q1 > 1e-8)) {
          ++lp_checked;
          EXPECT_EQ(margin > 0.0, reference.force_closure) << "LP margin " << margin << ", q1 " << reference.q1;
        }
      }
    }
  }
  std::printf("contact-model sweep: %zu grasps (soft %zu, frictionless %zu, mixed %zu, soft pairs %zu), force closure "
              "%zu (%zu/%zu/%zu/%zu), LP-checked %zu (GLPK failed on %zu), qhull's merged hull failed on %zu (reference from joggled input); worst relative q1 %.3g, qows %.3g\n",
              grasps, by_model[0], by_model[1], by_model[2], by_model[3], force_closure, fc_by_model[0], fc_by_model[1],
              fc_by_model[2], fc_by_model[3], lp_checked, lp_failed, qhull_failures, worst_q1, worst_qows);
  EXPECT_LE(qhull_failures * 100, grasps) << "qhull's merged hull must answer almost every grasp";
  EXPECT_GT(lp_checked, 10 * lp_failed) << "the LP cross-check must cover most grasps";
  EXPECT_GT(fc_by_model[0], grasps / 40) << "the sweep must reach soft force-closure grasps";
  EXPECT_GT(fc_by_model[1], 0u) << "and frictionless ones";
  EXPECT_GT(fc_by_model[3], 0u) << "and two-finger soft ones";
}

TEST(ContactModel, WeightWrenchAndBoundingBoxDiagonalAreComputedOnce) {
  // The weight m g acts at the centre of mass: no torque about it (eval --gravity --mass, Python gravity=).
  const Wrench w = weightWrench(Eigen::Vector3d(0, 0, -9.81), 0.2);
  EXPECT_EQ(w, (Wrench() << 0, 0, 0.2 * -9.81, 0, 0, 0).finished());
  for (double mass : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    EXPECT_THROW(
        {
          try {
            weightWrench(Eigen::Vector3d(0, 0, -9.81), mass);
          } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("the mass must be finite and > 0"), std::string::npos) << e.what();
            throw;
          }
        },
        InputError);
  }
  EXPECT_THROW(weightWrench(Eigen::Vector3d::Zero(), 1.0), InputError);
  EXPECT_THROW(weightWrench(Eigen::Vector3d(0, std::nan(""), 1), 1.0), InputError);
  // The diagonal of the bounding box, once per object: the contact check's default tolerance.
  const GraspedObject object(cylinder(1.0, 2.0, 64));
  EXPECT_DOUBLE_EQ(object.boundingBoxDiagonal(), std::sqrt(4.0 + 4.0 + 16.0));
  EXPECT_DOUBLE_EQ(defaultDistanceTolerance(object), 0.01 * std::sqrt(24.0));
}

TEST(ContactModel, ObjectWrenchSpaceDoesNotDependOnTheContactModel) {
  const GraspedObject object(cylinder(1.0, 2.0, 16));
  FrictionModel hard{0.5, 8};
  FrictionModel soft = hard;
  soft.contact = ContactModel::kSoft;
  EXPECT_EQ(&object.objectWrenchSpace(hard, 1.0), &object.objectWrenchSpace(soft, 1.0)) << "one cached OWS";
}

}  // namespace
}  // namespace graspq
