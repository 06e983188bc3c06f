#include "graspq/planning/plan.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_group.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>

#include "graspq/grasp/evaluation.h"
#include "graspq/grasp/jaw.h"
#include "graspq/grasp/quality_record.h"

namespace graspq {
namespace {

/// The value a grasp is ranked by.
double rankValue(const GraspQuality& quality, RankingMetric metric) {
  switch (metric) {
    case RankingMetric::kQ1: return quality.q1;
    case RankingMetric::kMsv: return quality.msv;
    case RankingMetric::kIsotropy: return quality.isotropy;
    case RankingMetric::kVolume: return quality.volume;
    case RankingMetric::kQows: break;
  }
  return quality.qows;
}

/// The ranking's strict total order: larger value first, then smaller candidate index.
bool ranksBefore(double value_a, std::size_t index_a, double value_b, std::size_t index_b) {
  return value_a != value_b ? value_a > value_b : index_a < index_b;
}

/// The best K grasps seen so far, in a heap whose front is the worst of them: a grasp enters only
/// if it ranks before that one, which it then replaces. O(K) memory, O(log K) per entry.
class TopGrasps {
 public:
  TopGrasps(std::size_t capacity, RankingMetric metric) : capacity_(capacity), metric_(metric) {
    heap_.reserve(capacity);
  }

  /// Whether a grasp of this value and index would enter (so that a caller builds it only then).
  bool admits(double value, std::size_t index) const {
    return heap_.size() < capacity_ || ranksBefore(value, index, valueOf(heap_.front()), heap_.front().candidate);
  }
  void offer(PlannedGrasp grasp) {
    if (!admits(valueOf(grasp), grasp.candidate)) return;
    const auto worse_first = [this](const PlannedGrasp& a, const PlannedGrasp& b) {
      return ranksBefore(valueOf(a), a.candidate, valueOf(b), b.candidate);
    };
    if (heap_.size() == capacity_) {
      std::pop_heap(heap_.begin(), heap_.end(), worse_first);
      heap_.pop_back();
    }
    heap_.push_back(std::move(grasp));
    std::push_heap(heap_.begin(), heap_.end(), worse_first);
  }
  /// The kept grasps, best first (empties this).
  std::vector<PlannedGrasp> takeSorted() {
    std::sort(heap_.begin(), heap_.end(), [this](const PlannedGrasp& a, const PlannedGrasp& b) {
      return ranksBefore(valueOf(a), a.candidate, valueOf(b), b.candidate);
    });
    return std::move(heap_);
  }
  /// The kept grasps in heap order (empties this).
  std::vector<PlannedGrasp> takeUnsorted() { return std::move(heap_); }

 private:
  double valueOf(const PlannedGrasp& grasp) const { return rankValue(grasp.quality, metric_); }
  std::size_t capacity_;
  RankingMetric metric_;
  std::vector<PlannedGrasp> heap_;
};

/// What one thread has seen: its own top K and counters (merged after the loop).
struct WorkerState {
  explicit WorkerState(std::size_t top, RankingMetric metric) : best(top, metric) {}
  TopGrasps best;
  std::size_t candidates = 0, evaluated = 0, force_closure = 0, not_force_closure = 0, failed = 0;
  std::size_t too_close = 0, ray_missed = 0, jaws = 0;
};

const PlanOptions& validated(const PlanOptions& options) {
  validatePlanOptions(options);
  return options;
}

bool tooClose(const std::vector<Contact>& contacts, double min_separation) {
  if (min_separation <= 0.0) return false;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    for (std::size_t j = i + 1; j < contacts.size(); ++j) {
      if ((contacts[i].position - contacts[j].position).norm() < min_separation) return true;
    }
  }
  return false;
}

}  // namespace

namespace {
constexpr std::array<NamedValue<ContactSampler>, 2> kSamplerNames{{
    {ContactSampler::kUniform, "uniform"},
    {ContactSampler::kAntipodal, "antipodal"},
}};
constexpr std::array<NamedValue<Gripper>, 2> kGripperNames{{
    {Gripper::kContacts, "contacts"},
    {Gripper::kJaw, "jaw"},
}};
constexpr std::array<NamedValue<RankingMetric>, 5> kRankingMetricNames{{
    {RankingMetric::kQows, "qows"},
    {RankingMetric::kQ1, "q1"},
    {RankingMetric::kMsv, "msv"},
    {RankingMetric::kIsotropy, "isotropy"},
    {RankingMetric::kVolume, "volume"},
}};
}  // namespace

ContactSampler parseContactSampler(std::string_view name) {
  return parseName(std::span<const NamedValue<ContactSampler>>(kSamplerNames), name, "sampler");
}

RankingMetric parseRankingMetric(std::string_view name) {
  return parseName(std::span<const NamedValue<RankingMetric>>(kRankingMetricNames), name, "ranking metric");
}

Gripper parseGripper(std::string_view name) {
  return parseName(std::span<const NamedValue<Gripper>>(kGripperNames), name, "gripper");
}

std::string_view toString(Gripper gripper) { return nameOf(std::span<const NamedValue<Gripper>>(kGripperNames), gripper); }

std::string_view toString(ContactSampler sampler) {
  return nameOf(std::span<const NamedValue<ContactSampler>>(kSamplerNames), sampler);
}

std::string_view toString(RankingMetric metric) {
  return nameOf(std::span<const NamedValue<RankingMetric>>(kRankingMetricNames), metric);
}

void validatePlanOptions(const PlanOptions& options) {
  if (options.contacts < 1)
    throw InputError("a grasp needs at least 1 contact, got contacts " + std::to_string(options.contacts));
  if (options.samples < 1) throw InputError("samples must be at least 1");
  if (options.top < 1) throw InputError("top must be at least 1");
  if (options.threads < 0)
    throw InputError("threads must be >= 1 (or 0 for the hardware concurrency), got " +
                     std::to_string(options.threads));
  if (!std::isfinite(options.min_separation) || options.min_separation < 0.0) {
    throw InputError("min separation must be finite and >= 0");
  }
  if (options.chunk < 1) throw InputError("the planning chunk must be at least 1 candidate");
  if (options.sampler == ContactSampler::kAntipodal && (options.contacts < 2 || options.contacts > 3)) {
    throw InputError("the antipodal sampler draws 2 or 3 contacts, got contacts " + std::to_string(options.contacts) +
                     " (use the uniform sampler)");
  }
  if (options.gripper == Gripper::kJaw) {
    if (options.sampler != ContactSampler::kAntipodal || options.contacts != 2) {
      throw InputError("jaw grasps are drawn by the antipodal sampler with 2 contacts");
    }
    if (!(std::isfinite(options.max_width) && options.max_width > 0.0)) {
      throw InputError("jaw grasps need a max width that is finite and > 0, got " + std::to_string(options.max_width));
    }
    if (options.jaw_margin && !(std::isfinite(*options.jaw_margin) && *options.jaw_margin >= 0.0)) {
      throw InputError("the jaw margin must be finite and >= 0");
    }
  }
  validateFrictionModel(options.friction);
  validateFrictionModel(candidateFriction(options));
}

FrictionModel candidateFriction(const PlanOptions& options) {
  FrictionModel model = options.friction;
  if (options.gripper == Gripper::kJaw) model.contact = options.jaw_contact_model;
  return model;
}

std::mt19937_64 candidateGenerator(std::uint64_t seed, std::size_t index) { return sampleGenerator(seed, index); }

CandidateDrawer::CandidateDrawer(const GraspedObject& object, const PlanOptions& options)
    : object_(object),
      options_(validated(options)),
      sampler_(object.mesh(), object.properties()),
      // Far below any mesh feature, far above the rounding of a ray's own starting triangle.
      self_hit_distance_(1e-9 * object.properties().rho) {
  if (options_.sampler == ContactSampler::kAntipodal) locator_ = &object_.surfaceLocator();
  jaw_margin_ = options_.jaw_margin.value_or(0.05 * object.properties().rho);
}

Candidate CandidateDrawer::draw(std::size_t index) const {
  std::mt19937_64 random = candidateGenerator(options_.seed, index);
  Candidate candidate;
  candidate.contacts.reserve(static_cast<std::size_t>(options_.contacts));
  const SurfacePoint first = sampler_.sample(random);
  candidate.contacts.push_back({first.position, first.normal});
  if (options_.sampler == ContactSampler::kUniform) {
    for (int k = 1; k < options_.contacts; ++k) {
      const SurfacePoint p = sampler_.sample(random);
      candidate.contacts.push_back({p.position, p.normal});
    }
  } else {
    // Inward axis u = -n and a direction uniform over the cone's cross-section at unit distance
    // (a disc of radius mu): u + mu sqrt(r) (cos phi t1 + sin phi t2).
    const Eigen::Vector3d axis = -first.normal;
    Eigen::Vector3d t1, t2;
    tangentBasis(axis, t1, t2);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int k = 1; k < options_.contacts; ++k) {
      const double radius = options_.friction.friction * std::sqrt(uniform(random));
      const double angle = 2.0 * std::numbers::pi * uniform(random);
      const Eigen::Vector3d direction = axis + radius * (std::cos(angle) * t1 + std::sin(angle) * t2);
      const std::vector<RayHit> hits = locator_->rayHits(first.position, direction, self_hit_distance_);
      if (hits.empty()) {
        candidate.rejection = CandidateRejection::kRayMissed;
        return candidate;
      }
      // The farthest crossing: where the ray finally leaves the object, the point a finger
      // closing along this line from outside would touch.
      candidate.contacts.push_back({hits.back().point.position, hits.back().point.normal});
    }
  }
  if (options_.gripper == Gripper::kJaw) {
    const Eigen::Vector3d p = candidate.contacts[0].position, q = candidate.contacts[1].position;
    const double distance = (q - p).norm();
    if (!(distance > 0.0)) {
      candidate.rejection = CandidateRejection::kRayMissed;
      return candidate;
    }
    JawSpec jaw;
    jaw.center = 0.5 * (p + q);
    jaw.axis = (q - p) / distance;
    jaw.width = std::min(options_.max_width, distance + jaw_margin_);
    Eigen::Vector3d t1, t2;
    tangentBasis(jaw.axis, t1, t2);
    const double angle = 2.0 * std::numbers::pi * std::uniform_real_distribution<double>(0.0, 1.0)(random);
    jaw.approach = std::cos(angle) * t1 + std::sin(angle) * t2;
    validateJaw(jaw, "candidate " + std::to_string(index));  // as eval reads it back: the same numbers
    const JawClosure closure = closeJaws(*locator_, jaw);
    candidate.jaw = jaw;
    if (!closure.ok()) {
      candidate.rejection = CandidateRejection::kJawsDidNotClose;
      return candidate;
    }
    candidate.contacts.assign(closure.contacts.begin(), closure.contacts.end());
  }
  if (tooClose(candidate.contacts, options_.min_separation)) candidate.rejection = CandidateRejection::kTooClose;
  return candidate;
}

int planThreadCount(const PlanOptions& options) {
  return options.threads > 0 ? options.threads : std::max(1, tbb::info::default_concurrency());
}

EvaluationOptions planEvaluationOptions(const FrictionModel& friction, OwsModel ows_model, RankingMetric metric,
                                        GwsNorm gws) {
  EvaluationOptions options;
  options.ows_model = ows_model;
  options.gws = gws;
  options.method = Method::kSupport;
  options.metrics = {.q1 = true, .qows = true, .qellipsoid = false, .qtws = false};
  options.metrics.msv = metric == RankingMetric::kMsv;
  options.metrics.isotropy = metric == RankingMetric::kIsotropy;
  options.metrics.volume = metric == RankingMetric::kVolume;
  options.friction = friction;
  return options;
}

PlanResult planGrasps(const GraspedObject& object, const PlanOptions& options, const std::atomic<bool>* stop,
                      PlanProgress* progress) {
  validatePlanOptions(options);
  const EvaluationOptions evaluation =
      planEvaluationOptions(candidateFriction(options), options.ows_model, options.metric, options.gws);
  validateEvaluationOptions(evaluation);
  // Object set-up, built once here and then only read by every thread: the OWS and its support
  // index, and (antipodal) the surface locator inside the drawer.
  object.prepare(evaluation);
  const CandidateDrawer drawer(object, options);

  PlanResult result;
  result.threads = planThreadCount(options);
  tbb::task_arena arena(result.threads);
  tbb::enumerable_thread_specific<WorkerState> states([&] { return WorkerState(options.top, options.metric); });
  // Cancelled on a stop request, so that the chunks not yet started are never scheduled (with
  // S = 10^9 there are 10^8 of them).
  tbb::task_group_context context;
  const auto evaluate_range = [&](const tbb::blocked_range<std::size_t>& range) {
    WorkerState& state = states.local();
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
        context.cancel_group_execution();
        return;
      }
      Candidate candidate = drawer.draw(i);
      ++state.candidates;
      if (candidate.rejection == CandidateRejection::kNone) {
        const auto start = std::chrono::steady_clock::now();
        GraspQuality quality = object.evaluate(candidate.contacts, evaluation);
        const double time_us =
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
        ++state.evaluated;
        if (quality.status == QualityStatus::kOk) {
          ++state.force_closure;
          if (progress != nullptr) progress->force_closure.fetch_add(1, std::memory_order_relaxed);
          if (state.best.admits(rankValue(quality, options.metric), i)) {
            state.best.offer({i, std::move(candidate.contacts), candidate.jaw, std::move(quality), time_us});
          }
        } else if (quality.status == QualityStatus::kNotForceClosure) {
          ++state.not_force_closure;
        } else {
          ++state.failed;
        }
      } else if (candidate.rejection == CandidateRejection::kTooClose) {
        ++state.too_close;
      } else if (candidate.rejection == CandidateRejection::kJawsDidNotClose) {
        ++state.jaws;
      } else {
        ++state.ray_missed;
      }
      if (progress != nullptr) progress->candidates.fetch_add(1, std::memory_order_relaxed);
    }
  };
  const auto start = std::chrono::steady_clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, options.samples, options.chunk), evaluate_range,
                      tbb::simple_partitioner(), context);
  });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  TopGrasps best(options.top, options.metric);
  for (WorkerState& state : states) {
    result.candidates += state.candidates;
    result.evaluated += state.evaluated;
    result.force_closure += state.force_closure;
    result.not_force_closure += state.not_force_closure;
    result.failed += state.failed;
    result.rejected_too_close += state.too_close;
    result.rejected_ray_missed += state.ray_missed;
    result.rejected_jaws += state.jaws;
    for (PlannedGrasp& grasp : state.best.takeUnsorted()) best.offer(std::move(grasp));
  }
  result.ranking = best.takeSorted();
  result.stopped = result.candidates < options.samples;
  return result;
}

nlohmann::ordered_json planRecord(const PlannedGrasp& grasp, std::size_t rank, const PlanOptions& options) {
  GraspSpec spec;
  spec.id = "candidate-" + std::to_string(grasp.candidate);
  spec.contacts = grasp.contacts;
  spec.friction = options.friction.friction;
  spec.cone_edges = options.friction.cone_edges;
  const FrictionModel friction = candidateFriction(options);
  if (friction.contact != ContactModel::kHard) spec.contact_model = friction.contact;
  // unset unless the front end set it (planRecord in plan.h): eval then gives the same default
  if (friction.contact == ContactModel::kSoft) spec.torsional_friction = friction.torsional_friction;
  const EvaluationOptions evaluation = planEvaluationOptions(friction, options.ows_model, options.metric, options.gws);
  nlohmann::ordered_json record = qualityRecord(spec.id, grasp.quality, evaluation.metrics, friction, grasp.time_us);
  if (options.ows_model != OwsModel::kVertex) record["ows_model"] = std::string(toString(options.ows_model));
  if (options.gws != GwsNorm::kL1) record["gws"] = std::string(toString(options.gws));  // as eval's record
  // As eval's record: the grasp's contact model when it is not hard, so that the line reads back as it was evaluated.
  if (spec.contact_model) record["contact_model"] = std::string(toString(*spec.contact_model));
  if (spec.torsional_friction) record["torsional_friction"] = *spec.torsional_friction;
  record["rank"] = rank;
  record["candidate"] = grasp.candidate;
  if (grasp.jaw) {
    record["contact_model"] = std::string(toString(friction.contact));
    if (spec.torsional_friction) record["torsional_friction"] = *spec.torsional_friction;
    const JawSpec& jaw = *grasp.jaw;
    record["jaw"] = {{"center", toJson(jaw.center)}, {"axis", toJson(jaw.axis)}, {"width", jaw.width},
                     {"approach", toJson(jaw.approach)}};
    record["jaw_contacts"] = contactsJson(grasp.contacts);
    return record;
  }
  record["contacts"] = nlohmann::ordered_json(graspToJson(spec)["contacts"]);
  return record;
}

}  // namespace graspq
