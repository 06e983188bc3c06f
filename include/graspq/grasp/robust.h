/// @file
/// @brief Robust grasp quality: the statistics of a grasp's metrics over perturbed copies of it
/// (object pose, contact friction, contact normals), each sample evaluated by the evaluation
/// layer (grasp/evaluation.h). The perturbation model and its defaults: docs/robust.md.
///
/// Determinism: sample s of the grasp at index g is drawn from robustGenerator(seed, g, s) alone,
/// so what is drawn does not depend on the thread count, on the other grasps or on S (S = 100
/// extends S = 50), and the statistics are reduced in sample order.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/grasp/evaluation.h"

namespace graspq {

/// The lower and upper bounds of a perturbed friction coefficient (docs/robust.md): the draw
/// mu + sigma_friction z is clamped to [kRobustMinFriction, kRobustMaxFriction].
inline constexpr double kRobustMinFriction = 1e-3;
inline constexpr double kRobustMaxFriction = 1e6;

/// The perturbation model of robust quality. Every sigma is >= 0 and finite; 0 switches that
/// perturbation off. All sigmas 0: every sample is the nominal grasp.
struct RobustOptions {
  std::size_t samples = 50;         ///< S >= 1 perturbed copies per grasp
  double sigma_position = 0.0;      ///< object translation, per axis, in the mesh's length unit
  double sigma_rotation_deg = 0.0;  ///< object rotation angle about the centre of mass, degrees
  double sigma_friction = 0.0;      ///< friction coefficient, absolute
  double sigma_normal_deg = 0.0;    ///< tilt of each contact normal, degrees
  std::uint64_t seed = 1;
};

/// @throws InputError naming the parameter: samples 0 (or above 1e6), a sigma negative or not
/// finite, a rotation or normal sigma above 180 degrees.
void validateRobustOptions(const RobustOptions& options);

/// The generator of sample `sample` of the grasp at index `grasp`: sampleGenerator(g, sample)
/// with g the first draw of sampleGenerator(seed, grasp) (the evaluation layer's one seeding
/// scheme, applied twice).
std::mt19937_64 robustGenerator(std::uint64_t seed, std::size_t grasp, std::size_t sample);

/// One sample's draws. The object moves x -> c + rotation (x - c) + translation (c the centre of
/// mass) while the contacts stay where the gripper put them.
struct GraspPerturbation {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< uniform on the sphere
  double angle = 0.0;                               ///< radians, ~ N(0, sigma_rotation)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< ~ N(0, sigma_position^2 I)
  double friction_offset = 0.0;  ///< ~ N(0, sigma_friction^2), added to the grasp's mu
  /// Per contact: the tilt angle (radians, ~ N(0, sigma_normal)) and the direction of the tilt
  /// around the normal (uniform in [0, 2 pi)).
  std::vector<double> normal_tilt;
  std::vector<double> normal_phase;
  /// The pose is the identity (no rotation, no translation): the contacts are kept as given.
  bool identityPose() const { return angle == 0.0 && translation == Eigen::Vector3d::Zero(); }
};

/// Draws sample `sample` of grasp `grasp` (robustGenerator), for a grasp of `contacts` contacts.
/// The draws are made in a fixed order whatever the sigmas (axis, angle, translation, friction,
/// then per contact tilt and phase), each standard draw then multiplied by its sigma.
GraspPerturbation drawPerturbation(const RobustOptions& options, std::size_t grasp, std::size_t sample,
                                   std::size_t contacts);

/// THE per-sample step: the grasp `nominal` (its contacts as evaluated, after snapping; its
/// friction resolved) realised on the object perturbed by `perturbation`. For contacts: each
/// position is moved into the object's frame (inverse pose), moved along the surface to the
/// closest surface point and takes that triangle's outward normal (skipped for an identity
/// pose); the normal is then tilted (when its tilt is not 0); the friction is mu +
/// friction_offset clamped to [kRobustMinFriction, kRobustMaxFriction] (when the offset is not
/// 0). Returns the perturbed grasp with "friction" set. A grasp of another kind (a gripper
/// whose contacts come from closing it on the surface) is realised here too: it re-closes on the
/// perturbed object.
GraspSpec realizePerturbedGrasp(const GraspedObject& object, const GraspSpec& nominal, double nominal_friction,
                                const GraspPerturbation& perturbation);

/// The statistics of one metric over the samples that were evaluated.
struct RobustStatistics {
  double mean = 0.0;  ///< x0 + sum(x_i - x0) / n (exact when every x_i equals x0)
  double std = 0.0;   ///< population standard deviation, sqrt(sum (x_i - mean)^2 / n)
  double p5 = 0.0;    ///< percentiles by linear interpolation (numpy's default)
  double p50 = 0.0;
};

/// robustStatistics() of `values` (n >= 1; all zero for none).
RobustStatistics robustStatistics(std::span<const double> values);

/// One grasp's robust evaluation.
struct RobustEvaluation {
  GraspEvaluation nominal;  ///< as evaluateGrasps() gives it (its error: no samples were drawn)
  std::size_t samples = 0;  ///< S
  /// Samples evaluated: S minus the error samples (an InputError, or a status other than ok
  /// and not_force_closure: numerical failure, degenerate input, a work limit).
  std::size_t evaluated = 0;
  std::size_t force_closure = 0;  ///< of those, force closure
  std::size_t errors = 0;
  std::string first_error;  ///< "sample <s>: <status>: <message>" of the first error sample
  /// The metric values of every evaluated sample, in sample order, per selected metric (indexed
  /// by Metric; empty for a metric not selected). Not force closure: the metric's value as
  /// evaluate() gives it (0 for q1, qows, qellipsoid, qtws, resistance).
  std::vector<std::vector<double>> values;
  double time_us = 0.0;  ///< sum of the samples' own evaluation time (set-up excluded)
  double pForceClosure() const {
    return evaluated > 0 ? static_cast<double>(force_closure) / static_cast<double>(evaluated) : 0.0;
  }
};

/// Evaluates each grasp (evaluateGrasps(): contact check, snapping) and S perturbed copies of
/// every valid one, each copy as evaluateGrasp() does without the contact check (the copies lie on
/// the surface by construction): GraspedObject::evaluate() with the grasp's options resolved from
/// `defaults`, its own friction set (the OWS keeps the nominal friction, docs/robust.md), in parallel over (grasp, sample) in a task arena
/// of `threads` threads (0: every core). `indices` (empty: positions 0, 1, ...) are the grasps'
/// indices in the seeding scheme. Identical results for any thread count but for time_us.
/// @throws InputError for invalid options (before anything is evaluated).
std::vector<RobustEvaluation> evaluateRobust(const GraspedObject& object, std::span<const GraspSpec> grasps,
                                             const EvaluationOptions& defaults, const RobustOptions& robust,
                                             int threads = 0, const ContactCheckOptions& check = {},
                                             std::span<const std::size_t> indices = {});

/// The `graspq robust` record: evaluationRecord() of the nominal grasp plus "robust": {"samples",
/// "evaluated", "errors", ["first_error"], "p_force_closure", then per selected metric {"mean",
/// "std", "p5", "p50"} (null when no sample was evaluated), "time_us"}. An invalid nominal grasp
/// gives its error record.
nlohmann::ordered_json robustRecord(const RobustEvaluation& evaluation, const MetricSelection& metrics);

}  // namespace graspq
