// Test helpers around the evaluation options.
#pragma once

#include "graspq/grasp/grasped_object.h"

namespace graspq::testing {

/// `options` with the friction model `model`.
inline EvaluationOptions withModel(EvaluationOptions options, const FrictionModel& model) {
  options.friction = model;
  return options;
}

}  // namespace graspq::testing
