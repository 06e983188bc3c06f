// Grasp evaluation: graspq.Grasp, graspq.Quality (the CLI's record), graspq.GraspedObject with
// evaluate / evaluate_batch (GIL released, TBB in parallel), grasp and task wrench files, surface
// sampling, and the metrics on raw wrench point sets.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <exception>
#include <filesystem>
#include <memory>
#include <random>
#include <set>
#include <sstream>

#include "bindings.h"
#include "evaluation.h"
#include "graspq/grasp/robust.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/quality_record.h"
#include "graspq/grasp/jaw.h"
#include "graspq/grasp/task_wrench_file.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/surface_sampling.h"
#include "graspq/metrics/brute_force.h"
#include "graspq/metrics/paper_method.h"
#include "graspq/metrics/support_method.h"

namespace graspq::python {
namespace {

using Clock = std::chrono::steady_clock;

double microsecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

MetricSelection parseMetricNames(const py::handle& metrics) {
  if (py::isinstance<py::str>(metrics)) return parseMetricList(metrics.cast<std::string>());
  MetricSelection selection = MetricSelection::none();
  for (const py::handle item : metrics) selection.set(parseMetric(py::str(item).cast<std::string>()));
  return selection;
}

std::shared_ptr<const WrenchPoints> taskWrenches(const py::handle& value) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    return std::make_shared<const WrenchPoints>(readTaskWrenchFile(value.cast<std::filesystem::path>()));
  }
  WrenchPoints points = toWrenchPoints(value, "task_wrenches");
  if (!points.allFinite()) throw InputError("task_wrenches must be finite");
  return std::make_shared<const WrenchPoints>(std::move(points));
}

/// The contacts of evaluate(positions, normals): normals None means every contact is to be snapped.
/// Validation is GraspedObject::evaluate's (the library's messages, "contact i: ...").
GraspSpec toContactsOnly(const py::handle& positions, const py::handle& normals, const std::string& id) {
  GraspSpec grasp;
  grasp.id = id;
  if (!normals.is_none()) {
    grasp.contacts = toContacts(positions, normals);
    return grasp;
  }
  const Points3 p = toPoints3(positions, "positions");
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    grasp.contacts.push_back(Contact{p.row(i).transpose(), Eigen::Vector3d::Zero()});
    grasp.contacts_without_normal.push_back(static_cast<std::size_t>(i));
  }
  return grasp;
}

/// One grasp as the batch evaluation sees it: a Grasp, a (positions, normals) pair or a dict in
/// the grasp-file format.
GraspSpec toGraspSpec(const py::handle& item, std::size_t index) {
  if (py::isinstance<GraspSpec>(item)) return item.cast<GraspSpec>();
  const std::string where = "grasps[" + std::to_string(index) + "]";
  if (py::isinstance<py::dict>(item)) return parseGrasp(toJson(item), where, std::to_string(index));
  if (py::isinstance<py::tuple>(item) || py::isinstance<py::list>(item)) {
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(item);
    if (pair.size() == 2) return toContactsOnly(pair[0], pair[1], std::to_string(index));
  }
  throw InputError(where + ": a grasp must be a graspq.Grasp, a (positions, normals) pair or a dict "
                   "in the grasp-file format");
}

Points3 contactColumn(const GraspSpec& grasp, bool normals) {
  Points3 rows(static_cast<Eigen::Index>(grasp.contacts.size()), 3);
  for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
    rows.row(static_cast<Eigen::Index>(i)) = normals ? grasp.contacts[i].normal : grasp.contacts[i].position;
  }
  return rows;
}

/// The keyword arguments every evaluation takes: `graspq eval`'s options, same names and defaults.
#define GRASPQ_EVAL_ARGS                                                                                    \
  py::arg("method") = "support", py::arg("metrics") = py::none(), py::arg("friction") = 0.5,                 \
      py::arg("cone_edges") = 8, py::arg("torque_scale") = py::none(), py::arg("cone_convention") = "unit-edges", \
      py::arg("task_wrenches") = py::none(), py::arg("ows_vertices") = "all", py::arg("memory_budget_mib") = 8192, \
      py::arg("ows_model") = "vertex", py::arg("gws") = "l1", py::arg("max_points") = kDefaultMaxPoints,        \
      py::arg("max_facets") = kDefaultMaxFacets, py::arg("time_limit_ms") = 0.0,                              \
      py::arg("contact_model") = py::none(), py::arg("torsional_friction") = py::none(), \
      py::arg("wrench") = py::none(), py::arg("gravity") = py::none(), py::arg("mass") = py::none()

/// The per-grasp work limits of the keyword arguments, validated with the rest.
EvaluationOptions withWorkLimits(EvaluationOptions options, std::size_t max_points, std::size_t max_facets,
                                 double time_limit_ms) {
  options.max_points = max_points;
  options.max_facets = max_facets;
  options.time_limit_ms = time_limit_ms;
  validateEvaluationOptions(options);
  return options;
}

constexpr const char* kEvalArgsDoc =
    "Keyword arguments (the names and defaults of `graspq eval`):\n"
    "  method: 'support' (exact, fastest; q1, qows, qtws), 'pqh' (q1), 'paper' (qows, Algorithm 1 of\n"
    "      Liu and Carpin's OWS paper, CASE 2015), 'brute' (full qhull; q1, qows, qtws), 'ellipsoid-qhull' (q1, qellipsoid),\n"
    "      'ellipsoid-partial' (qellipsoid). Default 'support'.\n"
    "  metrics: 'q1,qows' or ['q1', 'qows'], a subset of q1, qows, qellipsoid, qtws. Default: every\n"
    "      metric the method computes (qtws only when task_wrenches is given).\n"
    "  friction: Coulomb coefficient mu > 0 (0.5); a Grasp's own friction overrides it.\n"
    "  cone_edges: friction cone edges d >= 3 (8); a Grasp's own cone_edges overrides it.\n"
    "  torque_scale: torques are divided by this length for Q1 (default: the object's rho).\n"
    "  cone_convention: 'unit-edges' (unit forces, the paper) or 'unit-normal' (GraspIt!/Dex-Net).\n"
    "  task_wrenches: K x 6 array [fx fy fz tx ty tz] (torques about the centre of mass, unscaled)\n"
    "      or a task wrench file (the CLI's --tws), for metric qtws.\n"
    "  ows_vertices: method 'paper': 'all' (exact) or 'hull' (V(CH(OWS)) by qhull, as in the paper).\n"
    "  memory_budget_mib: MiB allowed for the OWS points (a grasp past it: 'limit_exceeded') and for\n"
    "      CH(OWS) with ows_vertices='hull' (8192).\n"
    "  ows_model: 'vertex' (cones of the vertex normals, the default) or 'face' (cones of each triangle's\n"
    "      own normal at its corners: independent of how flat faces are tessellated).\n"
    "  gws: 'l1' (the normal forces sum to at most 1: the hull of the contacts' wrenches, the default) or\n"
    "      'linf' (each normal force at most 1: GraspIt!'s L-infinity GWS; methods 'support' and 'brute').\n"
    "  max_points, max_facets: per grasp, the most GWS points (65535) and hull facets (200000) a\n"
    "      method may use; beyond, the grasp's status is 'limit_exceeded'.\n"
    "  time_limit_ms: per grasp, stop a method after this many ms, status 'time_limit' (0: none).\n"
    "  contact_model: 'hard' (point contact with friction), 'soft' (adds a torsional moment about\n"
    "      the normal, |tau| <= torsional_friction * f_n) or 'frictionless' (normal force only;\n"
    "      friction may then be 0). None (the default): hard, and soft for a jaw grasp's contacts. A\n"
    "      Grasp's or contact's own contact_model overrides it.\n"
    "  torsional_friction: gamma >= 0 of soft contacts, a length in the mesh's unit (None: 1% of\n"
    "      the object's rho, whatever the mesh's unit).\n"
    "  wrench: [fx, fy, fz, tx, ty, tz] to resist (metric resistance; torque about the centre of mass),\n"
    "      or gravity=[gx, gy, gz] with mass=m: the object's weight at its centre of mass.\n"
    "  metrics msv, isotropy: singular values of the grasp matrix (every method, every grasp).\n";

}  // namespace

GraspSpec graspArgument(const py::handle& grasp_or_positions, const py::handle& normals, const std::string& id) {
  if (!py::isinstance<GraspSpec>(grasp_or_positions)) return toContactsOnly(grasp_or_positions, normals, id);
  if (!normals.is_none()) throw InputError("pass a Grasp or positions and normals, not both");
  GraspSpec grasp = grasp_or_positions.cast<GraspSpec>();
  if (!id.empty()) grasp.id = id;
  return grasp;
}

void validateGrasp(const GraspSpec& grasp, const std::string& at) {
  if (grasp.jaw) return;  // validated when made (validateJaw)
  if (grasp.contacts.empty()) throw InputError(at + ": a grasp needs at least 1 contact");
  std::size_t next_without = 0;
  for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
    const std::string where = at + ": contact " + std::to_string(i);
    if (next_without < grasp.contacts_without_normal.size() && grasp.contacts_without_normal[next_without] == i) {
      ++next_without;  // to be snapped: only its position must be valid
      if (!grasp.contacts[i].position.allFinite()) throw InputError(where + ": contact position is not finite");
      continue;
    }
    validateContact(grasp.contacts[i], where);
  }
}

namespace {

/// A Python grasp's own parameters (Grasp() and Grasp.from_jaw()), checked as a grasp line's are:
/// friction finite and > 0 (0 for frictionless contacts), cone_edges in [3, 4096], gamma >= 0.
void setGraspParameters(GraspSpec& grasp, const std::string& at, std::optional<double> friction,
                        std::optional<int> cone_edges, const std::optional<std::string>& contact_model,
                        std::optional<double> torsional_friction) {
  const bool frictionless = contact_model && *contact_model == "frictionless";
  if (friction && !(std::isfinite(*friction) && (*friction > 0.0 || (frictionless && *friction == 0.0)))) {
    throw InputError(at + ": \"friction\" must be finite and > 0, got " + std::to_string(*friction));
  }
  if (cone_edges && (*cone_edges < 3 || *cone_edges > 4096)) {
    throw InputError(at + ": \"cone_edges\" must be in [3, 4096], got " + std::to_string(*cone_edges));
  }
  grasp.friction = friction;
  grasp.cone_edges = cone_edges;
  if (contact_model) grasp.contact_model = parseContactModel(*contact_model);
  if (torsional_friction) {
    if (!(std::isfinite(*torsional_friction) && *torsional_friction >= 0.0)) {
      throw InputError(at + ": \"torsional_friction\" must be finite and >= 0, got " + std::to_string(*torsional_friction));
    }
    grasp.torsional_friction = torsional_friction;
  }
}

}  // namespace

GraspSpec makeGrasp(const py::handle& positions, const py::handle& normals, const std::string& id,
                    std::optional<double> friction, std::optional<int> cone_edges,
                    const std::optional<std::string>& contact_model, std::optional<double> torsional_friction,
                    const py::handle& contact_models) {
  GraspSpec grasp;
  grasp.id = id;
  if (normals.is_none()) {
    const Points3 p = toPoints3(positions, "positions");
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      grasp.contacts.push_back(Contact{p.row(i).transpose(), Eigen::Vector3d::Zero()});
      grasp.contacts_without_normal.push_back(static_cast<std::size_t>(i));
    }
  } else {
    grasp.contacts = toContacts(positions, normals);
  }
  const std::string at = "grasp " + id;
  validateGrasp(grasp, at);
  setGraspParameters(grasp, at, friction, cone_edges, contact_model, torsional_friction);
  if (!contact_models.is_none()) {  // one per contact: a name, or None for the grasp's model
    const py::sequence models = contact_models.cast<py::sequence>();
    if (models.size() != grasp.contacts.size()) {
      throw InputError(at + ": contact_models has " + std::to_string(models.size()) + " entries for " +
                       std::to_string(grasp.contacts.size()) + " contacts");
    }
    for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
      if (!models[i].is_none()) grasp.contacts[i].model = parseContactModel(models[i].cast<std::string>());
    }
  }
  // A grasp line's rule: friction 0 only for frictionless contacts (validated again when evaluated).
  return grasp;
}

EvaluationOptions makeEvaluationOptions(const std::string& method, const py::handle& metrics, double friction,
                                        int cone_edges, std::optional<double> torque_scale,
                                        const std::string& cone_convention, const py::handle& task_wrenches,
                                        const std::string& ows_vertices, std::size_t memory_budget_mib,
                                        const std::string& ows_model, const std::optional<std::string>& contact_model,
                                        std::optional<double> torsional_friction, const py::handle& wrench,
                                        const py::handle& gravity, std::optional<double> mass, const std::string& gws) {
  EvaluationOptions options;
  if (!wrench.is_none()) {
    if (!gravity.is_none()) throw InputError("pass wrench= or gravity= with mass=, not both");
    const std::vector<double> w = wrench.cast<std::vector<double>>();
    if (w.size() != 6) throw InputError("wrench must have 6 numbers [fx, fy, fz, tx, ty, tz]");
    options.resistance_wrench = Wrench(Eigen::Map<const Wrench>(w.data()));
  } else if (!gravity.is_none()) {
    const std::vector<double> g = gravity.cast<std::vector<double>>();
    if (g.size() != 3) throw InputError("gravity must have 3 numbers [gx, gy, gz]");
    if (!mass) throw InputError("gravity= needs mass= (finite and > 0)");
    options.resistance_wrench = weightWrench(Eigen::Vector3d(g[0], g[1], g[2]), *mass);
  } else if (mass) {
    throw InputError("mass= needs gravity=");
  }
  options.method = parseMethod(method);
  options.task_wrenches = taskWrenches(task_wrenches);
  if (metrics.is_none()) {
    options.metrics = methodMetrics(options.method);
    options.metrics.qtws = options.metrics.qtws && options.task_wrenches;
  } else {
    options.metrics = parseMetricNames(metrics);
  }
  if (options.metrics.qtws && !options.task_wrenches) {
    throw InputError("metric qtws needs a task wrench space (task_wrenches=)");
  }
  options.ows_vertices = parseOwsVertices(ows_vertices);
  options.ows_model = parseOwsModel(ows_model);
  options.gws = parseGwsNorm(gws);
  options.memory_budget_bytes = memory_budget_mib << 20;
  // contact_model=None: hard, and soft for jaw grasps; a named model applies to both.
  options.friction = FrictionModel{friction, cone_edges, parseConeConvention(cone_convention),
                                   parseContactModel(contact_model.value_or("hard")), torsional_friction};
  if (contact_model) options.jaw_contact_model = options.friction.contact;
  options.torque_scale = torque_scale;
  validateEvaluationOptions(options);
  return options;
}

QualityResult PyGraspedObject::evaluate(const GraspSpec& grasp, const EvaluationOptions& options,
                                        const ContactCheckOptions& check) const {
  return {evaluateGrasp(*object_, grasp, options, check), options.metrics};
}

std::vector<QualityResult> PyGraspedObject::evaluateBatch(const std::vector<GraspSpec>& grasps,
                                                          const EvaluationOptions& options, int threads,
                                                          const ContactCheckOptions& check) const {
  std::vector<QualityResult> results;
  results.reserve(grasps.size());
  for (GraspEvaluation& e : evaluateGrasps(*object_, grasps, options, threads, check)) {
    if (!e.ok()) throw InputError(e.error);  // the first failing grasp in input order
    results.push_back({std::move(e), options.metrics});
  }
  return results;
}

nlohmann::ordered_json QualityResult::record() const {
  nlohmann::ordered_json out = evaluationRecord(evaluation, metrics);
  if (!has_model) {  // a metric of raw wrench points: no friction model to report
    out.erase("friction");
    out.erase("cone_edges");
  }
  return out;
}

namespace {

/// A result of the point-set functions (no object, no friction model).
QualityResult pointSetResult(GraspQuality quality, const MetricSelection& metrics, Clock::time_point start) {
  QualityResult result;
  result.evaluation.time_us = microsecondsSince(start);
  result.evaluation.quality = std::move(quality);
  result.metrics = metrics;
  result.has_model = false;
  return result;
}

std::optional<double> metricValue(bool selected, double value) {
  return selected ? std::optional<double>(value) : std::nullopt;
}

std::string formatValue(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace

void bindEvaluation(py::module_& m) {
  static py::exception<void> mesh_warning(m, "MeshWarning", PyExc_UserWarning);
  mesh_warning.attr("__doc__") = "A mesh was accepted with a caveat (open, no volume, skipped vertices, lenient STL).";

  m.def(
      "methods",
      [] {
        std::vector<std::string> names;
        for (const NamedValue<Method>& method : methodNames()) names.emplace_back(method.name);
        return names;
      },
      "The method names evaluate() accepts, fastest exact method first.");
  m.def(
      "method_metrics",
      [](const std::string& method) {
        py::list names;
        const MetricSelection metrics = methodMetrics(parseMethod(method));  // InputError for an unknown method
        for (const NamedValue<Metric>& metric : metricNames()) {
          if (metrics.has(metric.value)) names.append(py::str(std::string(metric.name)));
        }
        return py::tuple(names);
      },
      py::arg("method"),
      "method_metrics(method) -> tuple[str, ...]\n\nThe metrics a method can compute, in record order (for "
      "example ('q1', 'qows', 'qtws') for 'support'). Raises InputError (a ValueError) for an unknown method.");

  py::class_<QualityResult>(m, "Quality",
                            "One evaluated grasp: the fields of a `graspq eval` JSON record. A metric that was "
                            "not selected is None (and absent from to_dict()).")
      .def_property_readonly("id", [](const QualityResult& r) { return r.evaluation.id; }, "the grasp id ('' when none was given)")
      .def_property_readonly("force_closure", [](const QualityResult& r) { return r.quality().force_closure; }, "True when the origin is strictly inside the GWS")
      .def_property_readonly("q1", [](const QualityResult& r) { return metricValue(r.metrics.q1, r.quality().q1); },
                             "Ferrari-Canny Q1 (torques / torque_scale), 0 unless force closure")
      .def_property_readonly("qows", [](const QualityResult& r) { return metricValue(r.metrics.qows, r.quality().qows); },
                             "Q_OWS (Eq. 3 of Liu and Carpin's OWS paper, CASE 2015), 0 unless force closure")
      .def_property_readonly("qellipsoid",
                             [](const QualityResult& r) { return metricValue(r.metrics.qellipsoid, r.quality().qellipsoid); },
                             "the ellipsoid approximation of Q_OWS (approximate; <= qows)")
      .def_property_readonly("qtws", [](const QualityResult& r) { return metricValue(r.metrics.qtws, r.quality().qtws); },
                             "Q_TWS for the task wrenches given")
      .def_property_readonly("msv", [](const QualityResult& r) { return metricValue(r.metrics.msv, r.quality().msv); },
                             "smallest singular value of the grasp matrix (Dex-Net's min_singular), any grasp")
      .def_property_readonly("isotropy",
                             [](const QualityResult& r) { return metricValue(r.metrics.isotropy, r.quality().isotropy); },
                             "smallest over largest singular value of the grasp matrix (Dex-Net's grasp_isotropy)")
      .def_property_readonly("resistance",
                             [](const QualityResult& r) { return metricValue(r.metrics.resistance, r.quality().resistance); },
                             "largest multiple of the given wrench the grasp resists; 0 unless force closure")
      .def_property_readonly("volume", [](const QualityResult& r) { return metricValue(r.metrics.volume, r.quality().volume); },
                             "6-D volume of the torque-scaled GWS (GraspIt!'s volume quality), any grasp")
      .def_property_readonly("contact_model", [](const QualityResult& r) {
        return r.has_model ? std::optional<std::string>(std::string(toString(r.evaluation.model.contact))) : std::nullopt;
      }, "the contact model of the grasp's contacts ('hard', 'soft', 'frictionless'; None for raw wrench points)")
      .def_property_readonly("method", [](const QualityResult& r) { return std::string(toString(r.quality().method)); }, "the method name (graspq.Method)")
      .def_property_readonly("status", [](const QualityResult& r) { return std::string(toString(r.quality().status)); },
                             "'ok', 'not_force_closure', 'degenerate_input', 'numerical_failure', 'limit_exceeded', 'time_limit', "
                             "'jaws_miss' or 'jaws_cannot_close'")
      .def_property_readonly("time_us", [](const QualityResult& r) { return r.evaluation.time_us; }, "this grasp's compute time (object set-up excluded)")
      .def_property_readonly("facets_built", [](const QualityResult& r) { return r.quality().facets_built; }, "hull facets the method built")
      .def_property_readonly("full_hull_facets", [](const QualityResult& r) { return r.quality().full_hull_facets; }, "facets of the full hull (methods that build it; 0 otherwise)")
      .def_property_readonly("friction", [](const QualityResult& r) {
        return r.has_model ? std::optional<double>(r.evaluation.model.friction) : std::nullopt;
      }, "the friction coefficient mu the grasp was evaluated with (None for raw wrench points)")
      .def_property_readonly("cone_edges", [](const QualityResult& r) {
        return r.has_model ? std::optional<int>(r.evaluation.model.cone_edges) : std::nullopt;
      }, "the friction cone edges d it was evaluated with (None for raw wrench points)")
      .def_property_readonly("message", [](const QualityResult& r) {
        return r.quality().message.empty() ? std::nullopt : std::optional<std::string>(r.quality().message);
      }, "detail for a status other than 'ok' (None when there is none)")
      .def_property_readonly("snapped", [](const QualityResult& r) { return toPython(snappedJson(r.evaluation.snapped)); },
                             "contacts given without a normal and moved onto the surface: [{'contact', 'distance', "
                             "'position', 'normal'}, ...] (the record's 'snapped'; empty when none)")
      .def_property_readonly("warnings", [](const QualityResult& r) { return r.evaluation.warnings; },
                             "what the grasp's reading and the contact check found worth telling: unknown keys of a "
                             "grasp dict, normals far from the surface normal, contacts far from the surface (the "
                             "record's 'warnings'; empty when none)")
      .def("to_dict", [](const QualityResult& r) { return toPython(r.record()); },
           "The record as a dict, key for key what `graspq eval` writes for this grasp.")
      .def("to_json", [](const QualityResult& r) { return r.record().dump(); },
           "The record as one line of JSON, as `graspq eval` writes it.")
      .def("__repr__", [](const QualityResult& r) {
        std::string text = "Quality(id='" + r.evaluation.id + "', force_closure=" + (r.quality().force_closure ? "True" : "False");
        if (r.metrics.q1) text += ", q1=" + formatValue(r.quality().q1);
        if (r.metrics.qows) text += ", qows=" + formatValue(r.quality().qows);
        if (r.metrics.qellipsoid) text += ", qellipsoid=" + formatValue(r.quality().qellipsoid);
        if (r.metrics.qtws) text += ", qtws=" + formatValue(r.quality().qtws);
        return text + ", method='" + std::string(toString(r.quality().method)) + "', status='" + std::string(toString(r.quality().status)) +
               "', facets_built=" + std::to_string(r.quality().facets_built) + ")";
      });

  py::class_<GraspSpec>(m, "Grasp",
                        "A grasp: contact positions and outward unit normals (N x 3 each), an id, and optionally "
                        "its own friction coefficient and cone edges (which override the evaluation's).")
      .def(py::init(&makeGrasp), py::arg("positions"), py::arg("normals") = py::none(), py::arg("id") = "",
           py::arg("friction") = py::none(), py::arg("cone_edges") = py::none(), py::kw_only(),
           py::arg("contact_model") = py::none(), py::arg("torsional_friction") = py::none(),
           py::arg("contact_models") = py::none(),
           "Grasp(positions, normals, id='', friction=None, cone_edges=None, *, contact_model=None, "
           "torsional_friction=None, contact_models=None). normals=None: every contact is "
           "moved to the closest surface point and takes that triangle's normal when evaluated (as a grasp "
           "file's contact without \"normal\"). contact_model ('hard', 'soft', 'frictionless') and "
           "torsional_friction override the evaluation's, as a grasp line's \"contact_model\" and "
           "\"torsional_friction\"; contact_models: one per contact, a name or None (the grasp's), as a "
           "contact's own \"contact_model\". Raises InputError for a non-finite coordinate, a zero "
           "normal or an unknown model (the library's messages).")
      .def_readwrite("id", &GraspSpec::id, "the grasp id (the records' \"id\")")
      .def_property_readonly("positions", [](const GraspSpec& g) { return contactColumn(g, false); }, "N x 3 (a copy)")
      .def_property_readonly("normals", [](const GraspSpec& g) { return contactColumn(g, true); }, "N x 3 (a copy)")
      .def_readonly("friction", &GraspSpec::friction, "its own friction coefficient mu, or None (the evaluation's applies)")
      .def_readonly("cone_edges", &GraspSpec::cone_edges, "its own friction cone edges d, or None (the evaluation's apply)")
      .def_property_readonly(
          "contact_model",
          [](const GraspSpec& g) {
            return g.contact_model ? std::optional<std::string>(toString(*g.contact_model)) : std::nullopt;
          },
          "its own contact model ('hard', 'soft', 'frictionless'), or None (the evaluation's applies)")
      .def_readonly("torsional_friction", &GraspSpec::torsional_friction,
                    "its own torsional friction gamma of soft contacts, or None (the evaluation's applies)")
      .def_property_readonly(
          "contact_models",
          [](const GraspSpec& g) {
            std::vector<std::optional<std::string>> out;
            for (const Contact& c : g.contacts) {
              out.push_back(c.model ? std::optional<std::string>(toString(*c.model)) : std::nullopt);
            }
            return out;
          },
          "each contact's own contact model, or None where the grasp's applies")
      .def_readonly("contacts_without_normal", &GraspSpec::contacts_without_normal,
                    "indices of the contacts given without a normal (snapped to the surface when evaluated)")
      .def_static(
          "from_jaw",
          [](const py::handle& center, const py::handle& axis, double width, const py::handle& approach,
             const std::string& id, std::optional<double> friction, std::optional<int> cone_edges,
             const std::optional<std::string>& contact_model) {
            GraspSpec grasp;
            grasp.id = id;
            JawSpec jaw;
            jaw.center = toVector3(center, "center");
            jaw.axis = toVector3(axis, "axis");
            jaw.width = width;
            jaw.approach = toVector3(approach, "approach");
            const std::string at = "grasp " + id + ": jaw";
            validateJaw(jaw, at, &grasp.warnings);
            grasp.jaw = jaw;
            setGraspParameters(grasp, at, friction, cone_edges, contact_model, std::nullopt);
            return grasp;
          },
          py::arg("center"), py::arg("axis"), py::arg("width"), py::arg("approach"), py::arg("id") = "",
          py::arg("friction") = py::none(), py::arg("cone_edges") = py::none(), py::arg("contact_model") = py::none(),
          "Grasp.from_jaw(center, axis, width, approach, id='', friction=None, cone_edges=None, contact_model=None) "
          "-> Grasp\n\nA parallel-jaw grasp (a grasp file's \"jaw\"): the jaws start at center -/+ axis * width / 2 "
          "and close along the axis; approach is the direction the gripper travels, orthogonal to the axis (a "
          "component along the axis is removed, with a warning kept in the evaluation's .warnings). Its two "
          "contacts are found when it is evaluated (GraspedObject.close_jaws); they are soft unless "
          "contact_model (here or evaluate's) says otherwise. Raises InputError for a bad field.")
      .def_property_readonly("jaw", [](const GraspSpec& g) {
        return g.jaw ? py::object(toPython(jawToJson(*g.jaw))) : py::object(py::none());
      }, "a jaw grasp's {'center', 'axis', 'width', 'approach'} (unit axis and approach), or None")
      .def("__len__", [](const GraspSpec& g) { return g.contacts.size(); })
      .def("to_dict", [](const GraspSpec& g) { return toPython(graspToJson(g)); },
           "The grasp-file form: {'id', 'contacts': [{'position', 'normal', ['contact_model']}, ...], ['friction'], "
           "['cone_edges'], ['contact_model'], ['torsional_friction']}.")
      .def("to_json", [](const GraspSpec& g) { return graspToJson(g).dump(); }, "One line of a grasp file.")
      .def_static(
          "from_dict", [](const py::dict& d) { return parseGrasp(toJson(d), "grasp", ""); }, py::arg("grasp"),
          "A Grasp from the grasp-file form (validated by the CLI's parser, with its messages).")
      .def_static(
          "from_json",
          [](const std::string& line) {
            try {
              return parseGrasp(nlohmann::json::parse(line), "grasp", "");
            } catch (const nlohmann::json::exception& e) {
              throw InputError(std::string("grasp: not valid JSON: ") + e.what());
            }
          },
          py::arg("line"), "A Grasp from one line of a grasp file.")
      .def("__repr__", [](const GraspSpec& g) {
        if (g.jaw) return "Grasp(id='" + g.id + "', jaw of width " + formatValue(g.jaw->width) + ")";
        return "Grasp(id='" + g.id + "', " + std::to_string(g.contacts.size()) + " contacts)";
      });

  py::class_<JawClosure>(m, "JawClosure", "What closing a jaw grasp's jaws on the surface found (close_jaws).")
      .def_property_readonly("status", [](const JawClosure& c) { return std::string(toString(c.status)); },
                             "'ok' (both jaws touch), 'jaws_miss' or 'jaws_cannot_close'")
      .def_property_readonly("ok", &JawClosure::ok, "both jaws touch the object")
      .def_property_readonly("message", [](const JawClosure& c) {
        return c.message.empty() ? std::nullopt : std::optional<std::string>(c.message);
      }, "why the jaws did not close, or None")
      .def_property_readonly("positions", [](const JawClosure& c) {
        Points3 rows(c.ok() ? 2 : 0, 3);
        for (Eigen::Index k = 0; k < rows.rows(); ++k) rows.row(k) = c.contacts[static_cast<std::size_t>(k)].position;
        return rows;
      }, "2 x 3: where jaw 0 (starting at center - axis * width / 2) and jaw 1 touch (0 x 3 unless ok)")
      .def_property_readonly("normals", [](const JawClosure& c) {
        Points3 rows(c.ok() ? 2 : 0, 3);
        for (Eigen::Index k = 0; k < rows.rows(); ++k) rows.row(k) = c.contacts[static_cast<std::size_t>(k)].normal;
        return rows;
      }, "2 x 3: the outward unit normals of the triangles hit (0 x 3 unless ok)")
      .def_property_readonly("travel", [](const JawClosure& c) { return py::make_tuple(c.travel[0], c.travel[1]); },
                             "how far each jaw moved from its start to its contact")
      .def("__repr__", [](const JawClosure& c) { return "JawClosure(status='" + std::string(toString(c.status)) + "')"; });

  py::class_<GraspLine>(m, "GraspLine", "One line of a grasp file: a grasp, or the error that line produced.")
      .def_readonly("line", &GraspLine::line, "1-based line number")
      .def_readonly("id", &GraspLine::id, "the grasp's id (or the line's, when it is malformed)")
      .def_readonly("grasp", &GraspLine::grasp, "the Grasp, or None when the line is malformed")
      .def_property_readonly("error", [](const GraspLine& l) {
        return l.error.empty() ? std::nullopt : std::optional<std::string>(l.error);
      }, "'file:line: what is wrong', or None");

  m.def(
      "read_grasp_file", [](const std::filesystem::path& path) { return readGraspFile(path); }, py::arg("path"),
        "read_grasp_file(path) -> list[GraspLine]: every non-blank line; a malformed line has .error set and "
        "the rest are still read (as `graspq eval` does). Raises InputError if the file cannot be opened.");
  m.def(
      "read_grasps",
      [](const std::filesystem::path& path) {
        std::vector<GraspSpec> grasps;
        for (const GraspLine& line : readGraspFile(path)) {
          if (!line.grasp) throw InputError(line.error);
          grasps.push_back(*line.grasp);
        }
        return grasps;
      },
      py::arg("path"), "read_grasps(path) -> list[Grasp]; raises InputError with the first malformed line's message.");
  m.def("read_task_wrenches", &readTaskWrenchFile, py::arg("path"),
        "read_task_wrenches(path) -> K x 6 array: a task wrench file (one 'fx fy fz tx ty tz' a line).");

  py::class_<PyGraspedObject, std::shared_ptr<PyGraspedObject>>(
      m, "GraspedObject",
      "An object to grasp: its mesh, its docs/design.md properties and its object wrench spaces, each built once "
      "per friction model and reused by every grasp and every thread.")
      .def(py::init([](const py::object& source, bool lenient_stl) {
             std::shared_ptr<PyGraspedObject> object;
             if (py::isinstance<TriangleMesh>(source)) {
               auto grasped = std::make_unique<const GraspedObject>(source.cast<TriangleMesh>());
               std::vector<std::string> warnings = objectWarnings(*grasped, "mesh");
               object = std::make_shared<PyGraspedObject>(std::move(grasped), "mesh", "arrays", std::move(warnings));
             } else {
               const auto path = source.cast<std::filesystem::path>();
               LoadedObject loaded;
               try {
                 loaded = loadObject(path, MeshLoadOptions{.strict_stl = !lenient_stl});
               } catch (const StrictStlError& e) {
                 throw InputError(std::string(e.what()) + "; pass lenient_stl=True to read it anyway");
               }
               object = std::make_shared<PyGraspedObject>(std::move(loaded.object), loaded.source, loaded.format,
                                                          std::move(loaded.warnings));
             }
             for (const std::string& warning : object->warnings()) {
               if (PyErr_WarnEx(mesh_warning.ptr(), warning.c_str(), 2) != 0) throw py::error_already_set();
             }
             return object;
           }),
           py::arg("mesh"), py::arg("lenient_stl") = false,
           "GraspedObject(mesh, lenient_stl=False): from a mesh file (path) or a graspq.Mesh. The CLI's "
           "warnings (open mesh, skipped vertices, lenient STL) are issued as graspq.MeshWarning and kept in "
           ".warnings. Raises InputError for a bad file.")
      .def_property_readonly(
          "mesh", [](const PyGraspedObject& o) -> const TriangleMesh& { return o.object().mesh(); },
          py::return_value_policy::reference_internal, "the graspq.Mesh (vertices V x 3, triangles T x 3)")
      .def_property_readonly(
          "properties", [](const PyGraspedObject& o) -> const MeshProperties& { return o.object().properties(); },
          py::return_value_policy::reference_internal, "MeshProperties (centre of mass, rho, normals, ...)")
      .def_property_readonly("rho", [](const PyGraspedObject& o) { return o.object().properties().rho; }, "rho: the largest distance from the centre of mass to a vertex (mesh units), the default torque scale")
      .def_property_readonly("center_of_mass",
                             [](const PyGraspedObject& o) { return Eigen::Vector3d(o.object().properties().center_of_mass); }, "(3,) centre of mass of the solid (mesh units; the area centroid for an open mesh)")
      .def_property_readonly("source", &PyGraspedObject::source, "the file it was read from, or 'mesh'")
      .def_property_readonly("format", &PyGraspedObject::format, "the mesh format read ('off', 'stl-binary', ...; 'arrays' for a Mesh)")
      .def_property_readonly("warnings", &PyGraspedObject::warnings, "the MeshWarning texts issued when it was made (list of str)")
      .def(
          "object_wrench_space",
          [](const PyGraspedObject& o, double friction, int cone_edges, const std::string& cone_convention,
             std::optional<double> torque_scale) -> const ObjectWrenchSpace& {
            const FrictionModel model = makeFrictionModel(friction, cone_edges, cone_convention);
            if (torque_scale && !(std::isfinite(*torque_scale) && *torque_scale > 0.0)) {
              throw InputError("torque scale must be finite and > 0");
            }
            py::gil_scoped_release release;
            return o.object().objectWrenchSpace(model, torque_scale.value_or(o.object().properties().rho));
          },
          py::return_value_policy::reference_internal, py::arg("friction") = 0.5, py::arg("cone_edges") = 8,
          py::arg("cone_convention") = "unit-edges", py::arg("torque_scale") = py::none(),
          "object_wrench_space(friction=0.5, cone_edges=8, cone_convention='unit-edges', torque_scale=None) "
          "-> ObjectWrenchSpace\n\nThe OWS of this object (torques divided by torque_scale, default rho): built "
          "on the first call for these parameters, then the same object every time (shared with evaluate()).")
      .def(
          "ows_points",
          [](const PyGraspedObject& o, double friction, int cone_edges, const std::string& cone_convention,
             std::optional<double> torque_scale) -> const WrenchPoints& {
            const FrictionModel model = makeFrictionModel(friction, cone_edges, cone_convention);
            py::gil_scoped_release release;
            return o.object().objectWrenchPoints(model, torque_scale.value_or(o.object().properties().rho));
          },
          py::return_value_policy::reference_internal, py::arg("friction") = 0.5, py::arg("cone_edges") = 8,
          py::arg("cone_convention") = "unit-edges", py::arg("torque_scale") = py::none(),
          "ows_points(...) -> (m*d, 6) array: object_wrench_space(...).points, a read-only view of the cached OWS.")
      .def(
          "evaluate",
          [](const PyGraspedObject& o, const py::handle& positions, const py::handle& normals, const std::string& method,
             const py::handle& metrics, double friction, int cone_edges, std::optional<double> torque_scale,
             const std::string& cone_convention, const py::handle& task_wrenches, const std::string& ows_vertices,
             std::size_t memory_budget_mib, const std::string& ows_model, const std::string& gws, std::size_t max_points,
             std::size_t max_facets, double time_limit_ms, const std::optional<std::string>& contact_model,
             std::optional<double> torsional_friction, const py::handle& wrench, const py::handle& gravity,
             std::optional<double> mass, double normal_tolerance_deg, std::optional<double> distance_tolerance,
             const std::string& id) {
            const EvaluationOptions options = withWorkLimits(
                makeEvaluationOptions(method, metrics, friction, cone_edges, torque_scale, cone_convention,
                                      task_wrenches, ows_vertices, memory_budget_mib, ows_model, contact_model,
                                      torsional_friction, wrench, gravity, mass, gws),
                max_points, max_facets, time_limit_ms);
            const ContactCheckOptions check{.enabled = true, .normal_tolerance_deg = normal_tolerance_deg,
                                            .distance_tolerance = distance_tolerance};
            validateContactCheckOptions(check);
            const GraspSpec grasp = graspArgument(positions, normals, id);
            py::gil_scoped_release release;
            return o.evaluate(grasp, options, check);
          },
          py::arg("positions"), py::arg("normals") = py::none(), py::kw_only(), GRASPQ_EVAL_ARGS,
          py::arg("normal_tolerance_deg") = 30.0, py::arg("distance_tolerance") = py::none(), py::arg("id") = "",
          (std::string("evaluate(positions, normals, *, method='support', metrics=None, friction=0.5, cone_edges=8, "
                       "torque_scale=None, cone_convention='unit-edges', task_wrenches=None, ows_vertices='all', "
                       "memory_budget_mib=8192, ows_model='vertex', gws='l1', max_points=65535, max_facets=200000, "
                       "time_limit_ms=0.0, contact_model=None, torsional_friction=None, wrench=None, gravity=None, "
                       "mass=None, normal_tolerance_deg=30.0, distance_tolerance=None, id='') -> Quality\n\n"
                       "Quality of one grasp: positions and outward unit normals of the contacts, N x 3 each (or a "
                       "Grasp as the only positional argument). normals=None: every contact is moved to the closest "
                       "surface point and takes that triangle's normal (reported in .snapped). A given normal more than 90 "
                       "degrees from the surface normal at the closest surface point raises InputError; more than "
                       "normal_tolerance_deg, or a contact (or a snapped one) farther than distance_tolerance from the "
                       "surface (default 1% of the bounding-box diagonal), is a warning in .warnings. The object's set-up "
                       "(OWS, its index) is done first and not timed. Raises InputError for invalid input.\n\n") +
           kEvalArgsDoc)
              .c_str())
      .def(
          "evaluate_batch",
          [](const PyGraspedObject& o, const py::sequence& grasps, const std::string& method, const py::handle& metrics,
             double friction, int cone_edges, std::optional<double> torque_scale, const std::string& cone_convention,
             const py::handle& task_wrenches, const std::string& ows_vertices, std::size_t memory_budget_mib,
             const std::string& ows_model, const std::string& gws, std::size_t max_points, std::size_t max_facets,
             double time_limit_ms,
             const std::optional<std::string>& contact_model, std::optional<double> torsional_friction, const py::handle& wrench,
             const py::handle& gravity, std::optional<double> mass, double normal_tolerance_deg,
             std::optional<double> distance_tolerance, std::optional<int> threads) {
            const EvaluationOptions options = withWorkLimits(
                makeEvaluationOptions(method, metrics, friction, cone_edges, torque_scale, cone_convention,
                                      task_wrenches, ows_vertices, memory_budget_mib, ows_model, contact_model,
                                      torsional_friction, wrench, gravity, mass, gws),
                max_points, max_facets, time_limit_ms);
            if (threads && *threads < 0) throw InputError("threads must be >= 0, got " + std::to_string(*threads));
            const ContactCheckOptions check{.enabled = true, .normal_tolerance_deg = normal_tolerance_deg,
                                            .distance_tolerance = distance_tolerance};
            validateContactCheckOptions(check);
            std::vector<GraspSpec> specs;
            specs.reserve(grasps.size());
            for (std::size_t i = 0; i < grasps.size(); ++i) {
              GraspSpec spec = toGraspSpec(grasps[i], i);
              validateGrasp(spec, "grasps[" + std::to_string(i) + "] (grasp " + spec.id + ")");
              specs.push_back(std::move(spec));
            }
            py::gil_scoped_release release;
            return o.evaluateBatch(specs, options, threads.value_or(0), check);
          },
          py::arg("grasps"), py::kw_only(), GRASPQ_EVAL_ARGS, py::arg("normal_tolerance_deg") = 30.0,
          py::arg("distance_tolerance") = py::none(), py::arg("threads") = py::none(),
          (std::string("evaluate_batch(grasps, *, method='support', ..., threads=None) -> list[Quality]\n\n"
                       "Quality of many grasps, in input order, in parallel (TBB) with the GIL released. `grasps`: "
                       "Grasp objects, (positions, normals) pairs or dicts in the grasp-file format; a grasp's own "
                       "friction / cone_edges override the arguments. threads: worker threads (None or 0: every "
                       "core). Results do not depend on threads (except time_us). Every grasp is validated before "
                       "any is evaluated. normal_tolerance_deg, distance_tolerance: the contact check of evaluate().\n\n") +
           kEvalArgsDoc)
              .c_str())
      .def(
          "close_jaws",
          [](const PyGraspedObject& o, const GraspSpec& grasp) {
            if (!grasp.jaw) throw InputError("grasp " + grasp.id + " is not a jaw grasp (Grasp.from_jaw)");
            py::gil_scoped_release release;
            return closeJaws(o.object().surfaceLocator(), *grasp.jaw);
          },
          py::arg("grasp"),
          "close_jaws(grasp) -> JawClosure\n\nCloses the jaws of a jaw grasp (Grasp.from_jaw) on the surface, as "
          "evaluate does: each jaw's contact is its first surface hit from outside along the axis, within the "
          "width. status 'jaws_miss' or 'jaws_cannot_close' (a jaw starts inside the object) when they do not close.")
      .def(
          "robust",
          [](const PyGraspedObject& o, const py::sequence& grasps, std::size_t samples, double sigma_position,
             double sigma_rotation, double sigma_friction, double sigma_normal, std::uint64_t seed,
             const std::string& method, const py::handle& metrics, double friction, int cone_edges,
             std::optional<double> torque_scale, const std::string& cone_convention, const py::handle& task_wrenches,
             const std::string& ows_vertices, std::size_t memory_budget_mib, const std::string& ows_model,
             const std::string& gws, std::size_t max_points, std::size_t max_facets, double time_limit_ms,
             const std::optional<std::string>& contact_model,
             std::optional<double> torsional_friction, const py::handle& wrench, const py::handle& gravity,
             std::optional<double> mass, double normal_tolerance_deg, std::optional<double> distance_tolerance,
             std::optional<int> threads) {
            const EvaluationOptions options = withWorkLimits(
                makeEvaluationOptions(method, metrics, friction, cone_edges, torque_scale, cone_convention,
                                      task_wrenches, ows_vertices, memory_budget_mib, ows_model, contact_model,
                                      torsional_friction, wrench, gravity, mass, gws),
                max_points, max_facets, time_limit_ms);
            const RobustOptions robust{.samples = samples, .sigma_position = sigma_position,
                                       .sigma_rotation_deg = sigma_rotation, .sigma_friction = sigma_friction,
                                       .sigma_normal_deg = sigma_normal, .seed = seed};
            validateRobustOptions(robust);
            if (threads && *threads < 0) throw InputError("threads must be >= 0, got " + std::to_string(*threads));
            const ContactCheckOptions check{.enabled = true, .normal_tolerance_deg = normal_tolerance_deg,
                                            .distance_tolerance = distance_tolerance};
            validateContactCheckOptions(check);
            std::vector<GraspSpec> specs;
            for (std::size_t i = 0; i < grasps.size(); ++i) {
              GraspSpec spec = toGraspSpec(grasps[i], i);
              validateGrasp(spec, "grasps[" + std::to_string(i) + "] (grasp " + spec.id + ")");
              specs.push_back(std::move(spec));
            }
            std::vector<RobustEvaluation> results;
            {
              py::gil_scoped_release release;
              results = evaluateRobust(o.object(), specs, options, robust, threads.value_or(0), check);
            }
            for (const RobustEvaluation& r : results) {
              if (!r.nominal.ok()) throw InputError(r.nominal.error);  // the first invalid grasp in input order
            }
            const auto B = static_cast<py::ssize_t>(results.size());
            const auto S = static_cast<py::ssize_t>(samples);
            py::dict out;
            std::vector<std::string> ids;
            py::array_t<bool> force_closure(B);
            py::array_t<double> p_force_closure(B);
            py::array_t<std::int64_t> evaluated(B), errors(B);
            py::list records;
            for (py::ssize_t g = 0; g < B; ++g) {
              const RobustEvaluation& r = results[static_cast<std::size_t>(g)];
              ids.push_back(r.nominal.id);
              force_closure.mutable_at(g) = r.nominal.quality.force_closure;
              p_force_closure.mutable_at(g) =
                  r.evaluated > 0 ? r.pForceClosure() : std::numeric_limits<double>::quiet_NaN();
              evaluated.mutable_at(g) = static_cast<std::int64_t>(r.evaluated);
              errors.mutable_at(g) = static_cast<std::int64_t>(r.errors);
              records.append(toPython(robustRecord(r, options.metrics)));
            }
            out["id"] = ids;
            out["samples"] = samples;
            out["force_closure"] = force_closure;
            out["p_force_closure"] = p_force_closure;
            out["evaluated"] = evaluated;
            out["errors"] = errors;
            py::dict values;
            const double nan = std::numeric_limits<double>::quiet_NaN();
            for (const NamedValue<Metric>& m : metricNames()) {
              if (!options.metrics.has(m.value)) continue;
              py::array_t<double> nominal(B), mean(B), stdev(B), p5(B), p50(B);
              py::array_t<double> all({B, S});
              for (py::ssize_t g = 0; g < B; ++g) {
                const RobustEvaluation& r = results[static_cast<std::size_t>(g)];
                const std::vector<double>& v = r.values[static_cast<std::size_t>(m.value)];
                const RobustStatistics st = robustStatistics(v);
                nominal.mutable_at(g) = r.nominal.quality.value(m.value);
                mean.mutable_at(g) = v.empty() ? nan : st.mean;
                stdev.mutable_at(g) = v.empty() ? nan : st.std;
                p5.mutable_at(g) = v.empty() ? nan : st.p5;
                p50.mutable_at(g) = v.empty() ? nan : st.p50;
                for (py::ssize_t s = 0; s < S; ++s) all.mutable_at(g, s) = nan;
                for (std::size_t k = 0; k < v.size() && k < static_cast<std::size_t>(S); ++k) {
                  all.mutable_at(g, static_cast<py::ssize_t>(k)) = v[k];
                }
              }
              const std::string name(m.name);
              out[py::str(name)] = nominal;
              out[py::str(name + "_mean")] = mean;
              out[py::str(name + "_std")] = stdev;
              out[py::str(name + "_p5")] = p5;
              out[py::str(name + "_p50")] = p50;
              values[py::str(name)] = all;
            }
            out["values"] = values;
            out["records"] = records;
            return out;
          },
          py::arg("grasps"), py::kw_only(), py::arg("samples") = 50, py::arg("sigma_position") = 0.0,
          py::arg("sigma_rotation") = 0.0, py::arg("sigma_friction") = 0.0, py::arg("sigma_normal") = 0.0,
          py::arg("seed") = 1, GRASPQ_EVAL_ARGS, py::arg("normal_tolerance_deg") = 30.0,
          py::arg("distance_tolerance") = py::none(), py::arg("threads") = py::none(),
          (std::string("robust(grasps, *, samples=50, sigma_position=0.0, sigma_rotation=0.0, sigma_friction=0.0, "
                       "sigma_normal=0.0, seed=1, method='support', ..., threads=None) -> dict\n\n"
                       "Robust quality (`graspq robust`, docs/robust.md): each grasp (as evaluate_batch takes them) "
                       "and `samples` perturbed copies of it: the object rotated about its centre of mass by an angle "
                       "~ N(0, sigma_rotation degrees) about a uniform axis and moved by ~ N(0, sigma_position^2 I), "
                       "the contacts moved along the surface and their normals re-read there; each normal tilted by "
                       "~ N(0, sigma_normal degrees); mu ~ N(mu, sigma_friction) clamped to [0.001, 1e6]. Sample s "
                       "of grasps[g] is drawn from (seed, g, s) alone: the same for any threads.\n\n"
                       "Returns a dict of numpy arrays, one entry per grasp (B): 'id' (list of str), 'samples' (S), "
                       "'force_closure' (nominal, bool), 'p_force_closure' (float64), 'evaluated' and 'errors' "
                       "(int64: error samples are left out of the statistics), per selected metric m: m (nominal), "
                       "m_mean, m_std (population), m_p5, m_p50 (linear percentiles); 'values': {m: (B, S) float64, "
                       "the samples' values in sample order, NaN after the evaluated ones}; 'records': the `graspq "
                       "robust` records as dicts. An invalid grasp raises InputError.\n\n") +
           kEvalArgsDoc)
              .c_str())
      .def(
          "sample_surface",
          [](const PyGraspedObject& o, std::size_t count, std::uint64_t seed) {
            const SurfaceSampler sampler(o.object().mesh(), o.object().properties());
            std::mt19937_64 random(seed);
            Points3 positions(static_cast<Eigen::Index>(count), 3), normals(static_cast<Eigen::Index>(count), 3);
            Eigen::VectorXi triangles(static_cast<Eigen::Index>(count));
            for (std::size_t i = 0; i < count; ++i) {
              const SurfacePoint p = sampler.sample(random);
              positions.row(static_cast<Eigen::Index>(i)) = p.position;
              normals.row(static_cast<Eigen::Index>(i)) = p.normal;
              triangles[static_cast<Eigen::Index>(i)] = p.triangle;
            }
            return py::make_tuple(positions, normals, triangles);
          },
          py::arg("count"), py::arg("seed") = 0,
          "sample_surface(count, seed=0) -> (positions, normals, triangles)\n\nPoints uniform by area on the "
          "surface with their triangle's outward unit normal (graspq's SurfaceSampler, std::mt19937_64(seed)).")
      .def(
          "sample_grasps",
          [](const PyGraspedObject& o, std::size_t count, int contacts, std::uint64_t seed) {
            if (contacts < 1) throw InputError("contacts must be >= 1, got " + std::to_string(contacts));
            const SurfaceSampler sampler(o.object().mesh(), o.object().properties());
            std::vector<GraspSpec> grasps(count);
            for (std::size_t i = 0; i < count; ++i) {
              grasps[i].id = std::to_string(i).insert(0, 1, 's');  // "s" + ...: GCC 12 -Wrestrict false positive
              grasps[i].contacts = sampleUniformGrasp(sampler, contacts, seed, i);
            }
            return grasps;
          },
          py::arg("count"), py::arg("contacts") = 4, py::arg("seed") = 0,
          "sample_grasps(count, contacts=4, seed=0) -> list[Grasp]\n\n`count` grasps of `contacts` contacts "
          "each, uniform by area with face normals (ids 's0', 's1', ...; grasp i drawn from its own generator "
          "(seed, i), as `graspq compare --sample` and `graspq plan` draw theirs); most are not force closure.")
      .def("__repr__", [](const PyGraspedObject& o) {
        return "GraspedObject('" + o.source() + "', " + std::to_string(o.object().mesh().vertices.rows()) +
               " vertices, rho=" + formatValue(o.object().properties().rho) + ")";
      });

  // The metrics on raw wrench point sets (torques already scaled as the caller wants).
  m.def(
      "brute_force_quality",
      [](const py::handle& gws, const py::handle& ows, const py::handle& metrics) {
        const WrenchPoints g = toWrenchPoints(gws, "gws");
        const WrenchPoints o = ows.is_none() ? WrenchPoints(0, 6) : toWrenchPoints(ows, "ows");
        MetricSelection selection = metrics.is_none() ? MetricSelection{true, !ows.is_none(), false, false, false, false, false, false}
                                                      : parseMetricNames(metrics);
        if (selection.qellipsoid || selection.qtws) throw InputError("brute_force_quality computes q1 and qows only");
        if (selection.qows && o.rows() == 0) throw InputError("metric qows needs the OWS points (ows)");
        py::gil_scoped_release release;
        const Clock::time_point start = Clock::now();
        return pointSetResult(bruteForceQuality(g, o, selection), selection, start);
      },
      py::arg("gws"), py::arg("ows") = py::none(), py::arg("metrics") = py::none(),
      "brute_force_quality(gws, ows=None, metrics=None) -> Quality\n\nMethod 'brute' on raw point sets: the full "
      "hull of the GWS points (N x 6) by qhull, Q1 = min offset, Q_OWS = min_j o_j / h_OWS(n_j) over the OWS "
      "points (M x 6, same torque scaling).");
  m.def(
      "partial_hull_q1",
      [](const py::handle& gws) {
        const WrenchPoints g = toWrenchPoints(gws, "gws");
        py::gil_scoped_release release;
        const Clock::time_point start = Clock::now();
        return pointSetResult(partialHullQ1(g), {true, false, false, false}, start);
      },
      py::arg("gws"), "partial_hull_q1(gws) -> Quality: method 'pqh' (Liu and Carpin's partial QuickHull) on GWS points.");
  m.def(
      "support_quality",
      [](const py::handle& gws, const py::handle& disturbance) {
        const WrenchPoints g = toWrenchPoints(gws, "gws");
        if (py::isinstance<OriginEllipsoid>(disturbance)) {
          const OriginEllipsoid& e = disturbance.cast<const OriginEllipsoid&>();
          if (!e.valid()) throw InputError("the ellipsoid is not valid: " + e.message);
          const EllipsoidSupport support(e.shape);
          py::gil_scoped_release release;
          const Clock::time_point start = Clock::now();
          return pointSetResult(supportQuality(g, support, Metric::kQellipsoid),
                                MetricSelection::only(Metric::kQellipsoid), start);
        }
        const PointSetSupport support(toWrenchPoints(disturbance, "disturbance"));
        py::gil_scoped_release release;
        const Clock::time_point start = Clock::now();
        return pointSetResult(supportQuality(g, support, Metric::kQows), MetricSelection::only(Metric::kQows), start);
      },
      py::arg("gws"), py::arg("disturbance"),
      "support_quality(gws, disturbance) -> Quality\n\nMethod 'support' for any disturbance set K: the largest t "
      "with t K inside the GWS, in .qows for a point set and in .qellipsoid for an Ellipsoid. K is the convex hull of a point set (M x 6: OWS points, task "
      "wrenches) or an Ellipsoid from minimum_volume_enclosing_ellipsoid().");
  m.def(
      "paper_qows",
      [](const py::handle& gws, const py::handle& ows_vertices) {
        const WrenchPoints g = toWrenchPoints(gws, "gws");
        const WrenchPoints v = toWrenchPoints(ows_vertices, "ows_vertices");
        py::gil_scoped_release release;
        const Clock::time_point start = Clock::now();
        return pointSetResult(paperQows(g, v), {false, true, false, false}, start);
      },
      py::arg("gws"), py::arg("ows_vertices"),
      "paper_qows(gws, ows_vertices) -> Quality: method 'paper' (Algorithm 1 of Liu and Carpin's OWS paper, CASE 2015) on raw points.");
}

}  // namespace graspq::python
