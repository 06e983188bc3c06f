#include "graspq/grasp/robust.h"

#include "graspq/grasp/jaw.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "../common.h"

namespace graspq {

using detail::formatNumber;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegreesToRadians = kPi / 180.0;

void checkSigma(double sigma, const char* name, double most) {
  if (!(std::isfinite(sigma) && sigma >= 0.0)) {
    throw InputError(std::string(name) + " must be finite and >= 0, got " + formatNumber(sigma));
  }
  if (sigma > most) throw InputError(std::string(name) + " must be at most " + formatNumber(most) + ", got " + formatNumber(sigma));
}

/// A unit vector perpendicular to unit `n`.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d other = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(other).normalized();
}

/// The metrics of `metrics` in metricNames() order.
std::vector<Metric> selected(const MetricSelection& metrics) {
  std::vector<Metric> out;
  for (const NamedValue<Metric>& m : metricNames()) {
    if (metrics.has(m.value)) out.push_back(m.value);
  }
  return out;
}

/// One evaluated sample.
struct SampleResult {
  bool error = false;
  std::string message;  // of an error sample
  GraspQuality quality;
  double time_us = 0.0;
};

}  // namespace

void validateRobustOptions(const RobustOptions& options) {
  if (options.samples < 1) throw InputError("samples must be at least 1, got 0");
  if (options.samples > 1000000) {
    throw InputError("samples must be at most 1000000, got " + std::to_string(options.samples));
  }
  checkSigma(options.sigma_position, "sigma_position", std::numeric_limits<double>::max());
  checkSigma(options.sigma_rotation_deg, "sigma_rotation (degrees)", 180.0);
  checkSigma(options.sigma_friction, "sigma_friction", kRobustMaxFriction);
  checkSigma(options.sigma_normal_deg, "sigma_normal (degrees)", 180.0);
}

std::mt19937_64 robustGenerator(std::uint64_t seed, std::size_t grasp, std::size_t sample) {
  std::mt19937_64 per_grasp = sampleGenerator(seed, grasp);
  return sampleGenerator(per_grasp(), sample);
}

GraspPerturbation drawPerturbation(const RobustOptions& options, std::size_t grasp, std::size_t sample,
                                   std::size_t contacts) {
  std::mt19937_64 random = robustGenerator(options.seed, grasp, sample);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  GraspPerturbation p;
  Eigen::Vector3d axis;
  for (int k = 0; k < 3; ++k) axis[k] = normal(random);
  if (axis.norm() > 0.0) p.axis = axis.normalized();  // uniform on the sphere
  p.angle = options.sigma_rotation_deg * kDegreesToRadians * normal(random);
  for (int k = 0; k < 3; ++k) p.translation[k] = options.sigma_position * normal(random);
  p.friction_offset = options.sigma_friction * normal(random);
  p.normal_tilt.resize(contacts);
  p.normal_phase.resize(contacts);
  for (std::size_t i = 0; i < contacts; ++i) {
    p.normal_tilt[i] = options.sigma_normal_deg * kDegreesToRadians * normal(random);
    p.normal_phase[i] = phase(random);
  }
  return p;
}

GraspSpec realizePerturbedGrasp(const GraspedObject& object, const GraspSpec& nominal, double nominal_friction,
                                const GraspPerturbation& perturbation) {
  GraspSpec out = nominal;
  out.warnings.clear();
  out.contacts_without_normal.clear();  // the nominal grasp was snapped already
  // Contacts: the object moved by (R, t) about its centre of mass c, the contacts fixed in the
  // world, so in the object's frame a contact p is at R^T (p - c - t) + c; moved along the
  // surface to the closest surface point there, with that triangle's normal.
  if (!perturbation.identityPose()) {
    const Eigen::Vector3d& c = object.properties().center_of_mass;
    const Eigen::Matrix3d rotation = Eigen::AngleAxisd(perturbation.angle, perturbation.axis).toRotationMatrix();
    const SurfaceLocator& locator = object.surfaceLocator();
    if (out.jaw) {
      // A jaw grasp: the gripper stays where it is in the world, so in the object's frame its
      // centre moves as a contact would and its axis and approach turn by R^T; the jaws then
      // close again on the surface. Jaws that no longer close leave the contacts empty: the
      // sample is a failed grasp (perturbedJawFailure()).
      JawSpec& jaw = *out.jaw;
      jaw.center = rotation.transpose() * (jaw.center - c - perturbation.translation) + c;
      jaw.axis = (rotation.transpose() * jaw.axis).normalized();
      jaw.approach = (rotation.transpose() * jaw.approach).normalized();
      const JawClosure closure = closeJaws(locator, jaw);
      out.contacts.clear();
      if (closure.ok()) out.contacts.assign(closure.contacts.begin(), closure.contacts.end());
    } else {
      for (Contact& contact : out.contacts) {
      const Eigen::Vector3d in_object = rotation.transpose() * (contact.position - c - perturbation.translation) + c;
      const ClosestPoint closest = locator.closest(in_object);
      contact.position = closest.point.position;
      contact.normal = closest.point.normal;
      }
    }
  }
  for (std::size_t i = 0; i < out.contacts.size() && i < perturbation.normal_tilt.size(); ++i) {
    const double tilt = perturbation.normal_tilt[i];
    if (tilt == 0.0) continue;
    Contact& contact = out.contacts[i];
    const Eigen::Vector3d n = contact.normal.normalized();
    const Eigen::Vector3d u = perpendicular(n);
    const Eigen::Vector3d v = n.cross(u);
    const double phase = perturbation.normal_phase[i];
    const Eigen::Vector3d direction = std::cos(phase) * u + std::sin(phase) * v;
    contact.normal = (std::cos(tilt) * n + std::sin(tilt) * direction).normalized();
  }
  out.friction = nominal_friction;
  if (perturbation.friction_offset != 0.0) {
    out.friction = std::clamp(nominal_friction + perturbation.friction_offset, kRobustMinFriction, kRobustMaxFriction);
  }
  return out;
}

RobustStatistics robustStatistics(std::span<const double> values) {
  RobustStatistics s;
  if (values.empty()) return s;
  const double n = static_cast<double>(values.size());
  const double x0 = values.front();
  double shifted = 0.0;
  for (const double x : values) shifted += x - x0;
  s.mean = x0 + shifted / n;
  double squares = 0.0;
  for (const double x : values) squares += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(squares / n);
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  auto percentile = [&](double q) {
    const double h = (n - 1.0) * q;
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    const double fraction = h - static_cast<double>(lo);
    if (fraction == 0.0 || sorted[hi] == sorted[lo]) return sorted[lo];
    return sorted[lo] + fraction * (sorted[hi] - sorted[lo]);
  };
  s.p5 = percentile(0.05);
  s.p50 = percentile(0.5);
  return s;
}

std::vector<RobustEvaluation> evaluateRobust(const GraspedObject& object, std::span<const GraspSpec> grasps,
                                             const EvaluationOptions& defaults, const RobustOptions& robust,
                                             int threads, const ContactCheckOptions& check,
                                             std::span<const std::size_t> indices) {
  validateRobustOptions(robust);
  if (!indices.empty() && indices.size() != grasps.size()) {
    throw InputError("indices must be empty or one per grasp: " + std::to_string(indices.size()) + " for " +
                     std::to_string(grasps.size()) + " grasps");
  }
  const std::vector<GraspEvaluation> nominal = evaluateGrasps(object, grasps, defaults, threads, check);
  const std::size_t S = robust.samples;
  const bool moves = robust.sigma_position > 0.0 || robust.sigma_rotation_deg > 0.0;
  if (moves) object.surfaceLocator();  // before the parallel loop
  // The perturbed frictions need no new OWS (it keeps the nominal mu); the nominal grasps'
  // object set-up was done by evaluateGrasps.
  std::vector<RobustEvaluation> out(grasps.size());
  std::vector<GraspSpec> bases(grasps.size());
  std::vector<EvaluationOptions> options(grasps.size(), defaults);
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    out[g].nominal = nominal[g];
    out[g].samples = S;
    if (!nominal[g].ok()) continue;
    GraspSpec& base = bases[g];
    base = grasps[g];
    base.contacts = nominal[g].contacts;
    base.contacts_without_normal.clear();
    base.warnings.clear();
    options[g] = resolveGraspOptions(grasps[g], defaults, object);
    options[g].ows_friction = options[g].friction.friction;
  }
  std::vector<SampleResult> results(grasps.size() * S);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, results.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t k = range.begin(); k != range.end(); ++k) {
                          const std::size_t g = k / S, s = k % S;
                          if (!nominal[g].ok()) continue;
                          SampleResult& r = results[k];
                          try {
                            const GraspPerturbation p = drawPerturbation(
                                robust, indices.empty() ? g : indices[g], s, bases[g].contacts.size());
                            const GraspSpec sample =
                                realizePerturbedGrasp(object, bases[g], nominal[g].model.friction, p);
                            // What evaluateGrasp() does without a contact check (whose set-up
                            // reads every vertex) or snapping (the contacts lie on the surface):
                            // the grasp's own options, then the timed evaluation.
                            if (sample.jaw && sample.contacts.empty()) {  // the jaws did not close
                              r.quality = GraspQuality{};
                              r.quality.status = QualityStatus::kNotForceClosure;
                              continue;
                            }
                            const EvaluationOptions sample_options = resolveGraspOptions(sample, options[g]);
                            const auto start = std::chrono::steady_clock::now();
                            r.quality = object.evaluate(sample.contacts, sample_options);
                            r.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
                                            .count();
                            const QualityStatus status = r.quality.status;
                            if (status != QualityStatus::kOk && status != QualityStatus::kNotForceClosure) {
                              r.error = true;
                              r.message = std::string(toString(status)) + ": " + r.quality.message;
                            }
                          } catch (const InputError& e) {
                            r.error = true;
                            r.message = std::string("error: ") + e.what();
                          }
                        }
                      });
  });
  const std::vector<Metric> metrics = selected(defaults.metrics);
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    RobustEvaluation& e = out[g];
    if (!e.nominal.ok()) continue;
    e.values.assign(metricNames().size(), {});
    for (std::size_t s = 0; s < S; ++s) {
      const SampleResult& r = results[g * S + s];
      e.time_us += r.time_us;
      if (r.error) {
        if (e.errors++ == 0) e.first_error = "sample " + std::to_string(s) + ": " + r.message;
        continue;
      }
      ++e.evaluated;
      if (r.quality.force_closure) ++e.force_closure;
      for (const Metric m : metrics) e.values[static_cast<std::size_t>(m)].push_back(r.quality.value(m));
    }
  }
  return out;
}

nlohmann::ordered_json robustRecord(const RobustEvaluation& evaluation, const MetricSelection& metrics) {
  nlohmann::ordered_json record = evaluationRecord(evaluation.nominal, metrics);
  if (!evaluation.nominal.ok()) return record;
  nlohmann::ordered_json robust;
  robust["samples"] = evaluation.samples;
  robust["evaluated"] = evaluation.evaluated;
  robust["errors"] = evaluation.errors;
  if (evaluation.errors > 0) robust["first_error"] = evaluation.first_error;
  robust["p_force_closure"] =
      evaluation.evaluated > 0 ? nlohmann::ordered_json(evaluation.pForceClosure()) : nlohmann::ordered_json(nullptr);
  for (const NamedValue<Metric>& m : metricNames()) {
    if (!metrics.has(m.value)) continue;
    const std::vector<double>& values = evaluation.values[static_cast<std::size_t>(m.value)];
    if (values.empty()) {
      robust[std::string(m.name)] = nullptr;
      continue;
    }
    const RobustStatistics s = robustStatistics(values);
    robust[std::string(m.name)] = {{"mean", s.mean}, {"std", s.std}, {"p5", s.p5}, {"p50", s.p50}};
  }
  robust["time_us"] = evaluation.time_us;
  record["robust"] = robust;
  return record;
}

}  // namespace graspq
