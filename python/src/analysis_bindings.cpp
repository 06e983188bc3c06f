// Planning, disturbance surfaces, rankings and the surface locator: what `graspq plan`,
// `graspq surface` and `graspq compare` compute, with the same options and the same JSON.
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <thread>

#include "bindings.h"
#include "evaluation.h"
#include "graspq/grasp/quality_record.h"
#include "graspq/grasp/surface_analysis.h"
#include "graspq/mesh/closest_point.h"
#include "graspq/metrics/disturbance_surface.h"
#include "graspq/metrics/ranking.h"
#include "graspq/planning/plan.h"

namespace graspq::python {
namespace {

using Clock = std::chrono::steady_clock;
using PyObjectClass = py::class_<PyGraspedObject, std::shared_ptr<PyGraspedObject>>;

// ---- planning ------------------------------------------------------------------------------

/// A grasp of the ranking with its `graspq plan` record.
struct PlannedRecord {
  std::size_t rank = 0;
  std::size_t candidate = 0;
  GraspSpec grasp;        ///< id "candidate-<index>", the plan's friction and cone edges
  QualityResult quality;  ///< the `support` evaluation (q1 and qows)
  nlohmann::ordered_json record;  ///< planRecord(): a line of `graspq plan`'s output
};

struct PyPlanResult {
  PlanResult result;
  std::vector<PlannedRecord> ranking;
};

PyPlanResult makePlanResult(PlanResult result, const PlanOptions& options) {
  PyPlanResult out;
  const FrictionModel friction = candidateFriction(options);  // soft for jaw grasps
  const EvaluationOptions evaluation = planEvaluationOptions(friction, options.ows_model, options.metric, options.gws);
  for (std::size_t r = 0; r < result.ranking.size(); ++r) {
    const PlannedGrasp& planned = result.ranking[r];
    PlannedRecord record;
    record.rank = r + 1;
    record.candidate = planned.candidate;
    record.record = planRecord(planned, record.rank, options);
    record.grasp.id = record.record["id"].get<std::string>();
    if (planned.jaw) {  // a jaw grasp: its jaw and model, as the record's line
      record.grasp.jaw = planned.jaw;
      record.grasp.contact_model = friction.contact;
      record.grasp.torsional_friction = friction.torsional_friction;
    } else {
      record.grasp.contacts = planned.contacts;
    }
    record.grasp.friction = options.friction.friction;
    record.grasp.cone_edges = options.friction.cone_edges;
    if (!planned.jaw && friction.contact != ContactModel::kHard) record.grasp.contact_model = friction.contact;
    if (!planned.jaw && friction.contact == ContactModel::kSoft) record.grasp.torsional_friction = friction.torsional_friction;
    GraspEvaluation& e = record.quality.evaluation;
    e.id = record.grasp.id;
    e.quality = planned.quality;
    e.model = friction;
    e.jaw = planned.jaw;
    e.ows_model = options.ows_model;
    e.time_us = planned.time_us;
    e.contacts = planned.contacts;
    record.quality.metrics = evaluation.metrics;
    out.ranking.push_back(std::move(record));
  }
  out.result = std::move(result);
  return out;
}

/// planGrasps on a worker thread while this one, without the GIL, wakes every 50 ms to let Python
/// see signals: Ctrl-C stops the planning as in `graspq plan` (the ranking so far is returned,
/// with stopped = True).
PlanResult planInterruptibly(const GraspedObject& object, const PlanOptions& options) {
  std::atomic<bool> stop{false};
  PlanResult result;
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  py::gil_scoped_release release;
  std::thread worker([&] {
    try {
      result = planGrasps(object, options, &stop);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard lock(mutex);
    done = true;
    finished.notify_all();
  });
  std::unique_lock lock(mutex);
  while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
    lock.unlock();
    {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {  // KeyboardInterrupt: stop cleanly, keep what was ranked
        PyErr_Clear();
        stop.store(true);
      }
    }
    lock.lock();
  }
  lock.unlock();
  worker.join();
  if (error) std::rethrow_exception(error);
  return result;
}

// ---- disturbance surfaces --------------------------------------------------------------------

/// One grasp's disturbance-force surface and the JSON `graspq surface` prints for it.
struct PySurface {
  nlohmann::ordered_json summary;
  bool force_closure = false;
  Points3 directions = Points3(0, 3);  ///< the icosphere's unit directions
  Eigen::VectorXd intensity;           ///< I(u) per direction; NaN where no vertex admits u
  Points3 points = Points3(0, 3);      ///< I(u) u per direction (NaN rows where I is not finite)
  Triangles triangles = Triangles(0, 3);         ///< the complete triangles (every corner finite)
  Triangles sphere_triangles = Triangles(0, 3);  ///< every icosphere triangle
  Eigen::VectorXi vertex;              ///< mesh vertex whose wrench attains I(u), -1 if none
  Eigen::VectorXi admitting;           ///< how many vertices admit u
};

/// What `graspq surface` does for one grasp (analyzeDisturbanceSurface), without the files.
PySurface computeSurface(const PyGraspedObject& o, GraspSpec grasp, std::size_t direction_count, double friction,
                         int cone_edges, const std::string& cone, double angular_tolerance,
                         const std::string& ows_model, const std::optional<std::string>& contact_model,
                         std::optional<double> torsional_friction, const std::string& gws) {
  SurfaceAnalysisOptions options;
  options.gws = parseGwsNorm(gws);
  options.directions = direction_count;
  options.disturbance.cone = parseAdmissibleCone(cone);
  options.disturbance.angular_tolerance = angular_tolerance;
  options.friction.friction = friction;
  options.friction.cone_edges = cone_edges;
  if (contact_model) {  // a named model applies to jaw grasps too, as `graspq surface --contact-model`
    options.friction.contact = parseContactModel(*contact_model);
    options.jaw_contact_model = options.friction.contact;
  }
  options.friction.torsional_friction = torsional_friction;
  const OwsModel model = parseOwsModel(ows_model);
  const SurfaceAnalysis analysis = analyzeDisturbanceSurface(o.object(), std::move(grasp), options);
  PySurface s;
  s.summary = surfaceReportInModel(surfaceReport(analysis, o.object(), o.source(), std::nullopt), o.object(),
                                   analysis.contacts, analysis.model, model, analysis.gws);
  if (!analysis.forceClosure()) return s;
  const DisturbanceSurface& surface = *analysis.surface;
  const DisturbanceCones& cones = o.object().disturbanceCones(analysis.model, analysis.options);
  const std::size_t n = surface.values.size();
  s.force_closure = true;
  s.directions = surface.sphere.directions;
  s.sphere_triangles = surface.sphere.triangles;
  s.intensity.resize(static_cast<Eigen::Index>(n));
  s.vertex.resize(static_cast<Eigen::Index>(n));
  s.admitting.resize(static_cast<Eigen::Index>(n));
  s.points.resize(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const DirectionResistance& r = surface.values[i];
    s.intensity[k] = r.intensity;
    s.vertex[k] = r.vertex >= 0 ? cones.meshVertex(r.vertex) : -1;
    s.admitting[k] = r.admitting;
    s.points.row(k) = std::isfinite(r.intensity) ? Eigen::RowVector3d(r.intensity * surface.sphere.directions.row(k))
                                                 : Eigen::RowVector3d::Constant(std::nan(""));
  }
  s.triangles.resize(static_cast<Eigen::Index>(surface.complete_triangles.size()), 3);
  for (std::size_t t = 0; t < surface.complete_triangles.size(); ++t) {
    s.triangles.row(static_cast<Eigen::Index>(t)) = surface.sphere.triangles.row(surface.complete_triangles[t]);
  }
  return s;
}

std::optional<double> surfaceQows(const PySurface& s) {
  return s.summary.contains("q_ows") ? std::optional<double>(s.summary["q_ows"].get<double>()) : std::nullopt;
}

py::array_t<bool> admittedMask(const PySurface& s) {
  py::array_t<bool> out(static_cast<py::ssize_t>(s.intensity.size()));
  auto view = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < s.intensity.size(); ++i) view(i) = std::isfinite(s.intensity[i]);
  return out;
}

/// numpy.ma.MaskedArray of `rows` (one row per direction; one column: a vector), masked (data
/// 0.0) where the direction is not admitted.
py::object maskedRows(const PySurface& s, Eigen::MatrixXd rows) {
  py::array_t<bool> admitted = admittedMask(s);
  const auto ok = admitted.unchecked<1>();
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    if (!ok(i)) rows.row(i).setZero();
  }
  py::module_ numpy = py::module_::import("numpy");
  py::object mask = numpy.attr("logical_not")(admitted);
  py::object data;
  if (rows.cols() == 1) {
    data = py::cast(Eigen::VectorXd(rows.col(0)));
  } else {
    data = py::cast(rows);
    mask = numpy.attr("repeat")(mask.attr("reshape")(-1, 1), rows.cols(), py::arg("axis") = 1);
  }
  return py::module_::import("numpy.ma").attr("MaskedArray")(data, py::arg("mask") = mask);
}

// ---- the surface locator ---------------------------------------------------------------------

py::tuple surfacePoints(const std::vector<SurfacePoint>& points, const std::vector<double>& distances) {
  const auto n = static_cast<Eigen::Index>(points.size());
  Points3 positions(n, 3), normals(n, 3);
  Eigen::VectorXd distance(n);
  Eigen::VectorXi triangle(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const SurfacePoint& p = points[static_cast<std::size_t>(i)];
    positions.row(i) = p.position;
    normals.row(i) = p.normal;
    triangle[i] = p.triangle;
    distance[i] = distances[static_cast<std::size_t>(i)];
  }
  return py::make_tuple(positions, normals, distance, triangle);
}

}  // namespace

void bindAnalysis(py::module_& m) {
  // ---- rankings (graspq compare)
  m.def(
      "_kendall_tau",  // graspq.kendall_tau wraps it in a KendallTau
      [](const std::vector<double>& x, const std::vector<double>& y) {
        const KendallTau tau = kendallTau(x, y);
        const nlohmann::ordered_json out = {
            {"n", tau.n},
            {"pairs", tau.pairs},
            {"ties_x", tau.ties_x},
            {"ties_y", tau.ties_y},
            {"ties_both", tau.ties_both},
            {"concordant", tau.concordant},
            {"discordant", tau.discordant},
            {"tau_b", std::isnan(tau.tau_b) ? nlohmann::json(nullptr) : nlohmann::json(tau.tau_b)}};
        return toPython(out);
      },
      py::arg("x"), py::arg("y"),
      "kendall_tau(x, y) -> dict\n\nKendall's tau-b of paired values with ties (Knight's O(n log n) algorithm): "
      "{'n', 'pairs', 'ties_x', 'ties_y', 'ties_both', 'concordant', 'discordant', 'tau_b'}; tau_b is None when "
      "n < 2 or a variable is constant. `graspq compare` ranks Q1 (x) against Q_OWS (y) with it.");
  m.def("descending_ranks", [](const std::vector<double>& values) { return descendingRanks(values); }, py::arg("values"),
        "descending_ranks(values) -> list[int]: competition ranks, 1 for the largest, ties share the smallest rank.");
  m.def(
      "_most_discordant_pairs",  // graspq.most_discordant_pairs wraps each in a DiscordantPair
      [](const std::vector<double>& x, const std::vector<double>& y, std::size_t count) {
        nlohmann::ordered_json out = nlohmann::ordered_json::array();
        for (const DiscordantPair& p : mostDiscordantPairs(x, y, count)) {
          out.push_back({{"preferred_by_x", p.preferred_by_x},
                         {"preferred_by_y", p.preferred_by_y},
                         {"log_ratio_x", p.log_ratio_x},
                         {"log_ratio_y", p.log_ratio_y},
                         {"discordance", p.discordance}});
        }
        return toPython(out);
      },
      py::arg("x"), py::arg("y"), py::arg("count") = 5,
      "most_discordant_pairs(x, y, count=5) -> list[dict]\n\nThe pairs of items two positive metrics order "
      "oppositely, largest discordance sqrt(ln(x_a/x_b) ln(y_b/y_a)) first: {'preferred_by_x', 'preferred_by_y', "
      "'log_ratio_x', 'log_ratio_y', 'discordance'} (indices into x and y).");
  m.def(
      "icosphere_directions",
      [](std::size_t count) {
        const IcosphereDirections sphere = icosphereDirections(icosphereLevel(count));
        return py::make_tuple(sphere.directions, sphere.triangles);
      },
      py::arg("count") = 2562,
      "icosphere_directions(count=2562) -> (directions, triangles): the force directions of the disturbance "
      "surface (count: 12, 42, 162, 642, 2562, 10242 or 40962).");

  // ---- planning (graspq plan)
  py::class_<PlannedRecord>(m, "PlannedGrasp", "A grasp of a plan's ranking: a line of `graspq plan`'s output.")
      .def_readonly("rank", &PlannedRecord::rank, "1 for the best")
      .def_readonly("candidate", &PlannedRecord::candidate, "the candidate's index (drawn from (seed, index) alone)")
      .def_readonly("grasp", &PlannedRecord::grasp, "the Grasp (id 'candidate-<index>'), to evaluate again")
      .def_readonly("quality", &PlannedRecord::quality, "its Quality by the support method (q1 and qows)")
      .def("to_dict", [](const PlannedRecord& r) { return toPython(r.record); },
           "The record `graspq plan` writes: the eval record plus 'rank', 'candidate' and 'contacts'.")
      .def("__repr__", [](const PlannedRecord& r) {
        return "PlannedGrasp(rank=" + std::to_string(r.rank) + ", id='" + r.grasp.id + "', q1=" +
               std::to_string(r.quality.quality().q1) + ", qows=" + std::to_string(r.quality.quality().qows) + ")";
      });

  py::class_<PyPlanResult>(m, "PlanResult", "What a planning run found and did (the counts `graspq plan` prints).")
      .def_readonly("ranking", &PyPlanResult::ranking, "at most `top` force-closure grasps, best first")
      .def_property_readonly("candidates", [](const PyPlanResult& r) { return r.result.candidates; }, "candidates drawn")
      .def_property_readonly("evaluated", [](const PyPlanResult& r) { return r.result.evaluated; }, "candidates evaluated (the others were rejected before evaluation)")
      .def_property_readonly("force_closure", [](const PyPlanResult& r) { return r.result.force_closure; }, "evaluated candidates that are force closure")
      .def_property_readonly("not_force_closure", [](const PyPlanResult& r) { return r.result.not_force_closure; }, "evaluated candidates that are not force closure")
      .def_property_readonly("failed", [](const PyPlanResult& r) { return r.result.failed; }, "evaluated candidates with status numerical_failure or degenerate_input")
      .def_property_readonly("rejected_too_close", [](const PyPlanResult& r) { return r.result.rejected_too_close; }, "candidates rejected: two contacts closer than min_separation")
      .def_property_readonly("rejected_ray_missed", [](const PyPlanResult& r) { return r.result.rejected_ray_missed; }, "antipodal candidates rejected: the ray left the object nowhere")
      .def_property_readonly("rejected_jaws", [](const PyPlanResult& r) { return r.result.rejected_jaws; }, "jaw candidates rejected: their jaws missed the object or could not close on it")
      .def_property_readonly("stopped", [](const PyPlanResult& r) { return r.result.stopped; },
                             "True when Ctrl-C ended the run early (the ranking is of what was evaluated)")
      .def_property_readonly("seconds", [](const PyPlanResult& r) { return r.result.seconds; },
                             "wall time of the parallel loop (object set-up excluded)")
      .def_property_readonly("threads", [](const PyPlanResult& r) { return r.result.threads; }, "worker threads used")
      .def("records", [](const PyPlanResult& r) {
        py::list out;
        for (const PlannedRecord& record : r.ranking) out.append(toPython(record.record));
        return out;
      }, "The ranking as `graspq plan`'s records (dicts), best first.")
      .def("__len__", [](const PyPlanResult& r) { return r.ranking.size(); })
      .def("__repr__", [](const PyPlanResult& r) {
        return "PlanResult(" + std::to_string(r.ranking.size()) + " grasps ranked of " +
               std::to_string(r.result.candidates) + " candidates, " + std::to_string(r.result.force_closure) +
               " force closure)";
      });

  // ---- disturbance surfaces (graspq surface)
  py::class_<PySurface>(m, "DisturbanceSurface",
                        "The disturbance-force surface I(u) u of a grasp over an icosphere of force directions u "
                        "(Figs. 7 and 8 of Liu and Carpin's OWS paper, CASE 2015), with the JSON `graspq surface` prints.")
      .def_readonly("force_closure", &PySurface::force_closure, "True when the grasp is force closure (only then is there a surface)")
      .def_property_readonly("status", [](const PySurface& s) { return s.summary["status"].get<std::string>(); }, "the support method's status of the grasp: 'ok', 'not_force_closure', ...")
      .def_property_readonly("message", [](const PySurface& s) {
        return s.summary.contains("message") ? std::optional<std::string>(s.summary["message"].get<std::string>())
                                             : std::nullopt;
      }, "detail for a status other than ok (None when there is none)")
      .def_property_readonly("volume", [](const PySurface& s) {
        return s.summary.contains("volume") ? std::optional<double>(s.summary["volume"].get<double>()) : std::nullopt;
      }, "the enclosed volume (the larger, the more robust the grasp); None unless force closure")
      .def_property_readonly("qows", [](const PySurface& s) { return surfaceQows(s); },
                             "Q_OWS of the grasp (the minimum of I over the OWS edge directions); None unless "
                             "force closure")
      .def_property_readonly("q_ows", [](const PySurface& s) {
        if (PyErr_WarnEx(PyExc_DeprecationWarning,
                         "DisturbanceSurface.q_ows is deprecated: use .qows (the name of Quality.qows)", 1) != 0) {
          throw py::error_already_set();
        }
        return surfaceQows(s);
      }, "deprecated alias of qows (kept for one release)")
      .def_readonly("directions", &PySurface::directions, "the unit force directions u (N x 3)")
      .def_property_readonly("admitted", [](const PySurface& s) { return admittedMask(s); },
                             "(N,) bool: True where some mesh vertex's friction cone admits the direction u. "
                             "Elsewhere no surface force pushes along u and I(u) is undefined.")
      .def_property_readonly("intensity", [](const PySurface& s) {
        return maskedRows(s, Eigen::MatrixXd(s.intensity));
      }, "(N,) numpy.ma.MaskedArray of I(u) (force units of the OWS: unit contact forces), masked where "
         "not admitted (the data there is 0.0, never NaN): .min(), .max(), .mean() ignore those directions. "
         ".filled(numpy.nan) gives the old NaN form.")
      .def_property_readonly("points", [](const PySurface& s) { return maskedRows(s, Eigen::MatrixXd(s.points)); },
                             "(N, 3) numpy.ma.MaskedArray of I(u) u, rows masked where u is not admitted (data 0)")
      .def_readonly("triangles", &PySurface::triangles,
                    "(T, 3) int32: the triangles whose three corners are admitted (into points)")
      .def_readonly("sphere_triangles", &PySurface::sphere_triangles, "(F, 3) int32: every icosphere triangle")
      .def_readonly("vertex", &PySurface::vertex, "(N,) int32: the mesh vertex whose wrench attains I(u) (-1 if none)")
      .def_readonly("admitting", &PySurface::admitting, "(N,) int32: how many vertices admit u")
      .def("__repr__", [](const PySurface& s) {
        return "DisturbanceSurface(status='" + s.summary["status"].get<std::string>() + "', " +
               std::to_string(s.intensity.size()) + " directions)";
      })
      .def("to_dict", [](const PySurface& s) { return toPython(s.summary); },
           "The JSON `graspq surface` prints ('ply' is None: no file is written here).");

  PyObjectClass cls = py::reinterpret_borrow<PyObjectClass>(m.attr("GraspedObject"));
  cls.def(
      "closest_points",
      [](const PyGraspedObject& o, const py::handle& points) {
        const Points3 queries = toPoints3(points, "points");
        std::vector<SurfacePoint> found;
        std::vector<double> distances;
        {
          py::gil_scoped_release release;
          const SurfaceLocator& locator = o.object().surfaceLocator();
          for (Eigen::Index i = 0; i < queries.rows(); ++i) {
            const ClosestPoint c = locator.closest(queries.row(i).transpose());
            found.push_back(c.point);
            distances.push_back(c.distance);
          }
        }
        return surfacePoints(found, distances);
      },
      py::arg("points"),
      "closest_points(points) -> (positions, normals, distances, triangles)\n\nThe closest surface point to each "
      "row of `points` (N x 3), its triangle's outward unit normal, the distance and the triangle (a CGAL AABB "
      "tree, built once). This is how a contact without a normal is snapped.");
  cls.def(
      "ray_hits",
      [](const PyGraspedObject& o, const py::handle& origin, const py::handle& direction, double min_distance) {
        const Eigen::Vector3d from = toVector3(origin, "origin"), along = toVector3(direction, "direction");
        std::vector<SurfacePoint> found;
        std::vector<double> distances;
        {
          py::gil_scoped_release release;
          for (const RayHit& hit : o.object().surfaceLocator().rayHits(from, along, min_distance)) {
            found.push_back(hit.point);
            distances.push_back(hit.distance);
          }
        }
        return surfacePoints(found, distances);
      },
      py::arg("origin"), py::arg("direction"), py::arg("min_distance") = 0.0,
      "ray_hits(origin, direction, min_distance=0.0) -> (positions, normals, distances, triangles): every "
      "crossing of the ray with the surface beyond min_distance, nearest first.");
  cls.def(
      "plan",
      [](const PyGraspedObject& o, int contacts, std::size_t samples, std::size_t top, const std::string& metric,
         std::uint64_t seed, std::optional<int> threads, double min_separation, const std::string& sampler,
         double friction, int cone_edges, const std::string& ows_model, const std::string& gripper,
         std::optional<double> max_width, const std::optional<std::string>& contact_model,
         std::optional<double> torsional_friction, const std::string& gws) {
        PlanOptions options;
        options.gripper = parseGripper(gripper);
        options.contacts = contacts;
        if (options.gripper == Gripper::kJaw) {
          if (!max_width) throw InputError("gripper 'jaw' needs max_width");
          options.max_width = *max_width;
          options.sampler = ContactSampler::kAntipodal;  // as `graspq plan --gripper jaw`
        }
        options.samples = samples;
        options.top = top;
        options.metric = parseRankingMetric(metric);
        options.seed = seed;
        options.threads = threads.value_or(0);
        options.min_separation = min_separation;
        if (options.gripper == Gripper::kContacts) options.sampler = parseContactSampler(sampler);
        options.friction.friction = friction;
        options.friction.cone_edges = cone_edges;
        options.friction.contact = parseContactModel(contact_model.value_or("hard"));
        if (contact_model) options.jaw_contact_model = options.friction.contact;  // named: jaws too
        // gamma in every record and PlannedGrasp, as `graspq plan` writes it.
        options.friction.torsional_friction = torsional_friction;
        options.friction = withTorsionalFriction(options.friction, o.object().properties().rho);
        options.ows_model = parseOwsModel(ows_model);
        options.gws = parseGwsNorm(gws);
        validatePlanOptions(options);
        return makePlanResult(planInterruptibly(o.object(), options), options);
      },
      py::arg("contacts"), py::kw_only(), py::arg("samples") = 1000, py::arg("top") = 10, py::arg("metric") = "qows",
      py::arg("seed") = 1, py::arg("threads") = py::none(), py::arg("min_separation") = 0.0,
      py::arg("sampler") = "uniform", py::arg("friction") = 0.5, py::arg("cone_edges") = 8,
      py::arg("ows_model") = "vertex", py::arg("gripper") = "contacts", py::arg("max_width") = py::none(),
      py::arg("contact_model") = py::none(), py::arg("torsional_friction") = py::none(),
      py::arg("gws") = "l1",
      "plan(contacts, *, samples=1000, top=10, metric='qows', seed=1, threads=None, min_separation=0.0, "
      "sampler='uniform', friction=0.5, cone_edges=8, ows_model='vertex', gripper='contacts', max_width=None, "
      "contact_model=None, torsional_friction=None, gws='l1') -> PlanResult\n\n"
      "`graspq plan`: draws `samples` candidate grasps of `contacts` contacts (sampler 'uniform' by area, or "
      "'antipodal' for 2 or 3 contacts), evaluates them in parallel with the support method (GIL released; "
      "threads None: every core), and keeps the best `top` force-closure grasps by 'qows', 'q1', 'msv', 'isotropy' or 'volume'. Candidate i "
      "depends on (seed, i) only, so results do not depend on threads. Ctrl-C stops early and returns the "
      "ranking so far (stopped=True). ows_model: the OWS of Q_OWS, 'vertex' or 'face' (as evaluate()). "
      "gripper='jaw' (contacts=2, max_width required): parallel-jaw grasps around antipodal pairs, soft contacts, "
      "as `graspq plan --gripper jaw` (docs/planning.md); each PlannedGrasp.grasp is then a jaw grasp. "
      "contact_model, torsional_friction: as evaluate() (None: hard, soft for jaws; soft: a two-contact pinch can "
      "be force closure). gws: 'l1' or 'linf' (GraspIt!'s L-infinity GWS), as evaluate(); the records then say "
      "\"gws\": \"linf\".");
  cls.def(
      "disturbance_surface",
      [](const PyGraspedObject& o, const py::handle& grasp, const py::handle& normals, std::size_t directions,
         double friction, int cone_edges, const std::string& cone, double angular_tolerance,
         const std::string& ows_model, const std::optional<std::string>& contact_model, std::optional<double> torsional_friction,
         const std::string& gws) {
        GraspSpec spec = graspArgument(grasp, normals, "");
        if (spec.id.empty()) spec.id = "grasp";
        validateGrasp(spec, "grasp " + spec.id);
        py::gil_scoped_release release;
        return computeSurface(o, std::move(spec), directions, friction, cone_edges, cone, angular_tolerance, ows_model,
                              contact_model, torsional_friction, gws);
      },
      py::arg("grasp"), py::arg("normals") = py::none(), py::kw_only(), py::arg("directions") = 2562,
      py::arg("friction") = 0.5, py::arg("cone_edges") = 8, py::arg("cone") = "polyhedral",
      py::arg("angular_tolerance") = 1e-9, py::arg("ows_model") = "vertex", py::arg("contact_model") = py::none(),
      py::arg("torsional_friction") = py::none(), py::arg("gws") = "l1",
      "disturbance_surface(grasp, normals=None, *, directions=2562, friction=0.5, cone_edges=8, cone='polyhedral', "
      "angular_tolerance=1e-9, ows_model='vertex', contact_model=None, torsional_friction=None, gws='l1') -> "
      "DisturbanceSurface\n\n"
      "`graspq surface`: for every force direction u of an icosphere, I(u) = the largest intensity t such that "
      "the force t u, applied at any mesh vertex whose friction cone ('polyhedral': its d edges; 'circular': the "
      "Coulomb cone) contains u, is resisted by the grasp; the surface I(u) u, its volume, its extremes, and the "
      "check that at the OWS edge directions min I equals Q_OWS (ows_edge_check). `grasp` is a Grasp or contact "
      "positions (with `normals`). A grasp that is not force closure gives status 'not_force_closure' and no "
      "surface. contact_model, torsional_friction: the grasp's contacts, as evaluate() (None: hard, soft for jaw "
      "grasps; a Grasp's or contact's own overrides). ows_model='face': q_ows is the face model's (as evaluate(ows_model='face')); the surface and its "
      "check are of the vertex cones. gws='linf': the surface, its check, q1 and q_ows are of GraspIt!'s L-infinity "
      "GWS (the hull of the enumerated sums, at most 200,000 points), as `graspq surface --gws linf`.");
  cls.def(
      "limiting_disturbance",
      [](const PyGraspedObject& o, const py::handle& grasp, const py::handle& normals, double friction,
         int cone_edges, const std::optional<std::string>& contact_model, std::optional<double> torsional_friction,
         const std::string& gws) -> py::object {
        const GwsNorm norm = parseGwsNorm(gws);
        GraspSpec spec = graspArgument(grasp, normals, "");
        validateGrasp(spec, "grasp " + spec.id);
        EvaluationOptions defaults;
        defaults.friction.friction = friction;
        defaults.friction.cone_edges = cone_edges;
        if (contact_model) {  // named: jaw grasps too, as `graspq compare --contact-model`
          defaults.friction.contact = parseContactModel(*contact_model);
          defaults.jaw_contact_model = defaults.friction.contact;
        }
        defaults.friction.torsional_friction = torsional_friction;
        const FrictionModel model = resolveGraspOptions(spec, defaults, o.object()).friction;
        validateFrictionModel(model);
        nlohmann::ordered_json out;
        {
          py::gil_scoped_release release;
          snapGrasp(spec, o.object());
          const DisturbanceResistance resistance(o.object().disturbanceCones(model, DisturbanceOptions{}), spec.contacts,
                                                 norm);
          if (resistance.forceClosure()) out = limitingDisturbanceJson(resistance.limiting());
        }
        return out.is_null() ? py::object(py::none()) : toPython(out);
      },
      py::arg("grasp"), py::arg("normals") = py::none(), py::kw_only(), py::arg("friction") = 0.5,
      py::arg("cone_edges") = 8, py::arg("contact_model") = py::none(),
      py::arg("torsional_friction") = py::none(), py::arg("gws") = "l1",
      "limiting_disturbance(grasp, normals=None, *, friction=0.5, cone_edges=8, contact_model=None, "
      "torsional_friction=None, gws='l1') -> dict | None\n\n"
      "The disturbance that limits Q_OWS (Fig. 6 of Liu and Carpin's OWS paper, CASE 2015), as `graspq compare` reports it: every unit "
      "disturbance force (any vertex, any cone edge) is resisted up to intensity Q_OWS, and this one, at "
      "'position' along 'direction', reaches the GWS boundary exactly there: {'intensity', 'vertex', 'position', "
      "'direction', 'force', 'torque', 'facet_offset'}. None unless force closure. gws='linf': of GraspIt!'s "
      "L-infinity GWS, as `graspq compare --gws linf`.");
}

}  // namespace graspq::python
