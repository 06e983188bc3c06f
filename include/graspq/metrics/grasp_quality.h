/// @file
/// @brief The result every grasp-quality method returns: values, status, method, effort; the
/// metric and status names shared by the command line, Python and the records.
#pragma once

#include <chrono>
#include <cstddef>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

#include "graspq/names.h"

namespace graspq {

/// Why a method stopped (docs/design.md section 3: never silently wrong).
enum class QualityStatus {
  kOk,                ///< force closure; the requested metrics are exact
  kNotForceClosure,   ///< the origin is not strictly inside the GWS (includes rank < 6); metrics 0
  kDegenerateInput,   ///< the input cannot define the metric (for example an empty OWS)
  kNumericalFailure,  ///< the hull computation failed; message says how; metrics 0
  /// the grasp needs more GWS points or hull facets than the limits allow (EvaluationOptions::
  /// max_points, max_facets); message says which limit and how to raise it; metrics 0
  kLimitExceeded,
  /// the method was stopped at the per-grasp time limit (EvaluationOptions::time_limit_ms);
  /// metrics 0
  kTimeLimit,
  /// a jaw grasp (grasp/jaw.h) whose jaws meet no surface between them: no contact; metrics 0
  kJawsMiss,
  /// a jaw grasp whose jaws cannot close on the object: a jaw starts inside it (the object is
  /// wider than the jaws' width along their axis there); metrics 0
  kJawsCannotClose,
};

/// "ok", "not_force_closure", "degenerate_input", "numerical_failure", "limit_exceeded",
/// "time_limit", "jaws_miss", "jaws_cannot_close".
std::span<const NamedValue<QualityStatus>> qualityStatusNames();
std::string_view toString(QualityStatus status);

/// The moment a method must stop (QualityStatus::kTimeLimit); kNoDeadline: never.
using Deadline = std::chrono::steady_clock::time_point;
inline constexpr Deadline kNoDeadline = Deadline::max();
/// now() is past `deadline` (never for kNoDeadline, without reading the clock).
inline bool pastDeadline(Deadline deadline) {
  return deadline != kNoDeadline && std::chrono::steady_clock::now() > deadline;
}

/// A grasp metric.
enum class Metric {
  kQ1,          ///< Ferrari-Canny Q1 (largest ball in the torque-scaled GWS)
  kQows,        ///< Q_OWS (largest inflation of the OWS inside the GWS)
  kQellipsoid,  ///< largest inflation of the OWS's enclosing ellipsoid (Borst et al.; approximate)
  kQtws,        ///< largest inflation of a task wrench space (given as points) inside the GWS
  kMsv,         ///< smallest singular value of the grasp matrix G (Dex-Net's min_singular)
  kIsotropy,    ///< smallest over largest singular value of G (Dex-Net's grasp_isotropy)
  kResistance,  ///< largest multiple t of a given wrench w with -t w in the GWS (resisted)
  kVolume,      ///< 6-D volume of the torque-scaled GWS (GraspIt!'s volume, Dex-Net's wrench_volume)
};

/// "q1", "qows", "qellipsoid", "qtws", "msv", "isotropy", "resistance", "volume", in this order
/// (the order of records and tables).
std::span<const NamedValue<Metric>> metricNames();
std::string_view toString(Metric metric);
/// @throws InputError "unknown metric 'x' (available: q1, qows, qellipsoid, qtws)".
Metric parseMetric(std::string_view name);

/// Which metrics to compute.
struct MetricSelection {
  bool q1 = true;           ///< Metric::kQ1
  bool qows = true;         ///< Metric::kQows
  bool qellipsoid = false;  ///< Metric::kQellipsoid
  bool qtws = false;        ///< Metric::kQtws
  bool msv = false;         ///< Metric::kMsv
  bool isotropy = false;    ///< Metric::kIsotropy
  bool resistance = false;  ///< Metric::kResistance
  bool volume = false;      ///< Metric::kVolume

  /// No metric at all.
  static MetricSelection none() { return {false, false, false, false, false, false, false, false}; }
  /// Just `metric`.
  static MetricSelection only(Metric metric);
  bool has(Metric metric) const;
  void set(Metric metric, bool on = true);
  bool empty() const { return !q1 && !qows && !qellipsoid && !qtws && !msv && !isotropy && !resistance && !volume; }
  bool operator==(const MetricSelection&) const = default;
};

/// "q1,qows" (or any other separator) -> a selection; empty names are skipped.
/// @throws InputError naming an unknown metric.
MetricSelection parseMetricList(std::string_view names, char separator = ',');
/// The selected metrics' names in metricNames() order, joined by `separator`.
std::string metricList(const MetricSelection& metrics, std::string_view separator = ",");

/// How a grasp's quality is computed (docs/design.md section 2).
enum class Method {
  kSupport,           ///< exact, fastest: partial hull keyed by o_F / h_K(n_F) (q1, qows, qtws)
  kPqh,               ///< partial QuickHull of Liu and Carpin (q1)
  kPaper,             ///< Algorithm 1 of Liu and Carpin's OWS paper (qows)
  kBrute,             ///< the whole GWS by qhull: the reference (q1, qows, qtws)
  kEllipsoidQhull,    ///< the OWS's enclosing ellipsoid inflated in the full hull (q1, qellipsoid)
  kEllipsoidPartial,  ///< the same ellipsoid by the partial hull (qellipsoid)
};

/// "support", "pqh", "paper", "brute", "ellipsoid-qhull", "ellipsoid-partial": fastest exact first.
std::span<const NamedValue<Method>> methodNames();
std::string_view toString(Method method);
/// @throws InputError "unknown method 'x' (available: support, pqh, ...)".
Method parseMethod(std::string_view name);
/// The metrics a method computes by default (qtws only with task wrenches).
MetricSelection methodMetrics(Method method);
/// The metrics a method computes when asked, besides methodMetrics(): msv and isotropy (of the
/// grasp matrix, by every method), resistance (support and brute; needs a wrench), volume
/// (support and brute, both by qhull's full hull).
MetricSelection methodOptionalMetrics(Method method);

/// The names, for messages and test output.
inline std::ostream& operator<<(std::ostream& out, QualityStatus status) { return out << toString(status); }
inline std::ostream& operator<<(std::ostream& out, Metric metric) { return out << toString(metric); }
inline std::ostream& operator<<(std::ostream& out, Method method) { return out << toString(method); }

/// One grasp's quality.
struct GraspQuality {
  QualityStatus status = QualityStatus::kOk;
  bool force_closure = false;
  double q1 = 0.0;    ///< min_j o_j over the torque-scaled GWS facets; 0 unless force closure
  /// min_j o_j / h_OWS(n_j) (Strandberg and Wahlberg's Q_OWS); 0 unless force closure
  double qows = 0.0;
  double qellipsoid = 0.0;  ///< min_j o_j / h_E(n_j), E the OWS's enclosing ellipsoid; <= qows
  double qtws = 0.0;        ///< min_j o_j / h_TWS(n_j); 0 unless force closure
  /// sigma_6(G), G the 6 x N matrix of the GWS points as columns (docs/design.md, "Grasp
  /// matrix"); for every grasp, force closure or not (0 when N < 6)
  double msv = 0.0;
  double isotropy = 0.0;    ///< sigma_6(G) / sigma_1(G); for every grasp
  /// max { t : -t w in GWS } for the given wrench w (min_j o_j / (n_j . -w) over facets with
  /// n_j . -w > 0; w != 0); 0 unless force closure
  double resistance = 0.0;
  /// the 6-D volume of the torque-scaled GWS (qhull's, of the full hull); for every grasp, 0 when
  /// the GWS is flat (rank < 6)
  double volume = 0.0;
  Method method = Method::kSupport;  ///< the method that computed this
  std::size_t facets_built = 0;      ///< facets the method created (0 for qhull-free formulas)
  std::size_t full_hull_facets = 0;  ///< facets of the full GWS when it was built
  std::string message;       ///< detail for a status other than kOk

  /// The value of `metric`.
  double value(Metric metric) const;
  /// The field of `metric`, to be written by the method that computes it.
  double& value(Metric metric);
};

}  // namespace graspq
