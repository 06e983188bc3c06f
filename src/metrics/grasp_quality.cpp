#include "graspq/metrics/grasp_quality.h"

#include <array>

namespace graspq {
namespace {

constexpr std::array<NamedValue<QualityStatus>, 8> kStatusNames{{
    {QualityStatus::kOk, "ok"},
    {QualityStatus::kNotForceClosure, "not_force_closure"},
    {QualityStatus::kDegenerateInput, "degenerate_input"},
    {QualityStatus::kNumericalFailure, "numerical_failure"},
    {QualityStatus::kLimitExceeded, "limit_exceeded"},
    {QualityStatus::kTimeLimit, "time_limit"},
    {QualityStatus::kJawsMiss, "jaws_miss"},
    {QualityStatus::kJawsCannotClose, "jaws_cannot_close"},
}};

constexpr std::array<NamedValue<Metric>, 8> kMetricNames{{
    {Metric::kQ1, "q1"},
    {Metric::kQows, "qows"},
    {Metric::kQellipsoid, "qellipsoid"},
    {Metric::kQtws, "qtws"},
    {Metric::kMsv, "msv"},
    {Metric::kIsotropy, "isotropy"},
    {Metric::kResistance, "resistance"},
    {Metric::kVolume, "volume"},
}};

constexpr std::array<NamedValue<Method>, 6> kMethodNames{{
    {Method::kSupport, "support"},
    {Method::kPqh, "pqh"},
    {Method::kPaper, "paper"},
    {Method::kBrute, "brute"},
    {Method::kEllipsoidQhull, "ellipsoid-qhull"},
    {Method::kEllipsoidPartial, "ellipsoid-partial"},
}};

}  // namespace

std::span<const NamedValue<QualityStatus>> qualityStatusNames() { return kStatusNames; }
std::string_view toString(QualityStatus status) { return nameOf(qualityStatusNames(), status); }

std::span<const NamedValue<Metric>> metricNames() { return kMetricNames; }
std::string_view toString(Metric metric) { return nameOf(metricNames(), metric); }
Metric parseMetric(std::string_view name) { return parseName(metricNames(), name, "metric"); }

MetricSelection MetricSelection::only(Metric metric) {
  MetricSelection selection = none();
  selection.set(metric);
  return selection;
}

bool MetricSelection::has(Metric metric) const {
  switch (metric) {
    case Metric::kQ1: return q1;
    case Metric::kQows: return qows;
    case Metric::kQellipsoid: return qellipsoid;
    case Metric::kQtws: return qtws;
    case Metric::kMsv: return msv;
    case Metric::kIsotropy: return isotropy;
    case Metric::kResistance: return resistance;
    case Metric::kVolume: return volume;
  }
  return false;
}

void MetricSelection::set(Metric metric, bool on) {
  switch (metric) {
    case Metric::kQ1: q1 = on; break;
    case Metric::kQows: qows = on; break;
    case Metric::kQellipsoid: qellipsoid = on; break;
    case Metric::kQtws: qtws = on; break;
    case Metric::kMsv: msv = on; break;
    case Metric::kIsotropy: isotropy = on; break;
    case Metric::kResistance: resistance = on; break;
    case Metric::kVolume: volume = on; break;
  }
}

MetricSelection parseMetricList(std::string_view names, char separator) {
  MetricSelection selection = MetricSelection::none();
  while (!names.empty()) {
    const std::size_t end = names.find(separator);
    const std::string_view name = names.substr(0, end);
    if (!name.empty()) selection.set(parseMetric(name));
    if (end == std::string_view::npos) break;
    names.remove_prefix(end + 1);
  }
  return selection;
}

std::string metricList(const MetricSelection& metrics, std::string_view separator) {
  std::string out;
  for (const NamedValue<Metric>& row : metricNames()) {
    if (!metrics.has(row.value)) continue;
    if (!out.empty()) out += separator;
    out += row.name;
  }
  return out;
}

std::span<const NamedValue<Method>> methodNames() { return kMethodNames; }
std::string_view toString(Method method) { return nameOf(methodNames(), method); }
Method parseMethod(std::string_view name) { return parseName(methodNames(), name, "method"); }

MetricSelection methodMetrics(Method method) {
  switch (method) {
    case Method::kSupport:
    case Method::kBrute: return {.q1 = true, .qows = true, .qellipsoid = false, .qtws = true};
    case Method::kPqh: return MetricSelection::only(Metric::kQ1);
    case Method::kPaper: return MetricSelection::only(Metric::kQows);
    case Method::kEllipsoidQhull: return {.q1 = true, .qows = false, .qellipsoid = true, .qtws = false};
    case Method::kEllipsoidPartial: return MetricSelection::only(Metric::kQellipsoid);
  }
  return MetricSelection::none();
}

MetricSelection methodOptionalMetrics(Method method) {
  MetricSelection selection = MetricSelection::none();
  selection.msv = selection.isotropy = true;
  selection.resistance = selection.volume = method == Method::kSupport || method == Method::kBrute;
  return selection;
}

double GraspQuality::value(Metric metric) const { return const_cast<GraspQuality&>(*this).value(metric); }

double& GraspQuality::value(Metric metric) {
  switch (metric) {
    case Metric::kQ1: return q1;
    case Metric::kQows: return qows;
    case Metric::kQellipsoid: return qellipsoid;
    case Metric::kQtws: return qtws;
    case Metric::kMsv: return msv;
    case Metric::kIsotropy: return isotropy;
    case Metric::kResistance: return resistance;
    case Metric::kVolume: return volume;
  }
  return q1;
}

}  // namespace graspq
