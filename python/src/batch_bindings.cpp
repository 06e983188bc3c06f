// graspq.BatchQuality (the array view of many evaluated grasps: one numpy array per field, the
// records of `graspq eval` through evaluationRecord) and graspq._name_tables (the C++ name tables
// that graspq.names checks its enums against).
#include <limits>

#include "bindings.h"
#include "evaluation.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/grasp/surface_analysis.h"
#include "graspq/hull/convex_hull_names.h"
#include "graspq/planning/plan.h"
#include "graspq/wrench/enclosing_ellipsoid.h"

namespace graspq::python {
namespace {

/// The results of a batch, in input order.
struct BatchQuality {
  std::vector<QualityResult> results;

  /// The metric `metric` per grasp: NaN where a grasp did not select it; None when none did.
  py::object metric(Metric which) const {
    bool any = false;
    Eigen::VectorXd values(static_cast<Eigen::Index>(results.size()));
    for (std::size_t i = 0; i < results.size(); ++i) {
      const QualityResult& r = results[i];
      const bool selected = r.metrics.has(which);
      any = any || selected;
      double value = std::numeric_limits<double>::quiet_NaN();
      if (selected) {
        value = r.quality().value(which);
      }
      values[static_cast<Eigen::Index>(i)] = value;
    }
    return any || results.empty() ? py::cast(values) : py::none();
  }

  /// A numpy array of `T`, one value per grasp.
  template <class T, class Get>
  py::array_t<T> column(Get get) const {
    py::array_t<T> out(static_cast<py::ssize_t>(results.size()));
    auto view = out.template mutable_unchecked<1>();
    for (std::size_t i = 0; i < results.size(); ++i) view(static_cast<py::ssize_t>(i)) = static_cast<T>(get(results[i]));
    return out;
  }
};

template <class Enum>
py::tuple names(std::span<const NamedValue<Enum>> table) {
  py::list out;
  for (const NamedValue<Enum>& row : table) out.append(py::str(std::string(row.name)));
  return py::tuple(out);
}

}  // namespace

void bindBatch(py::module_& m) {
  py::class_<BatchQuality>(
      m, "BatchQuality",
      "Many evaluated grasps (GraspedObject.evaluate_batch with arrays), in input order: one numpy array of "
      "length B per field of the `graspq eval` record, and the records themselves (to_dicts(), to_records()).\n\n"
      "Fields: id (list of str), force_closure (bool), q1, qows, qellipsoid, qtws, msv, isotropy, resistance, volume (float64; None when the "
      "metric was not selected (an empty batch: empty arrays), NaN for a grasp that did not select it), status (int8 codes of graspq.Status: "
      "0 ok, 1 not_force_closure, 2 degenerate_input, 3 numerical_failure), time_us (float64, microseconds, "
      "object set-up excluded), facets_built and full_hull_facets (int64), friction (float64, NaN for raw "
      "wrench points), cone_edges (int32, 0 for raw wrench points), method (list of str), message (list of "
      "str or None). Indexing gives the Quality of one grasp.")
      .def(py::init([](const py::iterable& qualities) {
             BatchQuality batch;
             for (const py::handle item : qualities) batch.results.push_back(item.cast<QualityResult>());
             return batch;
           }),
           py::arg("qualities"), "BatchQuality(qualities): the array view of a sequence of Quality objects.")
      .def("__len__", [](const BatchQuality& b) { return b.results.size(); })
      .def(
          "__getitem__",
          [](const BatchQuality& b, std::ptrdiff_t i) {
            const auto n = static_cast<std::ptrdiff_t>(b.results.size());
            if (i < 0) i += n;
            if (i < 0 || i >= n) throw py::index_error("BatchQuality index out of range");
            return b.results[static_cast<std::size_t>(i)];
          },
          py::arg("index"), "The Quality of grasp `index` (negative indices count from the end).")
      .def(
          "__iter__", [](const BatchQuality& b) { return py::make_iterator(b.results.begin(), b.results.end()); },
          py::keep_alive<0, 1>())
      .def_property_readonly("id", [](const BatchQuality& b) {
        std::vector<std::string> ids;
        for (const QualityResult& r : b.results) ids.push_back(r.evaluation.id);
        return ids;
      }, "the grasp ids (list of str)")
      .def_property_readonly("force_closure", [](const BatchQuality& b) {
        return b.column<bool>([](const QualityResult& r) { return r.quality().force_closure; });
      }, "(B,) bool: the origin is strictly inside the GWS")
      .def_property_readonly("q1", [](const BatchQuality& b) { return b.metric(Metric::kQ1); },
                             "(B,) float64 Ferrari-Canny Q1 (torques / torque_scale), 0 unless force closure")
      .def_property_readonly("qows", [](const BatchQuality& b) { return b.metric(Metric::kQows); },
                             "(B,) float64 Q_OWS, 0 unless force closure")
      .def_property_readonly("qellipsoid", [](const BatchQuality& b) { return b.metric(Metric::kQellipsoid); },
                             "(B,) float64 ellipsoid approximation of Q_OWS")
      .def_property_readonly("qtws", [](const BatchQuality& b) { return b.metric(Metric::kQtws); },
                             "(B,) float64 Q_TWS for the task wrenches given")
      .def_property_readonly("msv", [](const BatchQuality& b) { return b.metric(Metric::kMsv); },
                             "(B,) float64 smallest singular value of the grasp matrix")
      .def_property_readonly("isotropy", [](const BatchQuality& b) { return b.metric(Metric::kIsotropy); },
                             "(B,) float64 smallest over largest singular value of the grasp matrix")
      .def_property_readonly("resistance", [](const BatchQuality& b) { return b.metric(Metric::kResistance); },
                             "(B,) float64 largest multiple of the given wrench resisted, 0 unless force closure")
      .def_property_readonly("volume", [](const BatchQuality& b) { return b.metric(Metric::kVolume); },
                             "(B,) float64 6-D volume of the torque-scaled GWS")
      .def_property_readonly("status", [](const BatchQuality& b) {
        return b.column<std::int8_t>([](const QualityResult& r) { return static_cast<int>(r.quality().status); });
      }, "(B,) int8 codes of graspq.Status (graspq.Status(code).name is the record's 'status')")
      .def_property_readonly("time_us", [](const BatchQuality& b) {
        return b.column<double>([](const QualityResult& r) { return r.evaluation.time_us; });
      }, "(B,) float64 compute time per grasp in microseconds (object set-up excluded)")
      .def_property_readonly("facets_built", [](const BatchQuality& b) {
        return b.column<std::int64_t>([](const QualityResult& r) { return r.quality().facets_built; });
      }, "(B,) int64 hull facets the method built")
      .def_property_readonly("full_hull_facets", [](const BatchQuality& b) {
        return b.column<std::int64_t>([](const QualityResult& r) { return r.quality().full_hull_facets; });
      }, "(B,) int64 facets of the full hull (methods that build it; 0 otherwise)")
      .def_property_readonly("friction", [](const BatchQuality& b) {
        return b.column<double>([](const QualityResult& r) {
          return r.has_model ? r.evaluation.model.friction : std::numeric_limits<double>::quiet_NaN();
        });
      }, "(B,) float64 friction coefficient each grasp was evaluated with")
      .def_property_readonly("cone_edges", [](const BatchQuality& b) {
        return b.column<std::int32_t>([](const QualityResult& r) { return r.has_model ? r.evaluation.model.cone_edges : 0; });
      }, "(B,) int32 friction cone edges each grasp was evaluated with")
      .def_property_readonly("method", [](const BatchQuality& b) {
        std::vector<std::string> out;
        for (const QualityResult& r : b.results) out.emplace_back(toString(r.quality().method));
        return out;
      }, "the method name per grasp (list of str)")
      .def_property_readonly("message", [](const BatchQuality& b) {
        std::vector<std::optional<std::string>> out;
        for (const QualityResult& r : b.results) {
          out.push_back(r.quality().message.empty() ? std::nullopt : std::optional<std::string>(r.quality().message));
        }
        return out;
      }, "detail per grasp for a status other than 'ok' (list of str or None)")
      .def("to_dicts", [](const BatchQuality& b) {
        py::list out;
        for (const QualityResult& r : b.results) out.append(toPython(r.record()));
        return out;
      }, "The `graspq eval` records as dicts, in input order (key for key what the CLI writes).")
      .def("to_records", [](const BatchQuality& b) {
        std::vector<std::string> out;
        for (const QualityResult& r : b.results) out.push_back(r.record().dump());
        return out;
      }, "The `graspq eval` records as JSON lines (str), in input order, exactly as the CLI prints them.")
      .def("__repr__", [](const BatchQuality& b) {
        std::size_t closure = 0;
        for (const QualityResult& r : b.results) closure += r.quality().force_closure ? 1 : 0;
        return "BatchQuality(" + std::to_string(b.results.size()) + " grasps, " + std::to_string(closure) +
               " force closure)";
      });

  m.def(
      "_name_tables",
      [] {
        py::dict out;
        out["method"] = names(methodNames());
        out["metric"] = names(metricNames());
        out["status"] = names(qualityStatusNames());
        out["cone_convention"] = names(coneConventionNames());
        out["ows_model"] = names(owsModelNames());
        out["gws"] = names(gwsNormNames());
        out["contact_model"] = names(contactModelNames());
        out["ows_vertices"] = names(owsVerticesNames());
        out["admissible_cone"] = names(admissibleConeNames());
        out["hull_status"] = names(convexHullStatusNames());
        out["ellipsoid_status"] = names(ellipsoidStatusNames());
        out["sampler"] = py::make_tuple(std::string(toString(ContactSampler::kUniform)),
                                        std::string(toString(ContactSampler::kAntipodal)));
        out["ranking_metric"] = py::make_tuple(
            std::string(toString(RankingMetric::kQows)), std::string(toString(RankingMetric::kQ1)),
            std::string(toString(RankingMetric::kMsv)), std::string(toString(RankingMetric::kIsotropy)),
            std::string(toString(RankingMetric::kVolume)));
        return out;
      },
      "The C++ name tables ({kind: names in table order}); graspq.names' enums are checked against them.");
}

}  // namespace graspq::python
