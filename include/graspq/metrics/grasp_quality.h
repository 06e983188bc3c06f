/// @file
/// @brief The result every grasp-quality method returns: values, status, method, effort.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace graspq {

/// Why a method stopped (DESIGN.md section 3: never silently wrong).
enum class QualityStatus {
  kOk,                ///< force closure; the requested metrics are exact
  kNotForceClosure,   ///< the origin is not strictly inside the GWS (includes rank < 6); metrics 0
  kDegenerateInput,   ///< the input cannot define the metric (for example an empty OWS)
  kNumericalFailure,  ///< the hull computation failed; message says how; metrics 0
};

std::string_view toString(QualityStatus status);

/// Which metrics to compute.
struct MetricSelection {
  bool q1 = true;           ///< Ferrari-Canny Q1 (largest ball in the torque-scaled GWS)
  bool qows = true;         ///< Q_OWS (largest inflation of the OWS inside the GWS)
  bool qellipsoid = false;  ///< largest inflation of the OWS's enclosing ellipsoid (Borst et al.; approximate)
  bool qtws = false;        ///< largest inflation of a task wrench space (given as points) inside the GWS
};

/// One grasp's quality.
struct GraspQuality {
  QualityStatus status = QualityStatus::kOk;
  bool force_closure = false;
  double q1 = 0.0;    ///< min_j o_j over the torque-scaled GWS facets; 0 unless force closure
  double qows = 0.0;  ///< min_j o_j / h_OWS(n_j) (Eq. 3 of the seed paper); 0 unless force closure
  double qellipsoid = 0.0;  ///< min_j o_j / h_E(n_j), E the OWS's enclosing ellipsoid; <= qows
  double qtws = 0.0;        ///< min_j o_j / h_TWS(n_j); 0 unless force closure
  std::string method;        ///< "brute", ...
  std::size_t facets_built = 0;      ///< facets the method created (0 for qhull-free formulas)
  std::size_t full_hull_facets = 0;  ///< facets of the full GWS when it was built
  std::string message;       ///< detail for a status other than kOk
};

}  // namespace graspq
