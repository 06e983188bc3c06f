// The metrics of the peers (docs/design.md section 1, "Grasp matrix" and "Resistance"): msv and
// isotropy of the grasp matrix against Eigen's JacobiSVD of an explicit G built here, and
// resistance to a wrench against an LP (GLPK) that builds no hull, by support and brute, on
// seeded grasps over data/ meshes and every contact model. GRASPQ_PEER_METRIC_GRASPS=5000 runs
// the sweep at soak size.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/surface_sampling.h"
#include "graspq/metrics/grasp_matrix.h"
#include "graspq/metrics/gws_volume.h"
#include "support/lp_ray.h"
#include "support/grasp_sweep.h"
#include "support/paths.h"
#include "support/evaluation.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>  // last: its macros
}

namespace graspq {
namespace {

using testing::relativeDifference;

/// G built column by column from its definition, independently of graspWrenchPoints.
Eigen::MatrixXd explicitGraspMatrix(const std::vector<Contact>& contacts, const Eigen::Vector3d& c,
                                    const FrictionModel& model, double s) {
  std::vector<Eigen::Matrix<double, 6, 1>> columns;
  for (const Contact& contact : contacts) {
    const Eigen::Vector3d n = contact.normal.normalized(), u = -n;
    const Eigen::Vector3d r = contact.position - c;
    const ContactModel m = contact.model.value_or(model.contact);
    if (m == ContactModel::kFrictionless) {
      Eigen::Matrix<double, 6, 1> w;
      w << u, r.cross(u) / s;
      columns.push_back(w);
      continue;
    }
    const Points3 edges = frictionConeEdges(n, model);
    for (Eigen::Index j = 0; j < edges.rows(); ++j) {
      const Eigen::Vector3d f = edges.row(j).transpose();
      for (double sign : m == ContactModel::kSoft ? std::vector<double>{1.0, -1.0} : std::vector<double>{0.0}) {
        Eigen::Matrix<double, 6, 1> w;
        w << f, (r.cross(f) + sign * *model.torsional_friction * f.dot(u) * u) / s;
        columns.push_back(w);
      }
    }
  }
  Eigen::MatrixXd g(6, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k) g.col(static_cast<Eigen::Index>(k)) = columns[k];
  return g;
}

EvaluationOptions options(Method method, const FrictionModel& model, const MetricSelection& metrics) {
  EvaluationOptions o;
  o.method = method;
  o.friction = model;
  o.metrics = metrics;
  return o;
}

TEST(GraspMatrix, KnownSingularValues) {
  // Columns +-e_k, with -3 e_6 for the last: G G^T = diag(2, 2, 2, 2, 2, 10).
  WrenchPoints points(12, 6);
  for (int k = 0; k < 6; ++k) {
    points.row(2 * k) = Wrench::Unit(k).transpose();
    points.row(2 * k + 1) = -Wrench::Unit(k).transpose() * (k == 5 ? 3.0 : 1.0);
  }
  const GraspMatrixSingularValues s = graspMatrixSingularValues(points);
  EXPECT_NEAR(s.smallest, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(s.largest, std::sqrt(10.0), 1e-14);
  EXPECT_EQ(graspMatrixSingularValues(points.topRows(5)).smallest, 0.0) << "fewer than 6 columns";
}

TEST(PeerMetrics, BadRequestsAreRefused) {
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "joint.off").mesh);
  const std::vector<Contact> contacts = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  EvaluationOptions o = options(Method::kSupport, {}, MetricSelection::only(Metric::kResistance));
  try {
    object.evaluate(contacts, o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "metric resistance needs a wrench to resist");
  }
  o.resistance_wrench = Wrench::Zero();
  EXPECT_THROW(object.evaluate(contacts, o), InputError);
  o.resistance_wrench = Wrench::Constant(std::nan(""));
  EXPECT_THROW(object.evaluate(contacts, o), InputError);
  o.resistance_wrench = Wrench::Unit(2);
  o.method = Method::kPqh;
  EXPECT_THROW(object.evaluate(contacts, o), InputError) << "pqh does not compute resistance";
  EXPECT_EQ(parseMetric("msv"), Metric::kMsv);
  EXPECT_EQ(parseMetric("resistance"), Metric::kResistance);
  EXPECT_THROW(parseMetric("volumes"), InputError);
}

TEST(PeerMetricsSweep, MsvIsotropyAndResistanceAgainstSvdAndLp) {
  const std::size_t total = testing::sweepSize("GRASPQ_PEER_METRIC_GRASPS", 500);
  const std::vector<std::string> names = {"joint.off", "oblong.off", "anchor.off", "spool.off", "rotor.off", "elephant.off"};
  std::mt19937_64 random(4242);
  const int edges[] = {4, 6, 8};
  const double frictions[] = {0.2, 0.5, 1.0};
  MetricSelection metrics = MetricSelection::none();
  metrics.q1 = metrics.msv = metrics.isotropy = metrics.resistance = true;
  std::size_t grasps = 0, resisted = 0, qhull_failures = 0;
  double worst_msv = 0.0, worst_isotropy = 0.0, worst_resistance_support = 0.0, worst_resistance_lp = 0.0;
  for (std::size_t m = 0; m < names.size(); ++m) {
    const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / names[m]).mesh);
    const SurfaceSampler sampler(object.mesh(), object.properties());
    const double rho = object.properties().rho;
    const std::size_t share = total / names.size() + (m < total % names.size() ? 1 : 0);
    for (std::size_t g = 0; g < share; ++g) {
      FrictionModel model{frictions[random() % 3], edges[random() % 3]};
      model.contact = static_cast<ContactModel>(random() % 3);
      model.torsional_friction = 0.02 * rho;
      if (random() % 2) model.convention = ConeConvention::kUnitNormalComponent;
      const int n = model.contact == ContactModel::kFrictionless ? 7 + static_cast<int>(random() % 5)
                                                                 : 3 + static_cast<int>(random() % 3);
      std::vector<Contact> contacts;
      for (int i = 0; i < n; ++i) {
        const SurfacePoint p = sampler.sample(random);
        contacts.push_back({p.position, p.normal});
      }
      EvaluationOptions o = options(Method::kBrute, model, metrics);
      Wrench w;
      std::normal_distribution<double> normal;
      for (int k = 0; k < 6; ++k) w(k) = normal(random);
      w.tail<3>() *= rho;  // a torque of the size a unit force makes
      o.resistance_wrench = w;
      const GraspQuality brute = object.evaluate(contacts, o);
      o.method = Method::kSupport;
      const GraspQuality support = object.evaluate(contacts, o);
      ++grasps;
      SCOPED_TRACE(names[m] + " grasp " + std::to_string(g) + " model " + std::string(toString(model.contact)));
      // msv and isotropy: JacobiSVD of G written out, for every grasp (force closure or not).
      const Eigen::MatrixXd gm = explicitGraspMatrix(contacts, object.properties().center_of_mass, model, rho);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(gm);
      const Eigen::VectorXd sv = svd.singularValues();
      const double msv = gm.cols() >= 6 ? sv(5) : 0.0;
      for (const GraspQuality* q : {&brute, &support}) {
        // Absolute in sigma_1: a rank-deficient G has sigma_6 at rounding level.
        const double e = std::abs(q->msv - msv) / sv(0);
        worst_msv = std::max(worst_msv, e);
        EXPECT_LE(e, 1e-13) << q->msv << " vs " << msv;
        const double ei = std::abs(q->isotropy - msv / sv(0));
        worst_isotropy = std::max(worst_isotropy, ei);
        EXPECT_LE(ei, 1e-13);
      }
      if (brute.status == QualityStatus::kNumericalFailure) {
        // qhull gave up on this GWS (a "dupridge" topology error: soft points come in pairs
        // 2 gamma f_n apart); the support method's value is then checked by the LP alone.
        ++qhull_failures;
        ASSERT_EQ(support.status, QualityStatus::kOk) << support.message;
      } else {
        ASSERT_EQ(brute.force_closure, support.force_closure) << support.message << " / " << brute.message;
      }
      if (!support.force_closure) {
        EXPECT_EQ(brute.resistance, 0.0);
        EXPECT_EQ(support.resistance, 0.0);
        continue;
      }
      ++resisted;
      if (brute.status == QualityStatus::kOk) {
        const double es = relativeDifference(support.resistance, brute.resistance);
        worst_resistance_support = std::max(worst_resistance_support, es);
        EXPECT_LE(es, 1e-9) << support.resistance << " vs " << brute.resistance;
      }
      // The LP: the ray exit scale of -w (torques scaled) in conv(GWS points).
      Wrench v = -w;
      v.tail<3>() /= rho;
      const double lp = testing::rayExitScaleLP(gm.transpose(), v);
      const double el = relativeDifference(support.resistance, lp);
      worst_resistance_lp = std::max(worst_resistance_lp, el);
      EXPECT_LE(el, 1e-9) << support.resistance << " vs LP " << lp;
      // Resistance and Q1: the ball of radius Q1 is inside, so t |w_scaled| >= Q1.
      EXPECT_GE(support.resistance * v.norm(), support.q1 * (1.0 - 1e-12));
    }
  }
  std::printf("peer-metric sweep: %zu grasps, %zu force closure, %zu qhull failures; worst msv %.3g (of sigma_1), isotropy %.3g, "
              "resistance support/brute %.3g, support/LP %.3g\n",
              grasps, resisted, qhull_failures, worst_msv, worst_isotropy, worst_resistance_support, worst_resistance_lp);
  EXPECT_GT(resisted, grasps / 20);
}

TEST(PeerMetrics, ResistanceOfAKnownGraspIsItsQtwsWithOneWrench) {
  const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / "oblong.off").mesh);
  const SurfaceSampler sampler(object.mesh(), object.properties());
  std::mt19937_64 random(3);
  for (int g = 0; g < 40; ++g) {
    std::vector<Contact> contacts;
    for (int i = 0; i < 4; ++i) {
      const SurfacePoint p = sampler.sample(random);
      contacts.push_back({p.position, p.normal});
    }
    MetricSelection metrics = MetricSelection::none();
    metrics.resistance = metrics.qtws = true;
    EvaluationOptions o = options(Method::kSupport, {}, metrics);
    const Wrench w(0, 0, -9.81 * 0.2, 0, 0, 0);  // a weight of 0.2 kg at the centre of mass
    o.resistance_wrench = w;
    o.task_wrenches = std::make_shared<const WrenchPoints>((-w).transpose());
    const GraspQuality q = object.evaluate(contacts, o);
    EXPECT_EQ(q.resistance, q.qtws) << "resistance(w) = Q_TWS of the one-wrench task {-w}";
  }
}

/// The volume of CH(points) as the sum over qhull's simplicial facets (option Qt) of the
/// simplices they make with the centroid: |det(v_1 - g, ..., v_6 - g)| / 6!. Uses only qhull's
/// facet vertices, not its area and volume code.
double simplexSumVolume(const WrenchPoints& points) {
  std::vector<double> coordinates(points.data(), points.data() + points.size());  // row-major
  qhT storage;
  qhT* qh = &storage;
  FILE* sink = std::fopen("/dev/null", "w");
  qh_zero(qh, sink);
  char command[] = "qhull Qt";
  const int code = qh_new_qhull(qh, 6, static_cast<int>(points.rows()), coordinates.data(), False, command, nullptr, sink);
  EXPECT_EQ(code, 0);
  const Wrench g = points.colwise().mean().transpose();
  double volume = 0.0;
  facetT* facet;
  vertexT *vertex, **vertexp;
  FORALLfacets {
    Eigen::Matrix<double, 6, 6> m;
    int k = 0;
    FOREACHvertex_(facet->vertices) {
      if (k < 6) m.col(k) = Eigen::Map<const Wrench>(vertex->point) - g;
      ++k;
    }
    EXPECT_EQ(k, 6) << "Qt facets are simplices";
    volume += std::abs(m.determinant()) / 720.0;
  }
  qh_freeqhull(qh, !qh_ALL);
  int current = 0, total = 0;
  qh_memfreeshort(qh, &current, &total);
  std::fclose(sink);
  return volume;
}

TEST(GwsVolume, KnownPolytopes) {
  for (double a : {0.5, 1.0, 2.0}) {
    WrenchPoints cross(12, 6);
    for (int k = 0; k < 6; ++k) {
      cross.row(2 * k) = a * Wrench::Unit(k).transpose();
      cross.row(2 * k + 1) = -a * Wrench::Unit(k).transpose();
    }
    EXPECT_NEAR(gwsVolume(cross).volume, std::pow(2.0 * a, 6) / 720.0, 1e-12 * std::pow(a, 6)) << "cross-polytope";
  }
  WrenchPoints cube(64, 6);
  for (int mask = 0; mask < 64; ++mask) {
    for (int k = 0; k < 6; ++k) cube(mask, k) = (mask >> k & 1) ? 1.0 : -1.0;
  }
  EXPECT_NEAR(gwsVolume(cube).volume, 64.0, 1e-10);
  const GwsVolume flat = gwsVolume(cube.topRows(32));  // x_6 = -1 throughout
  EXPECT_EQ(flat.status, ConvexHullStatus::kRankDeficient);
  EXPECT_EQ(flat.volume, 0.0);
}

TEST(GwsVolume, GraspsAgainstTheSimplexSumAndTheTorqueScale) {
  const std::size_t total = testing::sweepSize("GRASPQ_PEER_METRIC_GRASPS", 120);
  const std::vector<std::string> names = {"joint.off", "anchor.off", "elephant.off"};
  std::mt19937_64 random(99);
  double worst = 0.0;
  std::size_t checked = 0;
  for (std::size_t m = 0; m < names.size(); ++m) {
    const GraspedObject object(loadMesh(testing::dataDir() / "meshes" / names[m]).mesh);
    const SurfaceSampler sampler(object.mesh(), object.properties());
    for (std::size_t g = 0; g < total / names.size(); ++g) {
      FrictionModel model{0.5, 4 + 2 * static_cast<int>(random() % 3)};
      model.contact = static_cast<ContactModel>(random() % 3);
      model.torsional_friction = 0.02 * object.properties().rho;
      const int n = model.contact == ContactModel::kFrictionless ? 8 : 2 + static_cast<int>(random() % 3);
      std::vector<Contact> contacts;
      for (int i = 0; i < n; ++i) {
        const SurfacePoint p = sampler.sample(random);
        contacts.push_back({p.position, p.normal});
      }
      const GraspQuality brute = object.evaluate(contacts, options(Method::kBrute, model, MetricSelection::only(Metric::kVolume)));
      const GraspQuality support =
          object.evaluate(contacts, options(Method::kSupport, model, MetricSelection::only(Metric::kVolume)));
      EXPECT_EQ(brute.volume, support.volume);
      const WrenchPoints gws = graspWrenchPoints(contacts, object.properties().center_of_mass, model, object.properties().rho);
      if (numericalRank(gws, 1e-10) < 6) {
        EXPECT_EQ(brute.volume, 0.0);
        continue;
      }
      ++checked;
      const double reference = simplexSumVolume(gws);
      const double e = relativeDifference(brute.volume, reference);
      worst = std::max(worst, e);
      EXPECT_LE(e, 1e-9) << brute.volume << " vs " << reference;
      // Torques divided by s: the volume is divided by s^3.
      EvaluationOptions o = options(Method::kBrute, model, MetricSelection::only(Metric::kVolume));
      o.torque_scale = 2.0 * object.properties().rho;
      EXPECT_LE(relativeDifference(object.evaluate(contacts, o).volume * 8.0, brute.volume), 1e-9);
    }
  }
  std::printf("volume: %zu full-rank grasps, worst relative difference to the simplex sum %.3g\n", checked, worst);
  EXPECT_GT(checked, total / 10);
}

}  // namespace
}  // namespace graspq
