#include "graspq/metrics/disturbance_surface.h"

#include "graspq/metrics/force_closure.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <utility>

namespace graspq {
namespace {

/// Relative slack added to every pruning bound to cover rounding in the bound and in the exact
/// evaluation it is compared with (both are O(1e-16) relative).
constexpr double kBoundRoundingSlack = 1e-12;

/// The 3 x 3 block m_j = n^f_j / o_j + (n^t_j / o_j) x r of the gauge of w_r(u) = (u, r x u):
/// g(w_r(u)) = max_j m_j . u. Rows are facets.
void vertexFacetVectors(const Eigen::MatrixXd& nf, const Eigen::MatrixXd& nt, const Eigen::Vector3d& r,
                        Eigen::MatrixXd& m) {
  m.resize(nf.rows(), 3);
  m.col(0) = nf.col(0) + nt.col(1) * r.z() - nt.col(2) * r.y();
  m.col(1) = nf.col(1) + nt.col(2) * r.x() - nt.col(0) * r.z();
  m.col(2) = nf.col(2) + nt.col(0) * r.y() - nt.col(1) * r.x();
}

/// max_j m_j . u (a fused, vectorized reduction: no temporary).
double maxDot(const Eigen::MatrixXd& m, const Eigen::Vector3d& u) {
  return (m.col(0) * u.x() + m.col(1) * u.y() + m.col(2) * u.z()).maxCoeff();
}

/// The first j attaining max_j m_j . u.
Eigen::Index argmaxDot(const Eigen::MatrixXd& m, const Eigen::Vector3d& u) {
  const Eigen::VectorXd dots = m.col(0) * u.x() + m.col(1) * u.y() + m.col(2) * u.z();
  Eigen::Index j = 0;
  dots.maxCoeff(&j);
  return j;
}

int cubeBucket(const Eigen::Vector3d& v, int resolution) {
  int axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(v[i]) > std::abs(v[axis])) axis = i;
  }
  const int side = v[axis] >= 0.0 ? 1 : 0;
  const double scale = std::abs(v[axis]);
  auto cell = [&](double s) {
    const int c = static_cast<int>(std::floor((s / scale + 1.0) * 0.5 * resolution));
    return std::clamp(c, 0, resolution - 1);
  };
  const int i = cell(v[(axis + 1) % 3]);
  const int j = cell(v[(axis + 2) % 3]);
  return ((axis * 2 + side) * resolution + i) * resolution + j;
}

}  // namespace

std::string_view toString(AdmissibleCone cone) {
  return cone == AdmissibleCone::kPolyhedral ? "polyhedral" : "circular";
}

void validateDisturbanceOptions(const DisturbanceOptions& options) {
  if (!(options.angular_tolerance >= 1e-12 && options.angular_tolerance <= 0.1)) {
    throw InputError("angular tolerance must be in [1e-12, 0.1] radians, got " +
                     std::to_string(options.angular_tolerance));
  }
  if (!(std::isfinite(options.force_closure_tolerance) && options.force_closure_tolerance >= 0.0)) {
    throw InputError("force closure tolerance must be finite and >= 0");
  }
  if (options.bucket_resolution < 1 || options.bucket_resolution > 256) {
    throw InputError("bucket resolution must be in [1, 256], got " + std::to_string(options.bucket_resolution));
  }
}

// ---------------------------------------------------------------------------------------------
// DirectionBuckets

DirectionBuckets::DirectionBuckets(const Eigen::Ref<const Points3>& directions, double angle, int resolution) {
  const int cells = 6 * resolution * resolution;
  std::vector<int> bucket_of(static_cast<std::size_t>(directions.rows()));
  std::vector<int> count(static_cast<std::size_t>(cells), 0);
  for (Eigen::Index i = 0; i < directions.rows(); ++i) {
    const int b = cubeBucket(directions.row(i).transpose(), resolution);
    bucket_of[static_cast<std::size_t>(i)] = b;
    ++count[static_cast<std::size_t>(b)];
  }
  // Compact numbering of the non-empty cells, then CSR by counting sort (members stay in index order).
  std::vector<int> compact(static_cast<std::size_t>(cells), -1);
  int buckets = 0;
  for (int c = 0; c < cells; ++c) {
    if (count[static_cast<std::size_t>(c)] > 0) compact[static_cast<std::size_t>(c)] = buckets++;
  }
  bucket_begin_.assign(static_cast<std::size_t>(buckets) + 1, 0);
  for (int c = 0; c < cells; ++c) {
    if (compact[static_cast<std::size_t>(c)] >= 0) {
      bucket_begin_[static_cast<std::size_t>(compact[static_cast<std::size_t>(c)]) + 1] =
          count[static_cast<std::size_t>(c)];
    }
  }
  for (int b = 0; b < buckets; ++b)
    bucket_begin_[static_cast<std::size_t>(b) + 1] += bucket_begin_[static_cast<std::size_t>(b)];
  members_.resize(static_cast<std::size_t>(directions.rows()));
  std::vector<int> fill(bucket_begin_.begin(), bucket_begin_.end() - 1);
  for (Eigen::Index i = 0; i < directions.rows(); ++i) {
    const int b = compact[static_cast<std::size_t>(bucket_of[static_cast<std::size_t>(i)])];
    members_[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = static_cast<int>(i);
  }
  centres_.resize(buckets, 3);
  cos_reach_.resize(static_cast<std::size_t>(buckets));
  for (int b = 0; b < buckets; ++b) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = bucket_begin_[static_cast<std::size_t>(b)]; k < bucket_begin_[static_cast<std::size_t>(b) + 1]; ++k) {
      sum += directions.row(members_[static_cast<std::size_t>(k)]).transpose();
    }
    // The members of a cube cell lie within 90 degrees of each other, so the sum is not zero.
    const Eigen::Vector3d centre = sum.normalized();
    double radius = 0.0;
    for (int k = bucket_begin_[static_cast<std::size_t>(b)]; k < bucket_begin_[static_cast<std::size_t>(b) + 1]; ++k) {
      const double c =
          std::clamp(centre.dot(directions.row(members_[static_cast<std::size_t>(k)]).transpose()), -1.0, 1.0);
      radius = std::max(radius, std::acos(c));
    }
    centres_.row(b) = centre.transpose();
    // A small absolute margin covers the rounding of acos and of the dot products.
    const double reach = angle + radius + 1e-9;
    cos_reach_[static_cast<std::size_t>(b)] = reach >= std::numbers::pi ? -2.0 : std::cos(reach);
  }
}

// ---------------------------------------------------------------------------------------------
// DisturbanceCones

DisturbanceCones::DisturbanceCones(const TriangleMesh& mesh, const MeshProperties& properties,
                                   const FrictionModel& model, const DisturbanceOptions& options)
    : model_(withTorsionalFriction(model, properties.rho)), options_(options) {
  validateFrictionModel(model);
  validateDisturbanceOptions(options);
  if (model.convention != ConeConvention::kUnitEdges) {
    throw InputError(
        "the disturbance surface is defined for unit forces: use the unit-edges cone convention, not unit-normal");
  }
  if (properties.normal_vertices.empty()) {
    throw InputError("no mesh vertex has a usable normal: the object wrench space is empty");
  }
  if (!(properties.rho > 0.0)) throw InputError("the mesh has rho = 0 (all vertices at the centre of mass)");
  torque_scale_ = properties.rho;
  center_ = properties.center_of_mass;
  const double alpha = std::atan(model.friction);
  cos_alpha_ = std::cos(alpha);
  cos_reach_ = std::cos(alpha + options.angular_tolerance);
  side_slack_ = std::sin(options.angular_tolerance);

  const int d = model.cone_edges;
  const auto m = static_cast<Eigen::Index>(properties.normal_vertices.size());
  mesh_vertex_ = properties.normal_vertices;
  positions_.resize(m, 3);
  axes_.resize(m, 3);
  arms_.resize(m, 3);
  edges_.resize(m * d, 3);
  sides_.resize(m * d, 3);
  // Vertices are independent: built in parallel (the result does not depend on the thread count).
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, m, 1024), [&](const tbb::blocked_range<Eigen::Index>& range) {
    for (Eigen::Index k = range.begin(); k != range.end(); ++k) {
      const int v = mesh_vertex_[static_cast<std::size_t>(k)];
      const Eigen::Vector3d normal = properties.vertex_normals.row(v).transpose();
      const Eigen::Vector3d point = mesh.vertices.row(v).transpose();
      positions_.row(k) = point.transpose();
      axes_.row(k) = -normal.transpose();
      // The same expressions as objectWrenchPoints / objectWrenchArms, so that the OWS points are
      // reproduced to the last bit.
      arms_.row(k) = ((point - center_) / torque_scale_).transpose();
      const Points3 edges = frictionConeEdges(normal, model);
      edges_.middleRows(k * d, d) = edges;
      for (int j = 0; j < d; ++j) {
        Eigen::Vector3d side = edges.row(j).transpose().cross(edges.row((j + 1) % d).transpose()).normalized();
        if (side.dot(axes_.row(k).transpose()) < 0.0) side = -side;
        sides_.row(k * d + j) = side.transpose();
      }
    }
  });
  const double reach = alpha + options.angular_tolerance;
  axis_buckets_ = DirectionBuckets(axes_, reach, options.bucket_resolution);
  edge_buckets_ = DirectionBuckets(edges_, reach, options.bucket_resolution);
}

bool DisturbanceCones::admits(int k, const Eigen::Vector3d& u) const {
  if (axes_.row(k).dot(u) < cos_reach_) return false;
  if (options_.cone == AdmissibleCone::kCircular) return true;
  const int d = model_.cone_edges;
  for (int j = 0; j < d; ++j) {
    if (sides_.row(static_cast<Eigen::Index>(k) * d + j).dot(u) < -side_slack_) return false;
  }
  return true;
}

void DisturbanceCones::admittingVertices(const Eigen::Vector3d& u, std::vector<int>& out) const {
  const std::size_t first = out.size();
  axis_buckets_.candidates(u, [&](int k) {
    if (admits(k, u)) out.push_back(k);
  });
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

// ---------------------------------------------------------------------------------------------
// DisturbanceResistance

DisturbanceResistance::DisturbanceResistance(const DisturbanceCones& cones, std::span<const Contact> contacts,
                                             GwsNorm norm)
    : cones_(cones) {
  if (contacts.empty()) throw InputError("a grasp needs at least 1 contact");
  for (std::size_t i = 0; i < contacts.size(); ++i) validateContact(contacts[i], "contact " + std::to_string(i));
  const DisturbanceOptions& options = cones.options();
  WrenchPoints gws = graspWrenchPoints(contacts, cones.centerOfMass(), cones.model(), cones.torqueScale());
  if (norm == GwsNorm::kLinf) {  // the Minkowski sum's points: each contact's wrenches or 0
    std::vector<int> sizes;
    for (const Contact& c : contacts) {
      sizes.push_back(contactWrenchCount(contactModelOf(c, cones.model()), cones.coneEdges()));
    }
    gws = linfGwsPoints(gws, sizes);
  }
  const ConvexHull hull = convexHull6(gws, options.hull);
  const ClosureVerdict closure = fullHullClosure(hull, options.force_closure_tolerance);
  if (!closure.forceClosure()) {
    status_ = closure.status;
    message_ = closure.message;
    return;
  }
  offsets_ = hull.offsets;
  const Eigen::Index facets = hull.offsets.size();
  force_normals_.resize(facets, 3);
  torque_normals_.resize(facets, 3);
  for (Eigen::Index j = 0; j < facets; ++j) {
    force_normals_.row(j) = hull.normals.row(j).head<3>() / hull.offsets(j);
    torque_normals_.row(j) = hull.normals.row(j).tail<3>() / hull.offsets(j);
  }

  // Per vertex: the largest gauge of its own OWS points, and bounds of the gauge over its cone.
  const int m = cones.vertexCount();
  const int d = cones.coneEdges();
  own_gauge_.assign(static_cast<std::size_t>(m), 0.0);
  own_edge_.assign(static_cast<std::size_t>(m), 0);
  cone_bound_.assign(static_cast<std::size_t>(m), 0.0);
  lipschitz_.assign(static_cast<std::size_t>(m), 0.0);
  const double beta = std::atan(cones.model().friction) + options.angular_tolerance;
  const double cos_beta = std::cos(beta), sin_beta = std::sin(beta);
  tbb::parallel_for(tbb::blocked_range<int>(0, m, 64), [&](const tbb::blocked_range<int>& range) {
    Eigen::MatrixXd mk;
    for (int k = range.begin(); k != range.end(); ++k) {
      vertexFacetVectors(force_normals_, torque_normals_, cones.arms().row(k).transpose(), mk);
      double best = -std::numeric_limits<double>::infinity();
      int best_edge = 0;
      for (int j = 0; j < d; ++j) {
        const double g = maxDot(mk, cones.edges().row(static_cast<Eigen::Index>(k) * d + j).transpose());
        if (g > best) {
          best = g;
          best_edge = j;
        }
      }
      own_gauge_[static_cast<std::size_t>(k)] = best;
      own_edge_[static_cast<std::size_t>(k)] = best_edge;
      // Support of the spherical cap {u : angle(u, A) <= beta} in direction m_j:
      // |m| if angle(m, A) <= beta, else |m| cos(angle(m, A) - beta) = (m.A) cos(beta) + |m_perp| sin(beta).
      const Eigen::Vector3d axis = cones.axes().row(k).transpose();
      const Eigen::ArrayXd along = (mk * axis).array();
      const Eigen::ArrayXd norm = mk.rowwise().norm().array();
      const Eigen::ArrayXd perp = (norm.square() - along.square()).max(0.0).sqrt();
      const Eigen::ArrayXd cap = (along >= norm * cos_beta).select(norm, along * cos_beta + perp * sin_beta);
      const double lipschitz = norm.maxCoeff();
      lipschitz_[static_cast<std::size_t>(k)] = lipschitz;
      cone_bound_[static_cast<std::size_t>(k)] = cap.maxCoeff() + kBoundRoundingSlack * lipschitz;
    }
  });
}

void DisturbanceResistance::requireForceClosure(const char* what) const {
  if (status_ != QualityStatus::kOk) {
    throw InputError(std::string(what) + " needs a force-closure grasp (" + std::string(toString(status_)) +
                     (message_.empty() ? "" : ": " + message_) + ")");
  }
}

double DisturbanceResistance::qows() const {
  requireForceClosure("Q_OWS");
  return 1.0 / *std::max_element(own_gauge_.begin(), own_gauge_.end());
}

LimitingDisturbance DisturbanceResistance::limiting() const {
  requireForceClosure("the limiting disturbance");
  const auto it = std::max_element(own_gauge_.begin(), own_gauge_.end());  // first on ties
  const int k = static_cast<int>(it - own_gauge_.begin());
  const int j = own_edge_[static_cast<std::size_t>(k)];
  LimitingDisturbance out;
  out.qows = 1.0 / *it;
  out.vertex = k;
  out.mesh_vertex = cones_.meshVertex(k);
  out.edge = j;
  out.position = cones_.positions().row(k).transpose();
  out.direction = cones_.edges().row(static_cast<Eigen::Index>(k) * cones_.coneEdges() + j).transpose();
  out.wrench.head<3>() = out.qows * out.direction;
  out.wrench.tail<3>() = out.qows * (out.position - cones_.centerOfMass()).cross(out.direction);
  Eigen::MatrixXd mk;
  vertexFacetVectors(force_normals_, torque_normals_, cones_.arms().row(k).transpose(), mk);
  const Eigen::Index facet = argmaxDot(mk, out.direction);
  out.facet = static_cast<int>(facet);
  out.facet_offset = offsets_(facet);
  return out;
}

double DisturbanceResistance::rayExit(const Wrench& w) const {
  requireForceClosure("a ray exit");
  const double g = (force_normals_ * w.head<3>() + torque_normals_ * w.tail<3>()).maxCoeff();
  return g > 0.0 ? 1.0 / g : std::numeric_limits<double>::infinity();
}

double DisturbanceResistance::vertexGauge(int k, const Eigen::Vector3d& u, const Eigen::VectorXd& a) const {
  const Eigen::Vector3d tau = cones_.arms().row(k).transpose().cross(u);
  return (a + torque_normals_.col(0) * tau.x() + torque_normals_.col(1) * tau.y() + torque_normals_.col(2) * tau.z())
      .maxCoeff();
}

namespace {

/// Scratch space of one thread for resistance queries.
struct ResistanceScratch {
  std::vector<int> admitted;
  std::vector<std::pair<double, int>> order;  // (-bound, vertex): ascending = bound descending
  Eigen::VectorXd a;
};

}  // namespace

DirectionResistance DisturbanceResistance::resistance(const Eigen::Vector3d& u) const {
  requireForceClosure("the disturbance intensity");
  ResistanceScratch scratch;
  DirectionResistance out;
  cones_.admittingVertices(u, scratch.admitted);
  out.admitting = static_cast<int>(scratch.admitted.size());
  if (scratch.admitted.empty()) return out;
  const bool polyhedral = cones_.options().cone == AdmissibleCone::kPolyhedral;
  // Polyhedral: u = sum_k lambda_k f_k with sum lambda = A.u / cos(alpha) =: Lambda, so
  // g(w(u)) <= Lambda * (largest gauge of the vertex's own OWS points); a slack covers the
  // directions admitted within the angular tolerance outside the cone.
  const double tau = cones_.options().angular_tolerance;
  const double slack_factor = 4.0 * std::sin(tau) * (1.0 + 1.0 / cones_.cosAlpha());
  for (int k : scratch.admitted) {
    double bound = cone_bound_[static_cast<std::size_t>(k)];
    if (polyhedral) {
      const double lambda = cones_.axes().row(k).dot(u) / cones_.cosAlpha();
      const double lipschitz = lipschitz_[static_cast<std::size_t>(k)];
      bound = std::min(
          bound, lambda * own_gauge_[static_cast<std::size_t>(k)] + (slack_factor + kBoundRoundingSlack) * lipschitz);
    }
    scratch.order.emplace_back(-bound, k);
  }
  std::sort(scratch.order.begin(), scratch.order.end());
  scratch.a = force_normals_ * u;
  double best = -std::numeric_limits<double>::infinity();
  int best_vertex = -1;
  for (const auto& [negative_bound, k] : scratch.order) {
    if (-negative_bound < best) break;  // every later vertex has a bound at most this one
    const double g = vertexGauge(k, u, scratch.a);
    if (g > best || (g == best && k < best_vertex)) {
      best = g;
      best_vertex = k;
    }
  }
  out.vertex = best_vertex;
  out.intensity = best > 0.0 ? 1.0 / best : std::numeric_limits<double>::infinity();
  return out;
}

std::vector<DirectionResistance> DisturbanceResistance::resistances(const Eigen::Ref<const Points3>& directions) const {
  requireForceClosure("the disturbance intensity");
  std::vector<DirectionResistance> out(static_cast<std::size_t>(directions.rows()));
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, directions.rows(), 16),
                    [&](const tbb::blocked_range<Eigen::Index>& range) {
                      for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
                        out[static_cast<std::size_t>(i)] = resistance(directions.row(i).transpose());
                      }
                    });
  return out;
}

OwsEdgeCheck DisturbanceResistance::owsEdgeCheck() const {
  requireForceClosure("the OWS edge check");
  const int m = cones_.vertexCount();
  const int d = cones_.coneEdges();
  const bool polyhedral = cones_.options().cone == AdmissibleCone::kPolyhedral;
  const double tau = cones_.options().angular_tolerance;
  const double slack_factor = 4.0 * std::sin(tau) * (1.0 + 1.0 / cones_.cosAlpha()) + kBoundRoundingSlack;

  OwsEdgeCheck check;
  check.directions = static_cast<std::size_t>(m) * static_cast<std::size_t>(d);
  const auto own = std::max_element(own_gauge_.begin(), own_gauge_.end());
  const int own_vertex = static_cast<int>(own - own_gauge_.begin());
  check.qows = 1.0 / *own;
  if (polyhedral) check.lower_bound = check.qows * cones_.cosAlpha();

  // Vertex bounds: the gauge over the whole (widened) cone, and for the polyhedral cone also
  // Lambda_max * own gauge, Lambda_max = 1 / cos(alpha).
  std::vector<std::pair<double, int>> order(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    double bound = cone_bound_[static_cast<std::size_t>(k)];
    if (polyhedral) {
      bound = std::min(bound, own_gauge_[static_cast<std::size_t>(k)] / cones_.cosAlpha() +
                                  slack_factor * lipschitz_[static_cast<std::size_t>(k)]);
    }
    order[static_cast<std::size_t>(k)] = {-bound, k};
  }
  std::sort(order.begin(), order.end());

  // The best (largest gauge) pair so far, starting from the own pair attaining Q_OWS; ties go to
  // the smallest (direction, vertex). Pruning is strict (bound < best), so every pair whose
  // value equals the final maximum is evaluated: the result does not depend on scheduling.
  struct Best {
    double value;
    int direction;
    int vertex;
  };
  Best best{*own, own_vertex * d + own_edge_[static_cast<std::size_t>(own_vertex)], own_vertex};
  std::atomic<double> best_value{best.value};
  std::mutex best_mutex;
  std::atomic<std::size_t> searched{0}, evaluated{0};
  auto offer = [&](double value, int direction, int vertex) {
    if (value < best_value.load(std::memory_order_relaxed)) return;
    std::lock_guard lock(best_mutex);
    if (value > best.value ||
        (value == best.value && std::pair(direction, vertex) < std::pair(best.direction, best.vertex))) {
      best = {value, direction, vertex};
      best_value.store(value, std::memory_order_relaxed);
    }
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, m, 4), [&](const tbb::blocked_range<int>& range) {
    Eigen::MatrixXd mk;
    for (int position = range.begin(); position != range.end(); ++position) {
      // (Not a structured binding: the lambda below captures k, which clang 14, the fuzzers'
      // compiler, does not allow for bindings.)
      const double negative_bound = order[static_cast<std::size_t>(position)].first;
      const int k = order[static_cast<std::size_t>(position)].second;
      if (-negative_bound < best_value.load(std::memory_order_relaxed)) continue;
      searched.fetch_add(1, std::memory_order_relaxed);
      vertexFacetVectors(force_normals_, torque_normals_, cones_.arms().row(k).transpose(), mk);
      const Eigen::Vector3d axis = cones_.axes().row(k).transpose();
      const double own_gauge = own_gauge_[static_cast<std::size_t>(k)];
      const double pair_slack = slack_factor * lipschitz_[static_cast<std::size_t>(k)];
      std::size_t pairs = 0;
      cones_.edgeCandidates(axis, [&](int e) {
        const Eigen::Vector3d u = cones_.edges().row(e).transpose();
        if (!cones_.admits(k, u)) return;
        const double current = best_value.load(std::memory_order_relaxed);
        if (polyhedral && axis.dot(u) / cones_.cosAlpha() * own_gauge + pair_slack < current) return;
        ++pairs;
        offer(maxDot(mk, u), e, k);
      });
      evaluated.fetch_add(pairs, std::memory_order_relaxed);
    }
  });
  check.min_intensity = 1.0 / best.value;
  check.direction = best.direction;
  check.vertex = best.vertex;
  check.vertices_searched = searched.load();
  check.pairs_evaluated = evaluated.load();
  return check;
}

// ---------------------------------------------------------------------------------------------
// Icosphere and surface

std::span<const std::size_t> icosphereDirectionCounts() {
  static constexpr std::array<std::size_t, 7> kCounts{12, 42, 162, 642, 2562, 10242, 40962};
  return kCounts;
}

int icosphereLevel(std::size_t count) {
  const auto counts = icosphereDirectionCounts();
  for (std::size_t level = 0; level < counts.size(); ++level) {
    if (counts[level] == count) return static_cast<int>(level);
  }
  std::string list;
  for (std::size_t c : counts) list += (list.empty() ? "" : ", ") + std::to_string(c);
  throw InputError("an icosphere has " + list + " directions (10 * 4^level + 2), not " + std::to_string(count));
}

IcosphereDirections icosphereDirections(int level) {
  if (level < 0 || level > 6) throw InputError("icosphere level must be in [0, 6], got " + std::to_string(level));
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int s = 0; s < level; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (const auto it = midpoint.find(key); it != midpoint.end()) return it->second;
      // (v_a + v_b) is computed in the same order for both endpoints' keys: the set stays exactly
      // symmetric under the coordinate mirrors (negation commutes with + and with the norm).
      v.push_back((v[static_cast<std::size_t>(key.first)] + v[static_cast<std::size_t>(key.second)]).normalized());
      return midpoint[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& [a, b, c] : f) {
      const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    f.swap(next);
  }
  IcosphereDirections out;
  out.level = level;
  out.directions.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) out.directions.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  out.triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) {
    auto [a, b, c] = f[i];
    const Eigen::Vector3d pa = v[static_cast<std::size_t>(a)], pb = v[static_cast<std::size_t>(b)],
                          pc = v[static_cast<std::size_t>(c)];
    if ((pb - pa).cross(pc - pa).dot(pa + pb + pc) < 0.0) std::swap(b, c);  // counter-clockwise from outside
    out.triangles.row(static_cast<Eigen::Index>(i)) << a, b, c;
  }
  return out;
}

DisturbanceSurface disturbanceSurface(const DisturbanceResistance& resistance, IcosphereDirections sphere) {
  if (!resistance.forceClosure()) {
    throw InputError("no disturbance surface: the grasp is not force closure (" + resistance.message() + ")");
  }
  DisturbanceSurface surface;
  surface.values = resistance.resistances(sphere.directions);
  for (std::size_t i = 0; i < surface.values.size(); ++i) {
    const DirectionResistance& r = surface.values[i];
    if (!r.admitted()) {
      ++surface.unadmitted;
      continue;
    }
    if (!std::isfinite(r.intensity)) {
      ++surface.unbounded;
      continue;
    }
    const int index = static_cast<int>(i);
    if (surface.min_direction < 0 ||
        r.intensity < surface.values[static_cast<std::size_t>(surface.min_direction)].intensity) {
      surface.min_direction = index;
    }
    if (surface.max_direction < 0 ||
        r.intensity > surface.values[static_cast<std::size_t>(surface.max_direction)].intensity) {
      surface.max_direction = index;
    }
  }
  auto point = [&](int i) -> Eigen::Vector3d {
    return surface.values[static_cast<std::size_t>(i)].intensity * sphere.directions.row(i).transpose();
  };
  for (Eigen::Index t = 0; t < sphere.triangles.rows(); ++t) {
    const int a = sphere.triangles(t, 0), b = sphere.triangles(t, 1), c = sphere.triangles(t, 2);
    const bool complete = std::isfinite(surface.values[static_cast<std::size_t>(a)].intensity) &&
                          std::isfinite(surface.values[static_cast<std::size_t>(b)].intensity) &&
                          std::isfinite(surface.values[static_cast<std::size_t>(c)].intensity);
    if (!complete) continue;
    surface.complete_triangles.push_back(static_cast<int>(t));
    surface.volume += point(a).dot(point(b).cross(point(c))) / 6.0;
  }
  surface.sphere = std::move(sphere);
  return surface;
}

}  // namespace graspq
