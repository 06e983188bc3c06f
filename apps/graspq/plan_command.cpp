#include "plan_command.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "cli_common.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/quality_record.h"
#include "graspq/grasp/robust.h"
#include "graspq/planning/plan.h"

namespace graspq::cli {
namespace {

// Set by the SIGINT handler, read by the planner between candidates. A lock-free atomic is safe
// to store to from a signal handler.
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

void onInterrupt(int /*signal*/) { g_interrupted.store(true, std::memory_order_relaxed); }

/// Routes SIGINT to g_interrupted while it lives. SA_RESETHAND: a second Ctrl-C quits at once.
class InterruptStopsPlanning {
 public:
  InterruptStopsPlanning() {
    g_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    installed_ = sigaction(SIGINT, &action, &previous_) == 0;
  }
  ~InterruptStopsPlanning() {
    if (installed_) sigaction(SIGINT, &previous_, nullptr);
  }
  InterruptStopsPlanning(const InterruptStopsPlanning&) = delete;
  InterruptStopsPlanning& operator=(const InterruptStopsPlanning&) = delete;

 private:
  struct sigaction previous_ {};
  bool installed_ = false;
};

std::string formatDuration(double seconds) {
  char buffer[32];
  if (seconds < 10.0) {
    std::snprintf(buffer, sizeof buffer, "%.2f s", seconds);
  } else if (seconds < 60.0) {
    std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
  } else if (seconds < 3600.0) {
    std::snprintf(buffer, sizeof buffer, "%dm %02ds", static_cast<int>(seconds / 60), static_cast<int>(seconds) % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%dh %02dm", static_cast<int>(seconds / 3600),
                  static_cast<int>(seconds / 60) % 60);
  }
  return buffer;
}

/// Shows a planning run's progress on stderr from a thread of its own: a bar redrawn in place
/// when stderr is a terminal, a plain line every `interval_s` seconds otherwise (for logs).
class ProgressReporter {
 public:
  ProgressReporter(const PlanProgress& progress, std::size_t total, double interval_s)
      : progress_(progress), total_(total), interval_s_(interval_s), terminal_(isatty(STDERR_FILENO) == 1) {
    thread_ = std::thread([this] { run(); });
  }
  ~ProgressReporter() { finish(); }
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Stops the display (and erases the bar, so that the summary line takes its place).
  void finish() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
    if (terminal_ && drawn_) std::cerr << "\r\033[K" << std::flush;
  }

 private:
  void run() {
    const auto period = terminal_ ? std::chrono::duration<double>(0.25) : std::chrono::duration<double>(interval_s_);
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, period, [this] { return done_; })) show();
  }

  void show() {
    const std::size_t done = progress_.candidates.load(std::memory_order_relaxed);
    const std::size_t closure = progress_.force_closure.load(std::memory_order_relaxed);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
    const std::string left =
        rate > 0.0 ? formatDuration(static_cast<double>(total_ - done) / rate) + " left" : "time left unknown";
    const double fraction = static_cast<double>(done) / static_cast<double>(total_);
    char numbers[160];
    std::snprintf(numbers, sizeof numbers, "%zu/%zu candidates (%.0f%%), %zu force closure, %.0f/s, %s", done, total_,
                  100.0 * fraction, closure, rate, left.c_str());
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(fraction * kWidth);
      std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
                << std::string(static_cast<std::size_t>(kWidth - filled), '-') << "] " << numbers << "\033[K"
                << std::flush;
      drawn_ = true;
    } else {
      std::cerr << "graspq: plan: " << numbers << std::endl;
    }
  }

  const PlanProgress& progress_;
  const std::size_t total_;
  const double interval_s_;
  const bool terminal_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  bool drawn_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;  // started by the constructor's body, once every member is initialized
};

PlanOptions planOptions(const PlanArguments& arguments) {
  if (arguments.samples < 1) throw InputError("--samples must be at least 1, got " + std::to_string(arguments.samples));
  if (arguments.top < 1) throw InputError("--top must be at least 1, got " + std::to_string(arguments.top));
  if (arguments.threads < 0) throw InputError("--threads must be at least 1, got " + std::to_string(arguments.threads));
  if (!(arguments.progress_interval_s > 0.0)) throw InputError("--progress-interval must be > 0 seconds");
  if (!std::isfinite(arguments.min_separation) || arguments.min_separation < 0.0) {
    throw InputError("--min-separation must be finite and >= 0");
  }
  PlanOptions options;
  options.gripper = parseGripper(arguments.gripper);
  if (options.gripper == Gripper::kJaw) {  // jaws: an antipodal pair each
    if (arguments.contacts && *arguments.contacts != 2) {
      throw InputError("--gripper jaw grasps with 2 contacts, got --contacts " + std::to_string(*arguments.contacts));
    }
    if (!(std::isfinite(arguments.max_width) && arguments.max_width > 0.0)) {
      throw InputError("--gripper jaw needs --max-width, finite and > 0");
    }
    options.contacts = 2;
    options.max_width = arguments.max_width;
  } else if (!arguments.contacts) {
    throw InputError("--contacts is required (unless --gripper jaw)");
  } else {
    options.contacts = *arguments.contacts;
  }
  options.samples = static_cast<std::size_t>(arguments.samples);
  options.top = static_cast<std::size_t>(arguments.top);
  options.metric = parseRankingMetric(arguments.metric);
  options.seed = arguments.seed;
  options.threads = arguments.threads;
  options.min_separation = arguments.min_separation;
  options.sampler = options.gripper == Gripper::kJaw ? ContactSampler::kAntipodal : parseContactSampler(arguments.sampler);
  options.friction.friction = arguments.friction;
  options.friction.cone_edges = arguments.cone_edges;
  options.friction.contact = parseContactModel(arguments.contact_model.empty() ? "hard" : arguments.contact_model);
  if (!arguments.contact_model.empty()) options.jaw_contact_model = options.friction.contact;  // named: jaws too
  options.friction.torsional_friction = arguments.torsional_friction;
  options.ows_model = parseOwsModel(arguments.ows_model);
  options.gws = parseGwsNorm(arguments.gws);
  validatePlanOptions(options);
  return options;
}

/// What the robust re-ranking of plan did.
struct RobustRanking {
  std::vector<nlohmann::ordered_json> records;  // the best K by robust mean, best first
  std::size_t evaluated = 0;                    // candidates evaluated robustly
};

/// The nominal best R candidates (`nominal`) evaluated robustly (their candidate index is their
/// seed index), ranked by the robust mean of the ranking metric (descending, then candidate
/// index), the best K kept. No valid bound lets a candidate outside the nominal top R be skipped
/// (docs/robust.md): R is a screening rule.
RobustRanking rankRobustly(const GraspedObject& object, const PlanResult& nominal, const PlanOptions& options,
                           const RobustOptions& robust, std::size_t top) {
  RobustRanking out;
  std::vector<GraspSpec> grasps;
  std::vector<std::size_t> indices;
  for (const PlannedGrasp& g : nominal.ranking) {
    GraspSpec spec;
    spec.id = "candidate-" + std::to_string(g.candidate);
    spec.contacts = g.contacts;
    grasps.push_back(spec);
    indices.push_back(g.candidate);
  }
  const EvaluationOptions evaluation =
      planEvaluationOptions(options.friction, options.ows_model, RankingMetric::kQows, options.gws);
  ContactCheckOptions unchecked;  // the candidates lie on the surface by construction
  unchecked.enabled = false;
  const std::vector<RobustEvaluation> results = evaluateRobust(
      object, grasps, evaluation, robust, planThreadCount(options), unchecked, indices);
  out.evaluated = results.size();
  const Metric metric = options.metric == RankingMetric::kQ1 ? Metric::kQ1 : Metric::kQows;
  std::vector<std::pair<double, std::size_t>> order;  // (robust mean, position in the nominal ranking)
  for (std::size_t i = 0; i < results.size(); ++i) {
    const std::vector<double>& v = results[i].values.empty() ? std::vector<double>{}
                                                             : results[i].values[static_cast<std::size_t>(metric)];
    order.emplace_back(v.empty() ? 0.0 : robustStatistics(v).mean, i);
  }
  std::sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first > b.first;
    return nominal.ranking[a.second].candidate < nominal.ranking[b.second].candidate;
  });
  for (std::size_t r = 0; r < order.size() && r < top; ++r) {
    const std::size_t i = order[r].second;
    nlohmann::ordered_json record = planRecord(nominal.ranking[i], r + 1, options);
    record["nominal_rank"] = i + 1;
    record["robust"] = robustRecord(results[i], evaluation.metrics)["robust"];
    record["robust"]["ranked_by"] = std::string(toString(options.metric)) + " mean";
    out.records.push_back(std::move(record));
  }
  return out;
}

}  // namespace

CLI::App* addPlanCommand(CLI::App& app, PlanArguments& arguments) {
  CLI::App* command = addMeshCommand(
      app, "plan", "sample candidate grasps, evaluate them in parallel, write the best K as JSON Lines (eval records)",
      arguments.mesh);
  command->add_option("--contacts,-n", arguments.contacts,
                      "contacts per grasp (antipodal: 2 or 3); required but for --gripper jaw");
  command->add_option("--samples,-s", arguments.samples, "candidate grasps to draw")->default_val(1000);
  command->add_option("--top,-k", arguments.top, "best grasps to keep and write")->default_val(10);
  command->add_option("--metric", arguments.metric,
                      "rank by qows, q1, msv, isotropy or volume (q1 and qows are always computed and written, and "
                      "the ranking metric with them)")
      ->default_val("qows");
  command->add_option("--seed", arguments.seed, "random seed: candidate i is drawn from (seed, i) alone")
      ->default_val(1);
  command->add_option("--threads,-j", arguments.threads, "threads (default: the hardware concurrency)");
  command
      ->add_option("--min-separation", arguments.min_separation,
                   "reject candidates with two contacts closer than this (mesh units; 0: no check)")
      ->default_val(0.0);
  command
      ->add_option("--sampler", arguments.sampler,
                   "uniform (by area) or antipodal (2 or 3 contacts: rays through the object inside the friction "
                   "cone of the first)")
      ->default_val("uniform");
  command->add_option("--friction,--mu", arguments.friction, "friction coefficient mu > 0")->default_val(0.5);
  command->add_option("--cone-edges,-d", arguments.cone_edges, "friction cone edges d >= 3")->default_val(8);
  addOwsModelOption(command, arguments.ows_model);
  addGwsOption(command, arguments.gws);
  addContactModelOptions(command, arguments.contact_model, arguments.torsional_friction, /*per_grasp=*/false);
  command
      ->add_option("--gripper", arguments.gripper,
                   "contacts (n point contacts) or jaw (parallel-jaw grasps around antipodal pairs, soft contacts; "
                   "needs --max-width)")
      ->check(CLI::IsMember({"contacts", "jaw"}))
      ->default_val("contacts");
  command->add_option("--max-width", arguments.max_width, "--gripper jaw: the widest the jaws open (mesh units)");
  command
      ->add_option("--progress-interval", arguments.progress_interval_s,
                   "seconds between progress lines when stderr is not a terminal")
      ->default_val(5.0);
  command->add_option("--robust-samples", arguments.robust_samples,
                      "rank by the robust mean of --metric over S perturbed copies (0: nominal ranking; "
                      "docs/robust.md)")
      ->default_val(0);
  command->add_option("--robust-candidates", arguments.robust_candidates,
                      "with --robust-samples: the nominal best R candidates evaluated robustly (default 4 x --top)")
      ->default_val(0);
  addPerturbationOptions(command, arguments.robust_sigmas);
  return command;
}

int runPlan(const PlanArguments& arguments) {
  PlanOptions options = planOptions(arguments);  // before the mesh: fail fast
  const bool robust_ranking = arguments.robust_samples != 0;
  RobustOptions robust;
  const std::size_t top = options.top;
  if (robust_ranking) {
    robust = robustOptions(arguments.robust_samples, arguments.robust_sigmas, arguments.seed, "--robust-samples");
    if (arguments.robust_candidates < 0) {
      throw InputError("--robust-candidates must be at least 1 (0: 4 x --top), got " +
                       std::to_string(arguments.robust_candidates));
    }
    // The nominal screen keeps the best R, not K.
    options.top = arguments.robust_candidates > 0 ? static_cast<std::size_t>(arguments.robust_candidates) : 4 * top;
    options.top = std::max(options.top, top);
  }
  const InterruptStopsPlanning interrupt_stops;
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;
  // gamma in every record, so that eval evaluates a line as it was planned.
  options.friction = withTorsionalFriction(options.friction, object.properties().rho);
  // Too few wrenches for rank 6: hard contacts give d each but span at most 5 dimensions with 2
  // contacts; frictionless ones give one wrench each and need 7 (6 points are never around the origin).
  const ContactModel contact = candidateFriction(options).contact;
  if (options.gripper == Gripper::kContacts &&
      ((contact == ContactModel::kHard && options.contacts <= 2) ||
       (contact == ContactModel::kSoft && options.contacts <= 1) ||
       (contact == ContactModel::kFrictionless && options.contacts <= 6))) {
    warn(std::to_string(options.contacts) + " " + std::string(toString(contact)) + " contact" +
         (options.contacts == 1 ? "" : "s") + " never give force closure: the ranking will be empty");
  }
  // Object set-up before the clock starts (planGrasps would build the same on its first line).
  const auto setup_start = std::chrono::steady_clock::now();
  object.prepare(planEvaluationOptions(candidateFriction(options), options.ows_model, options.metric, options.gws));
  if (options.sampler == ContactSampler::kAntipodal) object.surfaceLocator();
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
  std::cerr << "graspq: plan: " << options.samples << " candidates of "
            << (options.gripper == Gripper::kJaw ? std::string("jaws") : std::to_string(options.contacts) + " contacts")
            << " (" << toString(options.sampler) << "), " << planThreadCount(options)
            << " threads, object set-up " << formatDuration(setup_s) << "; Ctrl-C stops and writes the ranking so far"
            << std::endl;

  PlanProgress progress;
  PlanResult result;
  {
    ProgressReporter reporter(progress, options.samples, arguments.progress_interval_s);
    result = planGrasps(object, options, &g_interrupted, &progress);
  }
  RobustRanking robust_result;
  if (robust_ranking) {
    const auto robust_start = std::chrono::steady_clock::now();
    robust_result = rankRobustly(object, result, options, robust, top);
    for (const nlohmann::ordered_json& record : robust_result.records) std::cout << record.dump() << "\n";
    std::cerr << "graspq: plan: evaluated " << robust_result.evaluated << " candidates robustly (the nominal best "
              << options.top << ", " << robust.samples << " samples each) in "
              << formatDuration(std::chrono::duration<double>(std::chrono::steady_clock::now() - robust_start).count())
              << "\n";
  } else {
    for (std::size_t r = 0; r < result.ranking.size(); ++r) {
      std::cout << planRecord(result.ranking[r], r + 1, options).dump() << "\n";
    }
  }
  std::cout.flush();

  const double rate = result.seconds > 0.0 ? static_cast<double>(result.evaluated) / result.seconds : 0.0;
  std::cerr << "graspq: plan: " << result.candidates << " candidates";
  if (result.rejected_too_close + result.rejected_ray_missed + result.rejected_jaws > 0) {
    std::cerr << " (" << result.rejected_too_close << " rejected by --min-separation, " << result.rejected_ray_missed
              << " antipodal rays without a far side";
    if (options.gripper == Gripper::kJaw) std::cerr << ", " << result.rejected_jaws << " jaws that did not close";
    std::cerr << ")";
  }
  std::cerr << ", " << result.evaluated << " evaluated: " << result.force_closure << " force closure, "
            << result.not_force_closure << " not force closure, " << result.failed << " failed; " << formatValue(rate)
            << " grasps/s on " << result.threads << " threads, " << formatDuration(result.seconds) << "; wrote "
            << (robust_ranking ? robust_result.records.size() : result.ranking.size()) << " ranked by "
            << (robust_ranking ? "the robust mean of " : "") << toString(options.metric) << "\n";
  if (result.stopped || g_interrupted.load()) {
    std::cerr << "graspq: interrupted: stopped after " << result.candidates << " of " << options.samples
              << " candidates; the ranking of those was written\n";
    return 130;  // 128 + SIGINT, as a shell reports a command that Ctrl-C ended
  }
  return 0;
}

}  // namespace graspq::cli
