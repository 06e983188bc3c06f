#include "graspq/metrics/grasp_quality.h"

namespace graspq {

std::string_view toString(QualityStatus status) {
  switch (status) {
    case QualityStatus::kOk: return "ok";
    case QualityStatus::kNotForceClosure: return "not_force_closure";
    case QualityStatus::kDegenerateInput: return "degenerate_input";
    case QualityStatus::kNumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

}  // namespace graspq
