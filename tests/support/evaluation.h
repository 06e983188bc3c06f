// Test helpers around the evaluation options.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "graspq/grasp/grasped_object.h"
#include "support/shapes.h"

namespace graspq::testing {

/// |a - b| relative to the larger of |a| and |b|: how the methods' values are compared.
inline double relativeDifference(double a, double b) { return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300}); }

/// `options` with the friction model `model`.
inline EvaluationOptions withModel(EvaluationOptions options, const FrictionModel& model) {
  options.friction = model;
  return options;
}

/// A grasp in force closure with its brute-force quality, the reference a method is checked on.
struct ReferenceGrasp {
  std::vector<Contact> contacts;
  GraspQuality brute;
};

/// Grasps of `n` random contacts on the object (randomContacts), drawn until `wanted` of them are in
/// force closure by brute force under `model` or `trials` have been drawn; those, with the brute
/// force quality.
inline std::vector<ReferenceGrasp> forceClosureGrasps(const GraspedObject& object, const FrictionModel& model, int n,
                                                      int wanted, int trials, std::mt19937_64& random) {
  std::vector<ReferenceGrasp> grasps;
  EvaluationOptions options;
  options.method = Method::kBrute;
  for (int trial = 0; trial < trials && static_cast<int>(grasps.size()) < wanted; ++trial) {
    std::vector<Contact> contacts = randomContacts(object.mesh(), n, random);
    GraspQuality brute = object.evaluate(contacts, withModel(options, model));
    if (brute.force_closure) grasps.push_back({std::move(contacts), std::move(brute)});
  }
  return grasps;
}

}  // namespace graspq::testing
