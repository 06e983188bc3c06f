/// @file
/// @brief Grasp planning by sampling: draw candidate grasps on the surface, evaluate them in
/// parallel with the `support` method, keep the best K (docs/planning.md).
///
/// Determinism: candidate i is drawn from a generator seeded by (seed, i) only, so the set of
/// candidates does not depend on the number of threads or on the order in which they are
/// evaluated; the ranking is a total order (metric value descending, then candidate index
/// ascending), so the top K are the same set in the same order for any thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <random>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"

namespace graspq {

/// How a candidate's contacts are drawn.
enum class ContactSampler {
  /// Every contact uniform by area on the surface (SurfaceSampler), with its face normal.
  kUniform,
  /// n = 2 or 3: the first contact uniform by area; each other contact is the last point where a
  /// ray from the first contact, along its inward normal tilted at random inside the friction
  /// cone (uniform over the cone's cross-section), leaves the object. An antipodal-biased pinch
  /// (n = 2) or a thumb against two fingers (n = 3).
  kAntipodal,
};

/// What holds the object: point contacts, or a parallel-jaw gripper (JawSpec, grasp/jaw.h).
enum class Gripper {
  kContacts,  ///< n contacts drawn by the sampler
  /// a jaw grasp around each antipodal pair (the antipodal sampler with n = 2): center at the
  /// pair's midpoint, axis along it, width min(max_width, pair distance + jaw margin), approach a
  /// random direction orthogonal to the axis (from the candidate's generator); its contacts are
  /// found by closing the jaws (closeJaws()), not taken from the pair
  kJaw,
};

/// Which value ranks the grasps (every one of them is computed and written besides q1 and qows).
enum class RankingMetric {
  kQows,
  kQ1,
  kMsv,       ///< the smallest singular value of the grasp matrix (Dex-Net's min_singular)
  kIsotropy,  ///< its ratio to the largest (Dex-Net's grasp_isotropy)
  kVolume,    ///< the 6-D volume of the torque-scaled GWS (GraspIt!'s volume quality)
};

/// "uniform" / "antipodal"; @throws InputError naming the known samplers.
ContactSampler parseContactSampler(std::string_view name);
/// "qows", "q1", "msv", "isotropy", "volume"; @throws InputError naming the known metrics.
RankingMetric parseRankingMetric(std::string_view name);
/// "contacts" / "jaw"; @throws InputError naming the known grippers.
Gripper parseGripper(std::string_view name);
std::string_view toString(Gripper gripper);
std::string_view toString(ContactSampler sampler);
std::string_view toString(RankingMetric metric);

struct PlanOptions {
  int contacts = 4;            ///< n >= 1 contacts per grasp (antipodal: 2 or 3)
  std::size_t samples = 1000;  ///< candidates drawn, S >= 1
  std::size_t top = 10;        ///< grasps kept, K >= 1
  RankingMetric metric = RankingMetric::kQows;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: the hardware concurrency
  /// A candidate with two contacts closer than this (mesh length unit) is rejected; 0: no check.
  double min_separation = 0.0;
  ContactSampler sampler = ContactSampler::kUniform;
  FrictionModel friction;  ///< mu and d of every candidate (default 0.5, 8)
  OwsModel ows_model = OwsModel::kVertex;  ///< the OWS of Q_OWS (docs/ows-model.md)
  /// The norm of the contact forces (GraspedObject's EvaluationOptions::gws): l1, or linf for
  /// GraspIt!'s L-infinity GWS (docs/design.md, "The L-infinity GWS").
  GwsNorm gws = GwsNorm::kL1;
  Gripper gripper = Gripper::kContacts;
  /// kJaw: the widest the jaws open, > 0 (mesh length unit).
  double max_width = 0.0;
  /// kJaw: how much wider than the antipodal pair the jaws open, >= 0; unset: 5% of the
  /// object's rho.
  std::optional<double> jaw_margin;
  /// kJaw: the contact model of the jaws' contacts (friction.contact is that of point contacts).
  ContactModel jaw_contact_model = ContactModel::kSoft;
  /// Candidates a worker takes at a time (the grain of tbb::parallel_for); a stop request is
  /// seen between candidates, so it only bounds scheduling overhead.
  std::size_t chunk = 16;
};

/// @throws InputError naming the first bad option (n < 1, S < 1, K < 1, antipodal with n other
/// than 2 or 3, negative or non-finite min_separation, threads < 0, a bad friction model; for
/// jaws: not the antipodal sampler with n = 2, max_width not finite and > 0, a negative margin).
void validatePlanOptions(const PlanOptions& options);

/// Why a candidate was not evaluated.
enum class CandidateRejection {
  kNone,
  kTooClose,   ///< two contacts closer than min_separation
  kRayMissed,  ///< antipodal: a ray from the first contact found no far side
  kJawsDidNotClose,  ///< jaw: the jaws missed the object or could not close on it (closeJaws())
};

/// One drawn candidate.
struct Candidate {
  std::vector<Contact> contacts;  ///< on the surface, outward unit face normals
  CandidateRejection rejection = CandidateRejection::kNone;
  std::optional<JawSpec> jaw;  ///< Gripper::kJaw: the jaws (contacts: where they closed)
};

/// The generator of candidate `index`: sampleGenerator(seed, index) (grasp/evaluation.h), the
/// one seeding scheme of every sampled grasp. Independent of every other candidate and of the
/// thread.
std::mt19937_64 candidateGenerator(std::uint64_t seed, std::size_t index);

/// Draws candidate grasps; a pure function of (options, index). Thread-safe (const).
class CandidateDrawer {
 public:
  /// Keeps references to `object` (its mesh, properties and, for the antipodal sampler, its
  /// surface locator, built here).
  /// @throws InputError for invalid options (validatePlanOptions).
  CandidateDrawer(const GraspedObject& object, const PlanOptions& options);
  Candidate draw(std::size_t index) const;

 private:
  const GraspedObject& object_;
  PlanOptions options_;
  SurfaceSampler sampler_;
  const SurfaceLocator* locator_ = nullptr;  // antipodal only
  double self_hit_distance_;                 // rays ignore hits closer than this to their origin
  double jaw_margin_ = 0.0;                  // kJaw
};

/// A grasp of the ranking.
struct PlannedGrasp {
  std::size_t candidate = 0;  ///< index of the candidate (its generator is (seed, index))
  std::vector<Contact> contacts;
  std::optional<JawSpec> jaw;  ///< a jaw grasp's jaws
  GraspQuality quality;  ///< `support` method, q1 and qows
  double time_us = 0.0;  ///< the evaluation's own compute time
};

/// What a planning run did.
struct PlanResult {
  std::vector<PlannedGrasp> ranking;  ///< at most K force-closure grasps, best first
  std::size_t candidates = 0;         ///< candidates drawn (S, fewer when stopped)
  std::size_t evaluated = 0;          ///< candidates evaluated (drawn minus rejected)
  std::size_t force_closure = 0;      ///< of those, force closure (status ok)
  std::size_t not_force_closure = 0;
  std::size_t failed = 0;  ///< other statuses (degenerate input, numerical failure)
  std::size_t rejected_too_close = 0;
  std::size_t rejected_ray_missed = 0;
  std::size_t rejected_jaws = 0;  ///< jaw candidates whose jaws did not close
  bool stopped = false;  ///< a stop request ended the run before all S candidates
  double seconds = 0.0;  ///< wall time of the parallel loop (object set-up excluded)
  int threads = 0;       ///< threads used
};

/// Counters a planning run updates as it goes, for a watcher on another thread (relaxed atomics:
/// a progress display, not a synchronisation point).
struct PlanProgress {
  std::atomic<std::size_t> candidates{0};     ///< drawn so far
  std::atomic<std::size_t> force_closure{0};  ///< force-closure grasps found so far
};

/// The threads planGrasps uses: options.threads, or the hardware concurrency when it is 0.
int planThreadCount(const PlanOptions& options);

/// The evaluation options of planning: `support`, metrics q1 and qows (and the ranking metric),
/// the given friction model (what `graspq eval --metric q1,qows[,metric]` does, so that it
/// reproduces every value of the ranking).
EvaluationOptions planEvaluationOptions(const FrictionModel& friction, OwsModel ows_model = OwsModel::kVertex,
                                        RankingMetric metric = RankingMetric::kQows, GwsNorm gws = GwsNorm::kL1);

/// The friction model a candidate of `options` is evaluated with: options.friction, with the
/// contact model options.jaw_contact_model for jaw grasps.
FrictionModel candidateFriction(const PlanOptions& options);

/// Samples options.samples candidates, evaluates them in parallel (a tbb::task_arena of
/// options.threads threads, tbb::parallel_for over chunks of candidates) and keeps the best
/// options.top force-closure grasps by options.metric in bounded heaps (one per thread, merged
/// at the end: memory O(K * threads), independent of S). The object's OWS and its support index
/// are built before the loop and shared by every thread.
///
/// `stop` (may be null; e.g. set by a SIGINT handler) is read between candidates: once set, no
/// candidate is started, those in progress finish, and the ranking of what was evaluated is
/// returned with `stopped` set. `progress` (may be null) is updated as candidates finish.
/// @throws InputError for invalid options.
PlanResult planGrasps(const GraspedObject& object, const PlanOptions& options, const std::atomic<bool>* stop = nullptr,
                      PlanProgress* progress = nullptr);

/// The `graspq eval` record of a planned grasp, plus its rank, candidate index and the grasp itself
/// in the grasp file format (id "candidate-<index>"), so that the line can be fed back to eval: a
/// jaw grasp as its "jaw" (with its "contact_model" and, soft, "torsional_friction", so that eval
/// closes the same jaws with the same model) and the "jaw_contacts" found. "torsional_friction"
/// is written when options.friction sets it (withTorsionalFriction(): `graspq plan` and Python's
/// plan() set the object's default; without it, eval gives a line the same default again).
nlohmann::ordered_json planRecord(const PlannedGrasp& grasp, std::size_t rank, const PlanOptions& options);

}  // namespace graspq
