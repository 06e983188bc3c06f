// One keyed minimum of a partial-hull engine (PartialHull or ImplicitHull: both are HullCores)
// into a grasp's result, for the l1 and the L-infinity evaluations (src/metrics/support_method.cpp,
// src/metrics/linf_quality.cpp).
#pragma once

#include <optional>
#include <string>

#include "graspq/hull/hull_core.h"
#include "graspq/metrics/force_closure.h"
#include "graspq/metrics/grasp_quality.h"

namespace graspq::detail {

/// Every metric 0 and not force closure.
inline void clearMetrics(GraspQuality& result) {
  result.force_closure = false;
  result.q1 = result.qows = result.qellipsoid = result.qtws = result.resistance = 0.0;
}

/// A failed result: every metric 0, not force closure, and a message of `what`, the engine's
/// status and its own message.
template <class Engine>
void setEngineFailure(GraspQuality& result, const Engine& engine, PartialHullStatus status, const std::string& what) {
  // kOk here: stopped without converging, a failure
  result.status = status == PartialHullStatus::kOk ? QualityStatus::kNumericalFailure : qualityStatusOf(status);
  clearMetrics(result);
  const std::string& detail = engine.message();
  result.message = what + ": " + std::string(toString(status)) + (detail.empty() ? "" : " (" + detail + ")");
}

/// engine.minimize(key), with the facets built so far recorded in the result: the minimum, or
/// nullopt (after setEngineFailure) when the engine stopped without converging.
template <class Engine>
std::optional<double> keyedMinimum(Engine& engine, const FacetKey& key, GraspQuality& result, const std::string& what) {
  const MinimizeResult r = engine.minimize(key);
  result.facets_built = engine.facetsBuilt();
  if (r.status != PartialHullStatus::kOk || !r.converged) {
    setEngineFailure(result, engine, r.status, what);
    return std::nullopt;
  }
  return r.key;
}

}  // namespace graspq::detail
