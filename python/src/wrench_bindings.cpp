// Friction cones, wrench point sets, full hulls, the OWS ellipsoid and the object wrench space.
#include "bindings.h"
#include "graspq/hull/convex_hull_names.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/metrics/ellipsoid.h"
#include "graspq/wrench/object_wrench_space.h"

namespace graspq::python {
namespace {

/// Rows of `directions` (N x 6, or one 6-vector) as unnormalized query directions.
Eigen::VectorXd indexedSupport(const ObjectWrenchSpace& ows, const WrenchPoints& directions) {
  const SupportQueries& index = ows.supportIndex();
  Eigen::VectorXd h(directions.rows());
  for (Eigen::Index i = 0; i < directions.rows(); ++i) h[i] = index.support(directions.row(i).transpose());
  return h;
}

}  // namespace

void bindWrench(py::module_& m) {
  m.def(
      "friction_cone_edges",
      [](const py::handle& normal, double friction, int cone_edges, const std::string& cone_convention) {
        const Eigen::Vector3d n = toVector3(normal, "normal");
        if (!n.allFinite() || n.norm() < 1e-12) throw InputError("normal must be finite and non-zero");
        return Points3(frictionConeEdges(n.normalized(), makeFrictionModel(friction, cone_edges, cone_convention)));
      },
      py::arg("normal"), py::arg("friction") = 0.5, py::arg("cone_edges") = 8, py::arg("cone_convention") = "unit-edges",
      "friction_cone_edges(normal, friction=0.5, cone_edges=8, cone_convention='unit-edges') -> (d, 3) array\n\n"
      "The d edge forces of the linearized Coulomb cone at a contact with outward normal `normal` "
      "(normalized here): axis u = -n, f_j = normalize(u + mu (cos th_j t1 + sin th_j t2)), "
      "th_j = 2 pi j / d (docs/design.md section 1). 'unit-normal' leaves them unnormalized (GraspIt!).");

  m.def(
      "tangent_basis",
      [](const py::handle& axis) {
        const Eigen::Vector3d u = toVector3(axis, "axis");
        Eigen::Vector3d t1, t2;
        tangentBasis(u, t1, t2);
        return py::make_tuple(Eigen::Vector3d(t1), Eigen::Vector3d(t2));
      },
      py::arg("axis"), "tangent_basis(axis) -> (t1, t2): docs/design.md's tangent basis of a unit cone axis.");

  m.def(
      "grasp_wrench_points",
      [](const py::handle& positions, const py::handle& normals, const py::handle& center, double friction,
         int cone_edges, const std::string& cone_convention, double torque_scale) {
        const std::vector<Contact> contacts = toContacts(positions, normals);
        for (std::size_t i = 0; i < contacts.size(); ++i) validateContact(contacts[i], "contact " + std::to_string(i));
        if (!(std::isfinite(torque_scale) && torque_scale > 0.0)) throw InputError("torque scale must be finite and > 0");
        return graspWrenchPoints(contacts, toVector3(center, "center"),
                                 makeFrictionModel(friction, cone_edges, cone_convention), torque_scale);
      },
      py::arg("positions"), py::arg("normals"), py::arg("center"), py::arg("friction") = 0.5, py::arg("cone_edges") = 8,
      py::arg("cone_convention") = "unit-edges", py::arg("torque_scale") = 1.0,
      "grasp_wrench_points(positions, normals, center, friction=0.5, cone_edges=8, "
      "cone_convention='unit-edges', torque_scale=1.0) -> (n*d, 6) array\n\n"
      "The GWS points of a grasp: for each contact i and cone edge j (row i*d + j) the wrench "
      "[f ; (p - center) x f / torque_scale]. Use GraspedObject.properties.center_of_mass and .rho "
      "for the Q1 convention.");

  py::class_<ConvexHull>(m, "ConvexHull", "The facets of a full 6-D hull by qhull: normals[j] . x <= offsets[j] inside.")
      .def_property_readonly("status", [](const ConvexHull& h) { return std::string(toString(h.status)); },
                             "'ok', 'rank_deficient' or 'qhull_error' (graspq.HullStatus)")
      .def_readonly("message", &ConvexHull::message, "why, when status is not ok (qhull's text); empty otherwise")
      .def_readonly("options", &ConvexHull::options, "the qhull options actually used")
      .def_readonly("rank", &ConvexHull::rank, "numerical affine rank of the points (6 for a full hull)")
      .def_readonly("normals", &ConvexHull::normals, "F x 6 unit outward facet normals")
      .def_readonly("offsets", &ConvexHull::offsets, "F facet offsets")
      .def_readonly("vertices", &ConvexHull::vertices, "indices of the hull's vertices (when asked for)")
      .def("__len__", &ConvexHull::facetCount);

  m.def(
      "convex_hull",
      [](const py::handle& points, const std::string& qhull_options, double rank_tolerance, bool want_vertices) {
        const WrenchPoints p = toWrenchPoints(points, "points");
        if (!p.allFinite()) throw InputError("points must be finite");
        ConvexHullOptions options;
        options.qhull_options = qhull_options;
        options.rank_tolerance = rank_tolerance;
        options.want_vertices = want_vertices;
        py::gil_scoped_release release;
        return convexHull6(p, options);
      },
      py::arg("points"), py::arg("qhull_options") = "Qt", py::arg("rank_tolerance") = 1e-10,
      py::arg("want_vertices") = false,
      "convex_hull(points, qhull_options='Qt', rank_tolerance=1e-10, want_vertices=False) -> ConvexHull\n\n"
      "The full convex hull of N x 6 points by qhull (the reference method's hull). Numerical trouble "
      "is a status, never an exception.");

  m.def(
      "support_function",
      [](const py::handle& points, const py::handle& directions) {
        const WrenchPoints p = toWrenchPoints(points, "points");
        const WrenchPoints n = toWrenchPoints(directions, "directions");
        py::gil_scoped_release release;
        return Eigen::VectorXd(supportFunction(p, n));
      },
      py::arg("points"), py::arg("directions"),
      "support_function(points, directions) -> array\n\nh(n) = max_v v . n over the rows v of `points`, "
      "for each row n of `directions` (a plain scan).");

  py::class_<OriginEllipsoid>(m, "Ellipsoid",
                              "An origin-centred ellipsoid E = {x : x^T A x <= 1} enclosing a point set (Borst et al.).")
      .def_property_readonly("status", [](const OriginEllipsoid& e) { return std::string(toString(e.status)); },
                             "'converged', 'iteration_limit', 'rank_deficient' or 'numerical_failure' "
                             "(graspq.EllipsoidStatus)")
      .def_readonly("message", &OriginEllipsoid::message, "why, when the status is not converged; empty otherwise")
      .def_readonly("rank", &OriginEllipsoid::rank, "numerical rank of the points")
      .def_readonly("shape", &OriginEllipsoid::shape, "A (6 x 6)")
      .def_readonly("shape_inverse", &OriginEllipsoid::shape_inverse, "A^-1 (6 x 6)")
      .def_readonly("log_det_shape", &OriginEllipsoid::log_det_shape, "ln det A")
      .def_readonly("log_volume", &OriginEllipsoid::log_volume, "ln of the ellipsoid's 6-D volume")
      .def_readonly("volume_ratio_bound", &OriginEllipsoid::volume_ratio_bound,
                    "certified bound on vol(E) / vol(minimum-volume ellipsoid)")
      .def_readonly("max_mahalanobis", &OriginEllipsoid::max_mahalanobis, "max over the points of x^T A x (<= 1 up to rounding: E encloses them)")
      .def_readonly("iterations", &OriginEllipsoid::iterations, "Wolfe-Atwood iterations run")
      .def_readonly("newton_steps", &OriginEllipsoid::newton_steps, "Newton steps taken")
      .def_readonly("support", &OriginEllipsoid::support, "indices of the points with positive weight")
      .def_readonly("weights", &OriginEllipsoid::weights, "the weights of the points in `support` (they sum to 1)")
      .def_property_readonly("valid", &OriginEllipsoid::valid, "True when shape is defined (converged or iteration_limit)")
      .def(
          "support_function",
          [](const OriginEllipsoid& e, const py::handle& directions) {
            return Eigen::VectorXd(ellipsoidSupportFunction(e, toWrenchPoints(directions, "directions")));
          },
          py::arg("directions"), "h_E(n) = sqrt(n^T A^-1 n) for each row n of `directions`.");

  m.def(
      "minimum_volume_enclosing_ellipsoid",
      [](const py::handle& points, double epsilon, long max_iterations) {
        const WrenchPoints p = toWrenchPoints(points, "points");
        EllipsoidOptions options;
        options.epsilon = epsilon;
        options.max_iterations = max_iterations;
        py::gil_scoped_release release;
        return minimumVolumeEnclosingEllipsoid(p, options);
      },
      py::arg("points"), py::arg("epsilon") = 1e-7, py::arg("max_iterations") = 1'000'000,
      "minimum_volume_enclosing_ellipsoid(points, epsilon=1e-7, max_iterations=1000000) -> Ellipsoid\n\n"
      "The minimum-volume origin-centred ellipsoid enclosing N x 6 points (Wolfe-Atwood with Newton "
      "steps), as the ellipsoid-* methods use for the OWS.");

  py::class_<ObjectWrenchSpace>(m, "ObjectWrenchSpace",
                                "The object wrench space of an object under one friction model (built once, cached "
                                "by its GraspedObject), with its support index, enclosing ellipsoid and CH(OWS) "
                                "vertices, each built on first use.")
      .def(py::init([](const py::handle& points) {
             return std::make_unique<ObjectWrenchSpace>(toWrenchPoints(points, "points"));
           }),
           py::arg("points"), "ObjectWrenchSpace(points): any N x 6 point set as a disturbance set.")
      .def_property_readonly(
          "points", [](const ObjectWrenchSpace& ows) -> const WrenchPoints& { return ows.points(); },
          py::return_value_policy::reference_internal,
          "the m*d x 6 OWS points (torques divided by the torque scale), a read-only view")
      .def("__len__", [](const ObjectWrenchSpace& ows) { return ows.points().rows(); })
      .def_property_readonly("empty", &ObjectWrenchSpace::empty, "True when the OWS has no points (no vertex with a usable normal)")
      .def(
          "build_support_index",
          [](const ObjectWrenchSpace& ows) {
            py::gil_scoped_release release;
            return ows.supportIndex().memoryBytes();
          },
          "Builds the support index (method 'support') now, if not built yet; returns its size in bytes.")
      .def(
          "support",
          [](const ObjectWrenchSpace& ows, const py::handle& directions) {
            const WrenchPoints n = toWrenchPoints(directions, "directions");
            py::gil_scoped_release release;
            return indexedSupport(ows, n);
          },
          py::arg("directions"),
          "support(directions) -> array: h(n) = max_v v . n over the OWS points, exactly, by the support index.")
      .def(
          "enclosing_ellipsoid",
          [](const ObjectWrenchSpace& ows) -> const OriginEllipsoid& {
            py::gil_scoped_release release;
            return ows.enclosingEllipsoid();
          },
          py::return_value_policy::reference_internal,
          "The minimum-volume origin-centred ellipsoid enclosing the OWS (methods ellipsoid-*), built once.")
      .def(
          "hull_vertices",
          [](const ObjectWrenchSpace& ows, std::size_t memory_budget_mib) {
            std::vector<int> indices;
            {
              py::gil_scoped_release release;
              const OwsHullVertices& hull = ows.hullVertices(memory_budget_mib << 20);
              if (!hull.ok()) throw InputError("CH(OWS) by qhull failed: " + hull.message);
              indices = hull.indices;
            }
            return indices;
          },
          py::arg("memory_budget_mib") = 8192,
          "V(CH(OWS)) by qhull as point indices (method paper with ows_vertices='hull'). Raises InputError "
          "when the estimate exceeds the budget, or with qhull's message when qhull cannot build it (the "
          "method 'paper' reports that as status 'numerical_failure').")
      .def_static(
          "estimate_hull",
          [](std::size_t points) {
            const OwsHullEstimate e = ObjectWrenchSpace::estimateHull(points);
            py::dict out;
            out["points"] = e.points;
            out["facets"] = e.facets;
            out["bytes"] = e.bytes;
            return out;
          },
          py::arg("points"), "qhull's estimated facets and memory for CH(OWS) of that many points.")
      .def("__repr__", [](const ObjectWrenchSpace& ows) {
        return "ObjectWrenchSpace(" + std::to_string(ows.points().rows()) + " points)";
      });
}

}  // namespace graspq::python
