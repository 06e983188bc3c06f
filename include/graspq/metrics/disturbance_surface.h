/// @file
/// @brief The disturbance-force surface of Figs. 7 and 8 of Liu and Carpin, "A Fast Algorithm for
/// Grasp Quality Evaluation Using the Object Wrench Space" (IEEE CASE 2015), for the Q_OWS of
/// Strandberg and Wahlberg ("A method for grasp evaluation based on disturbance force rejection",
/// IEEE T-RO 2006), and the disturbance that limits Q_OWS (Liu and Carpin's Fig. 6).
/// docs/analysis.md has the proofs.
///
/// Conventions are docs/design.md's. For a force f applied at mesh vertex a, the wrench is
///   w_a(f) = (f, r_a x f),  r_a = (p_a - c) / s  (s = the torque scale, rho here),
/// and for a wrench w the largest t with t w in the GWS is
///   r(w) = min over facets j with n_j . w > 0 of o_j / (n_j . w) = 1 / g(w),
///   g(w) = max_j (n_j / o_j) . w        (the gauge of the GWS; needs force closure, o_j > 0),
/// infinite when no facet has n_j . w > 0 (never for a bounded GWS and w != 0). Both are
/// invariant under the torque scale, so I(u) and Q_OWS are too.
///
/// Disturbance intensity of a unit force direction u:
///   I(u) = min over vertices a that admit u of r(w_a(u)),
/// undefined (reported, never invented) when no vertex admits u.
///
/// Admissibility ("the friction cone of a contains u"), with a = the OWS vertex, its cone around
/// A_a = -n_a of half-angle alpha = atan(mu), and an angular tolerance tau:
///  - kPolyhedral (default): u is in the cone spanned by a's d unit edges f_{a,k} (docs/design.md's
///    discretised cone, the one the OWS and Q_OWS are built from), each side plane relaxed by tau:
///    s_{a,k} . u >= -sin(tau) with s_{a,k} = normalize(f_{a,k} x f_{a,k+1}) (inward), and also
///    A_a . u >= cos(alpha + tau). Reason: it is the friction model of the GWS and the OWS, so I is
///    comparable with Q_OWS in both directions (below).
///  - kCircular: A_a . u >= cos(alpha + tau), the exact Coulomb cone.
/// tau makes a vertex's own edges admissible for it (they lie on both cones' boundaries up to
/// rounding, ~1e-16); it must be in [1e-12, 0.1] rad.
///
/// The Q_OWS check at the OWS edge directions E = {f_{a,j}} (exact statements, proofs in
/// docs/analysis.md):
///  (1) own edges: min over (a, j) of r(w_a(f_{a,j})) = Q_OWS exactly (it is Eq. 3, since
///      w_a(f_{a,j}) are the OWS points);
///  (2) both rules: min over u in E of I(u) <= Q_OWS (each vertex admits its own edges);
///  (3) kPolyhedral: for every admitted u, I(u) >= Q_OWS cos(alpha) / max over admitting a of
///      (A_a . u) >= Q_OWS cos(alpha), so Q_OWS cos(alpha) <= min over E of I <= Q_OWS. A unit
///      force in vertex b's cone is a conic combination of b's unit edges with weights summing to
///      Lambda = (A_b . u) / cos(alpha) >= 1 (= 1 only at b's edges), so its wrench is Lambda times
///      a point of CH(OWS): I can be below Q_OWS by up to that factor, and is, on smooth meshes.
///      Equality in (2) holds iff no vertex b admits an edge direction u in E with
///      g(w_b(u)) > 1 / Q_OWS; for example when the vertex cones are pairwise disjoint (an
///      icosahedron with mu = 0.5).
///  kCircular has no lower bound in terms of Q_OWS: a force in the circular cone but outside the
///  polyhedral one is not in the OWS at all.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "graspq/hull/convex_hull.h"
#include "graspq/mesh/mass_properties.h"
#include "graspq/metrics/grasp_quality.h"
#include "graspq/metrics/linf_quality.h"
#include "graspq/types.h"
#include "graspq/wrench/friction_cone.h"
#include "graspq/wrench/wrench_space.h"

namespace graspq {

/// Which friction cone decides whether a vertex admits a force direction (see the file comment).
enum class AdmissibleCone {
  kPolyhedral,  ///< the cone of the d unit edges (docs/design.md), the OWS's model
  kCircular,    ///< the Coulomb cone of half-angle atan(mu)
};
std::string_view toString(AdmissibleCone cone);

/// Options of the disturbance computations. Every tolerance is named here.
struct DisturbanceOptions {
  AdmissibleCone cone = AdmissibleCone::kPolyhedral;
  /// tau (radians): the cones are widened by this much so that a vertex's own edges, which lie on
  /// the cone boundary, are admitted despite rounding. In [1e-12, 0.1].
  double angular_tolerance = 1e-9;
  /// Force closure iff every GWS facet offset exceeds this (the rule of `brute`).
  double force_closure_tolerance = 1e-10;
  /// qhull options of the full GWS.
  ConvexHullOptions hull;
  /// Cells per cube face side of the direction buckets that find the cones near a direction
  /// (a speed knob; results do not depend on it). >= 1.
  int bucket_resolution = 16;
};

/// @throws InputError for a tolerance outside [1e-12, 0.1], a force closure tolerance < 0 or not
/// finite, or a bucket resolution < 1.
void validateDisturbanceOptions(const DisturbanceOptions& options);

/// Unit vectors grouped into cube-map buckets, each with its centre and angular radius, to find
/// the vectors within an angle of a query direction without a scan over all of them.
class DirectionBuckets {
 public:
  DirectionBuckets() = default;
  /// @param directions unit vectors (rows)
  /// @param angle the query half-angle (radians) the buckets are prepared for
  /// @param resolution cells per cube face side
  DirectionBuckets(const Eigen::Ref<const Points3>& directions, double angle, int resolution);
  /// Calls visit(i) for every direction i with angle(direction_i, query) <= angle, and possibly for
  /// some more (a superset; the caller tests each exactly). `query` is a unit vector.
  template <class Visit>
  void candidates(const Eigen::Vector3d& query, Visit&& visit) const {
    for (std::size_t b = 0; b + 1 < bucket_begin_.size(); ++b) {
      if (centres_.row(static_cast<Eigen::Index>(b)).dot(query) < cos_reach_[b]) continue;
      for (int k = bucket_begin_[b]; k < bucket_begin_[b + 1]; ++k) visit(members_[static_cast<std::size_t>(k)]);
    }
  }
  std::size_t bucketCount() const { return cos_reach_.size(); }

 private:
  Points3 centres_;                // unit centre of each non-empty bucket
  std::vector<double> cos_reach_;  // cos(min(pi, angle + radius of the bucket))
  std::vector<int> bucket_begin_;  // CSR offsets into members_
  std::vector<int> members_;
};

/// What a grasp's disturbance computations need from the object under one friction model, built
/// once and shared read-only by every grasp and thread: for each OWS vertex (a mesh vertex with a
/// usable normal, docs/design.md) its cone axis A = -n, arm r = (p - c) / rho, its d unit cone edges and
/// the inward side normals of its polyhedral cone, and buckets of the axes and of the edges.
class DisturbanceCones {
 public:
  /// @throws InputError for an invalid friction model or options, the unit-normal cone convention
  /// (the surface is defined for unit forces), or a mesh without any usable vertex normal.
  DisturbanceCones(const TriangleMesh& mesh, const MeshProperties& properties, const FrictionModel& model,
                   const DisturbanceOptions& options = {});

  const FrictionModel& model() const { return model_; }
  const DisturbanceOptions& options() const { return options_; }
  double torqueScale() const { return torque_scale_; }
  const Eigen::Vector3d& centerOfMass() const { return center_; }
  /// Number of OWS vertices m; OWS vertex k is mesh vertex meshVertex(k).
  int vertexCount() const { return static_cast<int>(mesh_vertex_.size()); }
  int meshVertex(int k) const { return mesh_vertex_[static_cast<std::size_t>(k)]; }
  int coneEdges() const { return model_.cone_edges; }
  const Points3& positions() const { return positions_; }  ///< mesh coordinates, one row per OWS vertex
  const Points3& axes() const { return axes_; }            ///< A_k = -n_k
  const Points3& arms() const { return arms_; }            ///< r_k = (p_k - c) / rho
  /// Unit cone edges, d rows per OWS vertex (row k d + j is f_{k,j}): the OWS edge directions E.
  const Points3& edges() const { return edges_; }
  /// cos(alpha), alpha = atan(mu): A_k . f_{k,j} for every edge.
  double cosAlpha() const { return cos_alpha_; }
  /// Whether OWS vertex k admits the unit direction u under options().cone.
  bool admits(int k, const Eigen::Vector3d& u) const;
  /// Appends to `out` every OWS vertex that admits u, in increasing order.
  void admittingVertices(const Eigen::Vector3d& u, std::vector<int>& out) const;
  /// Calls visit(e) for every edge direction e (row of edges()) within alpha + tau of the unit
  /// vector `axis`, and for some more (a superset).
  template <class Visit>
  void edgeCandidates(const Eigen::Vector3d& axis, Visit&& visit) const {
    edge_buckets_.candidates(axis, std::forward<Visit>(visit));
  }

 private:
  FrictionModel model_;
  DisturbanceOptions options_;
  double torque_scale_ = 1.0;
  Eigen::Vector3d center_;
  double cos_alpha_ = 1.0;
  double cos_reach_ = 1.0;   // cos(alpha + tau)
  double side_slack_ = 0.0;  // sin(tau)
  std::vector<int> mesh_vertex_;
  Points3 positions_, axes_, arms_, edges_, sides_;  // sides_: d rows per vertex, inward unit normals
  DirectionBuckets axis_buckets_;
  DirectionBuckets edge_buckets_;
};

/// I(u) at one direction.
struct DirectionResistance {
  /// I(u): the largest intensity t such that t u, applied at any admitting vertex, is resisted.
  /// NaN when no vertex admits u; +inf when some admitting vertex's wrench never leaves the GWS
  /// (impossible for a bounded GWS; counted, not hidden).
  double intensity = std::numeric_limits<double>::quiet_NaN();
  int vertex = -1;    ///< the OWS vertex whose wrench attains I(u) (smallest index on ties); -1 if none
  int admitting = 0;  ///< how many vertices admit u
  bool admitted() const { return admitting > 0; }
};

/// The disturbance that limits Q_OWS (Fig. 6 of Liu and Carpin's OWS paper, CASE 2015): every unit disturbance force, at
/// any vertex and along any cone edge, is resisted up to intensity Q_OWS, and this one reaches
/// the GWS boundary exactly at Q_OWS.
struct LimitingDisturbance {
  double qows = 0.0;                                    ///< Q_OWS = 1 / max over OWS points v of g(v)
  int vertex = -1;                                      ///< OWS vertex (index into DisturbanceCones)
  int mesh_vertex = -1;                                 ///< the same vertex in the mesh
  int edge = -1;                                        ///< its cone edge j
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   ///< where the force pushes (mesh frame)
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< the unit force f_{a,j}
  /// Q_OWS * (f, (p - c) x f): the limiting wrench, torque about the centre of mass, unscaled.
  Wrench wrench = Wrench::Zero();
  int facet = -1;             ///< the GWS facet attaining Q_OWS (index into the full hull)
  double facet_offset = 0.0;  ///< its offset o_j (torque-scaled GWS)
};

/// The Q_OWS check at the OWS edge directions E (see the file comment for what is exact).
struct OwsEdgeCheck {
  std::size_t directions = 0;  ///< |E| = m d
  double qows = 0.0;           ///< min over own edges of r(w_a(f_{a,j})) = Q_OWS, statement (1)
  /// min over u in E of I(u) under the options' admissibility rule, statement (2): <= qows.
  double min_intensity = 0.0;
  int direction = -1;  ///< row of DisturbanceCones::edges() attaining it (smallest on ties)
  int vertex = -1;     ///< the admitting OWS vertex whose wrench attains it
  /// kPolyhedral: Q_OWS cos(alpha), statement (3): min_intensity >= lower_bound. kCircular: NaN.
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
  std::size_t vertices_searched = 0;  ///< vertices whose bound did not prune them
  std::size_t pairs_evaluated = 0;    ///< (direction, vertex) wrenches evaluated exactly
};

/// One grasp's resistance to disturbances: its full GWS by qhull (once), the gauge of the GWS,
/// and per OWS vertex the largest gauge of its own OWS points (for Q_OWS and its argmin) and an
/// upper bound of the gauge over its whole cone (for pruning). Every query is const and
/// thread-safe. The cones object must outlive this one.
class DisturbanceResistance {
 public:
  /// Builds the GWS of `contacts` (normals normalized here) under cones.model(): with `gws` linf,
  /// the hull of the enumerated sums (linfGwsPoints(), at most kLinfEnumerationLimit points),
  /// so that every query below is of the L-infinity GWS.
  /// Numerical outcomes are statuses; invalid contacts, or an enumeration past the limit, throw
  /// InputError.
  DisturbanceResistance(const DisturbanceCones& cones, std::span<const Contact> contacts,
                        GwsNorm gws = GwsNorm::kL1);

  /// kOk (force closure), kNotForceClosure (origin not strictly inside the GWS, or rank < 6), or
  /// kNumericalFailure (qhull failed). The queries below require kOk.
  QualityStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  bool forceClosure() const { return status_ == QualityStatus::kOk; }
  std::size_t facetCount() const { return static_cast<std::size_t>(offsets_.size()); }
  const DisturbanceCones& cones() const { return cones_; }

  /// Q_OWS from the full hull (statement (1)).
  double qows() const;
  /// The OWS point attaining Q_OWS and its facet.
  LimitingDisturbance limiting() const;
  /// r(w) for a wrench with torque about the centre of mass divided by cones().torqueScale().
  double rayExit(const Wrench& scaled_wrench) const;
  /// I(u) for a unit direction u.
  DirectionResistance resistance(const Eigen::Vector3d& u) const;
  /// I(u) for every row (unit vectors), in parallel (TBB).
  std::vector<DirectionResistance> resistances(const Eigen::Ref<const Points3>& directions) const;
  /// The check at the OWS edge directions, exact: every (direction, vertex) pair that can attain
  /// the minimum is evaluated; the others are pruned by rigorous bounds (parallel, deterministic).
  OwsEdgeCheck owsEdgeCheck() const;

 private:
  void requireForceClosure(const char* what) const;
  /// max_j (n_j/o_j) . w_k(u) with the facet part of u precomputed: a = N_f u.
  double vertexGauge(int k, const Eigen::Vector3d& u, const Eigen::VectorXd& a) const;

  const DisturbanceCones& cones_;
  QualityStatus status_ = QualityStatus::kOk;
  std::string message_;
  // Scaled facet normals n_j / o_j, split into force and torque parts (column-major F x 3 each).
  Eigen::MatrixXd force_normals_, torque_normals_;
  Eigen::VectorXd offsets_;
  std::vector<double> own_gauge_;   // per vertex: max over its edges of g(w_k(f_kj))
  std::vector<int> own_edge_;       // the edge attaining it
  std::vector<double> cone_bound_;  // per vertex: >= max over its admitted u of g(w_k(u))
  std::vector<double> lipschitz_;   // per vertex: max_j |m_jk|, m_jk = n^f_j/o_j + n^t_j/o_j x r_k
};

/// Directions on an icosphere: the icosahedron subdivided `level` times (each triangle into 4,
/// midpoints projected on the unit sphere), 10 * 4^level + 2 directions and 20 * 4^level
/// triangles, counter-clockwise seen from outside. The set is mapped to itself exactly by the
/// three coordinate-plane mirrors (and so by the point reflection and the half-turns about the
/// axes); it has no 90-degree symmetry.
struct IcosphereDirections {
  int level = 0;
  Points3 directions;
  Triangles triangles;
};

/// The direction counts icosphereDirections can make: 12, 42, 162, 642, 2562, 10242, 40962.
std::span<const std::size_t> icosphereDirectionCounts();
/// The level with exactly `count` directions.
/// @throws InputError listing the valid counts otherwise.
int icosphereLevel(std::size_t count);
/// @throws InputError for a level outside [0, 6].
IcosphereDirections icosphereDirections(int level);

/// The star-shaped surface I(u) u over an icosphere.
struct DisturbanceSurface {
  IcosphereDirections sphere;
  std::vector<DirectionResistance> values;  ///< one per direction
  std::size_t unadmitted = 0;               ///< directions no vertex admits (I undefined)
  std::size_t unbounded = 0;                ///< directions with I = +inf (0 for a bounded GWS)
  /// Triangles whose three directions have a finite I: the surface drawn and summed.
  std::vector<int> complete_triangles;
  /// Sum over the complete triangles of det(p_a, p_b, p_c) / 6, p = I(u) u (signed tetrahedra from
  /// the origin): the enclosed volume when every triangle is complete.
  double volume = 0.0;
  bool closed() const { return complete_triangles.size() == static_cast<std::size_t>(sphere.triangles.rows()); }
  int min_direction = -1;  ///< direction of the smallest finite I (smallest index on ties)
  int max_direction = -1;  ///< direction of the largest finite I
};

/// Evaluates I over the icosphere (in parallel). Requires a force-closure grasp.
/// @throws InputError when resistance.status() is not kOk.
DisturbanceSurface disturbanceSurface(const DisturbanceResistance& resistance, IcosphereDirections sphere);

}  // namespace graspq
