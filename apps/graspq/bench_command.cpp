#include "bench_command.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>
#include <thread>

#include "cli_common.h"
#include "graspq/hull/convex_hull.h"
#include "graspq/hull/surface_support_index.h"
#include "graspq/metrics/support_method.h"
#include "graspq/wrench/wrench_space.h"

namespace graspq::cli {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// One line of the benchmark: a method computing one metric.
struct BenchMethod {
  std::string_view label;  // as given to --methods
  Method method;
  Metric metric;
  OwsModel ows_model = OwsModel::kVertex;  // of the OWS metrics (--ows-model)
  ContactModel contact = ContactModel::kHard;  // of the grasp's contacts (--contact-model)
  bool name_contact = false;  // several contact models are timed: the name says which
};

/// The method's name in the output: its label, with "/face" for the face OWS model and, when
/// several contact models are timed, "/hard", "/soft" or "/frictionless".
std::string nameOf(const BenchMethod& m) {
  return std::string(m.label) + (m.ows_model == OwsModel::kVertex ? "" : "/" + std::string(toString(m.ows_model))) +
         (m.name_contact ? "/" + std::string(toString(m.contact)) : "");
}

/// The labels --methods accepts. Q_OWS by brute, paper and support; the ellipsoid of Borst et al.
/// by full and partial hull; Q1 by qhull's full hull (qhull-q1), the partial QuickHull (pqh) and
/// the support method with K = unit ball (support-q1).
/// The peers' metrics: msv (and isotropy, the same SVD), resistance to a unit weight along -z at
/// the centre of mass (support), the GWS volume (qhull).
constexpr std::array<BenchMethod, 11> kBenchMethods{{
    {"brute", Method::kBrute, Metric::kQows},
    {"ellipsoid-qhull", Method::kEllipsoidQhull, Metric::kQellipsoid},
    {"ellipsoid-partial", Method::kEllipsoidPartial, Metric::kQellipsoid},
    {"paper", Method::kPaper, Metric::kQows},
    {"support", Method::kSupport, Metric::kQows},
    {"qhull-q1", Method::kBrute, Metric::kQ1},
    {"pqh", Method::kPqh, Metric::kQ1},
    {"support-q1", Method::kSupport, Metric::kQ1},
    {"msv", Method::kSupport, Metric::kMsv},
    {"resistance", Method::kSupport, Metric::kResistance},
    {"volume", Method::kBrute, Metric::kVolume},
}};

std::vector<BenchMethod> parseMethods(const std::string& text) {
  std::vector<BenchMethod> chosen;
  std::stringstream stream(text);
  std::string label;
  while (std::getline(stream, label, ',')) {
    const auto it = std::find_if(kBenchMethods.begin(), kBenchMethods.end(),
                                 [&](const BenchMethod& m) { return m.label == label; });
    if (it == kBenchMethods.end()) {
      std::string list;
      for (const BenchMethod& m : kBenchMethods) list += (list.empty() ? "" : ", ") + std::string(m.label);
      throw InputError("unknown method '" + label + "' in --methods (available: " + list + ")");
    }
    if (std::none_of(chosen.begin(), chosen.end(), [&](const BenchMethod& m) { return m.label == label; })) {
      chosen.push_back(*it);
    }
  }
  if (chosen.empty()) throw InputError("--methods is empty");
  return chosen;
}

/// Every method of `methods` once per OWS model of `models` (comma-separated) when it uses the
/// OWS; the Q1 methods once.
std::vector<BenchMethod> withOwsModels(const std::vector<BenchMethod>& methods, const std::string& models) {
  std::vector<OwsModel> chosen;
  std::stringstream stream(models);
  std::string name;
  while (std::getline(stream, name, ',')) {
    const OwsModel model = parseOwsModel(name);
    if (std::find(chosen.begin(), chosen.end(), model) == chosen.end()) chosen.push_back(model);
  }
  if (chosen.empty()) throw InputError("--ows-model is empty");
  std::vector<BenchMethod> out;
  for (OwsModel model : chosen) {
    for (BenchMethod m : methods) {
      if (m.metric == Metric::kQ1 && model != chosen.front()) continue;
      m.ows_model = m.metric == Metric::kQ1 ? OwsModel::kVertex : model;
      out.push_back(m);
    }
  }
  return out;
}

/// The contact models of --contact-model (comma-separated, each once, in the order given).
std::vector<ContactModel> parseContactModels(const std::string& text) {
  std::vector<ContactModel> chosen;
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    const ContactModel model = parseContactModel(name);
    if (std::find(chosen.begin(), chosen.end(), model) == chosen.end()) chosen.push_back(model);
  }
  if (chosen.empty()) throw InputError("--contact-model is empty");
  return chosen;
}

/// Every method of `methods` once per contact model (interleaved with the others grasp by grasp,
/// like every method).
std::vector<BenchMethod> withContactModels(const std::vector<BenchMethod>& methods,
                                           const std::vector<ContactModel>& models) {
  std::vector<BenchMethod> out;
  for (ContactModel model : models) {
    for (BenchMethod m : methods) {
      m.contact = model;
      m.name_contact = models.size() > 1;
      out.push_back(m);
    }
  }
  return out;
}

EvaluationOptions optionsOf(const BenchMethod& m, const FrictionModel& model, GwsNorm gws = GwsNorm::kL1,
                            std::size_t max_facets = kDefaultMaxFacets) {
  EvaluationOptions options;
  options.gws = gws;
  options.max_facets = max_facets;
  options.method = m.method;
  options.metrics = MetricSelection::only(m.metric);
  options.friction = model;
  options.friction.contact = m.contact;
  options.ows_model = m.ows_model;
  if (m.metric == Metric::kResistance) options.resistance_wrench = Wrench(0, 0, -1, 0, 0, 0);
  return options;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto lower = static_cast<std::size_t>(std::floor(position));
  const std::size_t upper = std::min(lower + 1, values.size() - 1);
  return values[lower] + (position - static_cast<double>(lower)) * (values[upper] - values[lower]);
}

double relativeDifference(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}

/// Resident set size of this process now, in KiB (/proc/self/statm).
long residentKiB() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

/// Address space of this process now, in bytes.
std::size_t virtualBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0;
  statm >> size;
  return size * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

/// The outcome of a computation run in a child process bounded in time and memory.
struct BoundedRun {
  std::string status;  // finished, timeout, out_of_memory, failed
  double seconds = 0.0;
  double peak_mib = 0.0;  // peak resident memory of the child above the parent's at fork
  std::string detail;     // what the child reported
};

/// Runs `work` in a forked child with its address space limited to `memory_bytes` more than the
/// parent's and killed after `timeout_s`. `work` returns a one-line detail for the parent. Call
/// before any worker threads exist (fork copies only the calling thread).
BoundedRun runBounded(const std::function<std::string()>& work, double timeout_s, std::size_t memory_bytes) {
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) throw std::runtime_error("pipe() failed");
  const long parent_kib = residentKiB();
  const std::size_t parent_vm = virtualBytes();
  const auto start = Clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork() failed");
  if (pid == 0) {
    close(pipe_fd[0]);
    const rlim_t limit = parent_vm + memory_bytes;
    const rlimit rl{limit, limit};
    setrlimit(RLIMIT_AS, &rl);
    // Out of memory anywhere (qhull's C++ layer, a noexcept path) ends the child with code 3
    // before an exception can turn into std::terminate.
    static int report_fd = -1;
    report_fd = pipe_fd[1];
    std::set_new_handler([] {
      static const char message[] = "out of memory\n";
      [[maybe_unused]] const ssize_t w = write(report_fd, message, sizeof message - 1);
      _exit(3);
    });
    int code = 0;
    std::string detail;
    try {
      detail = work();
    } catch (const std::bad_alloc&) {
      detail = "out of memory";
      code = 3;
    } catch (const std::exception& e) {
      detail = e.what();
      code = 4;
    }
    detail += "\n";
    [[maybe_unused]] const ssize_t written = write(pipe_fd[1], detail.data(), detail.size());
    close(pipe_fd[1]);
    _exit(code);
  }
  close(pipe_fd[1]);
  BoundedRun run;
  int wstatus = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = wait4(pid, &wstatus, WNOHANG, &usage);
    if (done == pid) break;
    if (secondsSince(start) > timeout_s) {
      kill(pid, SIGKILL);
      wait4(pid, &wstatus, 0, &usage);
      run.status = "timeout";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  run.seconds = secondsSince(start);
  char buffer[512];
  const ssize_t n = read(pipe_fd[0], buffer, sizeof buffer - 1);
  close(pipe_fd[0]);
  if (n > 0) {
    run.detail.assign(buffer, static_cast<std::size_t>(n));
    while (!run.detail.empty() && run.detail.back() == '\n') run.detail.pop_back();
  }
  run.peak_mib = std::max(0.0, static_cast<double>(usage.ru_maxrss - parent_kib) / 1024.0);
  if (run.status.empty()) {
    const bool says_memory = run.detail.find("insufficient memory") != std::string::npos ||
                             run.detail.find("out of memory") != std::string::npos;
    if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) {
      run.status = "finished";
    } else if ((WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 3) || says_memory ||
               (WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGKILL)) {
      run.status = "out_of_memory";  // operator new or qhull's allocator failed, or the OOM killer
    } else if (WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGABRT) {
      run.status = "failed";
      run.detail = "aborted (under the address-space bound this is usually a failed allocation)";
    } else {
      run.status = "failed";
      if (run.detail.empty()) run.detail = WIFSIGNALED(wstatus) ? "killed by signal " + std::to_string(WTERMSIG(wstatus)) : "exit code " + std::to_string(WEXITSTATUS(wstatus));
    }
  }
  return run;
}

struct Cell {
  double time_us = 0.0;
  GraspQuality quality;
  SupportStats stats;  // counters of the partial-hull methods (SupportStatsScope)
};

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

/// Phase 1: the object set-up, graspq's (OWS + support index) against CH(OWS) by qhull in a
/// bounded child. Call before any worker thread exists (the qhull run is forked).
nlohmann::ordered_json compareSetup(const GraspedObject& object, const FrictionModel& model, const BenchArguments& a) {
  const MeshProperties& properties = object.properties();
  const double rho = properties.rho;
  auto start = Clock::now();
  const WrenchPoints points = objectWrenchPoints(object.mesh(), properties, model, rho);
  const Points3 arms = objectWrenchArms(object.mesh(), properties, rho);
  const double ows_s = secondsSince(start);
  start = Clock::now();
  const SurfaceSupportIndex index(points, model.cone_edges, arms);
  const double index_s = secondsSince(start);
  const double graspq_mib = static_cast<double>(points.size() * sizeof(double) + index.memoryBytes()) / (1 << 20);
  std::cerr << "bench: object set-up: OWS " << points.rows() << " points in " << formatValue(ows_s * 1e3)
            << " ms, support index in " << formatValue(index_s * 1e3) << " ms; CH(OWS) by qhull (bounded to "
            << a.setup_timeout_s << " s, " << a.setup_memory_mib << " MiB) ...\n";
  const BoundedRun qhull = runBounded(
      [&] {
        ConvexHullOptions options;
        options.want_vertices = true;
        const ConvexHull hull = convexHull6(points, options);
        if (hull.status != ConvexHullStatus::kOk) throw std::runtime_error("qhull: " + hull.message);
        return std::to_string(hull.facetCount()) + " facets, " + std::to_string(hull.vertices.size()) + " vertices";
      },
      a.setup_timeout_s, a.setup_memory_mib << 20);
  const double graspq_s = ows_s + index_s;
  nlohmann::ordered_json setup;
  setup["ows_seconds"] = ows_s;
  setup["index_seconds"] = index_s;
  setup["graspq_seconds"] = graspq_s;
  setup["graspq_mib"] = graspq_mib;
  setup["qhull_status"] = qhull.status;
  setup["qhull_seconds"] = qhull.seconds;
  setup["qhull_peak_mib"] = qhull.peak_mib;
  setup["qhull_detail"] = qhull.detail;
  setup["qhull_timeout_s"] = a.setup_timeout_s;
  setup["qhull_memory_mib"] = a.setup_memory_mib;
  // Finished: the ratio; not finished: a lower bound of it.
  setup["speedup"] = qhull.seconds / graspq_s;
  setup["speedup_is_lower_bound"] = qhull.status != "finished";
  return setup;
}

/// Phase 2: force-closure grasps, candidate c drawn from sampleGenerator(seed, c) (pqh decides).
std::vector<std::vector<Contact>> sampleForceClosureGrasps(const GraspedObject& object, const FrictionModel& model,
                                                           const std::vector<ContactModel>& contact_models,
                                                           const BenchArguments& a, int& candidates) {
  const SurfaceSampler sampler(object.mesh(), object.properties());
  std::vector<std::vector<Contact>> grasps;
  const int max_candidates = a.max_candidates > 0 ? a.max_candidates : 1000 * a.grasps;
  // Force closure under every contact model timed, so that each times the same grasps.
  std::vector<EvaluationOptions> closure;
  for (ContactModel contact : contact_models) {
    BenchMethod pqh{"pqh", Method::kPqh, Metric::kQ1};
    pqh.contact = contact;
    closure.push_back(optionsOf(pqh, model));
  }
  for (candidates = 0; candidates < max_candidates && static_cast<int>(grasps.size()) < a.grasps; ++candidates) {
    std::vector<Contact> contacts = sampleUniformGrasp(sampler, a.contacts, a.seed, static_cast<std::size_t>(candidates));
    if (std::all_of(closure.begin(), closure.end(),
                    [&](const EvaluationOptions& o) { return object.evaluate(contacts, o).force_closure; })) {
      grasps.push_back(std::move(contacts));
    }
  }
  if (grasps.empty()) {
    throw InputError("no force-closure grasp among " + std::to_string(candidates) + " sampled candidates of " +
                     std::to_string(a.contacts) + " contacts");
  }
  if (static_cast<int>(grasps.size()) < a.grasps) {
    warn("only " + std::to_string(grasps.size()) + " force-closure grasps among " + std::to_string(candidates) +
         " candidates");
  }
  return grasps;
}

/// The grasps of a grasp file, made ready to time as eval makes them (untimed): read, resolved
/// against the defaults, checked against the surface, snapped, a jaw grasp's jaws closed. Kept:
/// the grasps that are force closure (by pqh) under every contact model in `closure`; the others,
/// the lines that do not parse, the grasps eval would refuse and jaws that do not close are left
/// out, counted, and told on standard error.
struct FileGrasps {
  std::vector<GraspSpec> specs;                // the grasps kept, in file order
  std::vector<std::vector<Contact>> contacts;  // their contacts as evaluated
  std::size_t read = 0;                        // grasps (lines) in the file
  std::size_t errors = 0;                      // lines that did not parse, grasps refused, jaws that did not close
  std::size_t not_closure = 0;                 // valid grasps that are not force closure
};

FileGrasps readFileGrasps(const GraspedObject& object, const std::string& path,
                          const std::vector<EvaluationOptions>& closure, int threads) {
  FileGrasps out;
  std::vector<GraspLine> lines = readGraspFile(path, threads);
  out.read = lines.size();
  std::vector<std::string> told;
  std::vector<GraspSpec> specs;
  for (GraspLine& line : lines) {
    if (line.grasp) {
      specs.push_back(std::move(*line.grasp));
    } else {
      told.push_back(line.error);
      ++out.errors;
    }
  }
  std::vector<bool> keep(specs.size(), true);
  std::vector<std::vector<Contact>> contacts(specs.size());
  for (std::size_t k = 0; k < closure.size(); ++k) {
    std::vector<GraspEvaluation> evaluated = evaluateGrasps(object, specs, closure[k], threads);
    for (std::size_t i = 0; i < specs.size(); ++i) {
      if (!keep[i]) continue;
      GraspEvaluation& e = evaluated[i];
      if (k == 0) {
        for (std::string& w : e.warnings) told.push_back(std::move(w));
      }
      if (!e.ok()) {
        told.push_back(e.error);
        ++out.errors;
        keep[i] = false;
      } else if (e.quality.status == QualityStatus::kJawsMiss || e.quality.status == QualityStatus::kJawsCannotClose) {
        told.push_back("grasp " + e.id + ": " + e.quality.message);
        ++out.errors;
        keep[i] = false;
      } else if (!e.quality.force_closure) {
        ++out.not_closure;
        keep[i] = false;
      } else if (k == 0) {
        contacts[i] = std::move(e.contacts);  // the same under every contact model
      }
    }
  }
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (!keep[i]) continue;
    out.specs.push_back(std::move(specs[i]));
    out.contacts.push_back(std::move(contacts[i]));
  }
  constexpr std::size_t kShown = 20;
  for (std::size_t i = 0; i < told.size() && i < kShown; ++i) warn(told[i]);
  if (told.size() > kShown) warn(std::to_string(told.size() - kShown) + " more warnings like these");
  return out;
}

/// Phase 3: every method on every grasp. In grasp order (the default) the methods are
/// interleaved grasp by grasp, the method order rotating, so that machine drift hits all methods
/// alike; repeats go round the methods too. In method order each method runs over all the grasps
/// in a row, as a planner calling one method does, with warm code and branch predictors; each of
/// the `repeat` passes rotates the method order. Each cell keeps its fastest run (the result and
/// counters are the same every time). cells[g * methods + j].
/// options[g * width + j]: method j's options on grasp g.
std::vector<Cell> timeMethods(const GraspedObject& object, const std::vector<std::vector<Contact>>& grasps,
                              std::size_t width, const std::vector<EvaluationOptions>& options, int threads,
                              int repeat, bool method_order, double& wall_s) {
  const std::size_t count = grasps.size();
  for (const EvaluationOptions& o : options) object.prepare(o);  // object structures built before timing
  std::vector<Cell> cells(count * width);
  const auto time_cell = [&](std::size_t g, std::size_t j, int r) {
    SupportStats stats;
    const SupportStatsScope scope(stats);
    const auto t0 = Clock::now();
    GraspQuality q = object.evaluate(grasps[g], options[g * width + j]);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    Cell& cell = cells[g * width + j];
    if (r == 0 || us < cell.time_us) cell = {us, std::move(q), stats};
  };
  const std::size_t runs = count * width * static_cast<std::size_t>(repeat);
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const auto start = Clock::now();
  auto last_report = start;
  const auto progress = [&](std::size_t finished_runs) {
    const std::size_t finished = done += finished_runs;
    std::lock_guard lock(progress_mutex);
    if (secondsSince(last_report) > 5.0 || finished == runs) {
      last_report = Clock::now();
      const double elapsed = secondsSince(start);
      std::cerr << "bench: " << formatValue(100.0 * static_cast<double>(finished) / static_cast<double>(runs))
                << "% of " << runs << " timed runs, " << formatValue(elapsed) << " s, about "
                << formatValue(elapsed / static_cast<double>(finished) * static_cast<double>(runs - finished))
                << " s left\n";
    }
  };
  tbb::task_arena arena(threads);
  arena.execute([&] {
    if (method_order) {
      for (int r = 0; r < repeat; ++r) {
        for (std::size_t k = 0; k < width; ++k) {
          const std::size_t j = (static_cast<std::size_t>(r) + k) % width;
          tbb::parallel_for(std::size_t{0}, count, [&](std::size_t g) {
            time_cell(g, j, r);
            progress(1);
          });
        }
      }
      return;
    }
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t g) {
      for (int r = 0; r < repeat; ++r) {
        for (std::size_t k = 0; k < width; ++k) time_cell(g, (g + k) % width, r);
      }
      progress(width * static_cast<std::size_t>(repeat));
    });
  });
  wall_s = secondsSince(start);
  return cells;
}

/// Phase 4: the largest relative difference of each method from the first reference present that
/// computes its metric (1 for a disagreement on force closure or a failed status).
std::vector<double> agreement(const std::vector<Cell>& cells, const std::vector<BenchMethod>& methods,
                              std::size_t count) {
  const std::size_t width = methods.size();
  std::vector<double> worst(width, 0.0);
  for (std::size_t j = 0; j < width; ++j) {
    std::ptrdiff_t reference = -1;
    for (std::string_view candidate : {"brute", "qhull-q1", "ellipsoid-qhull", "paper", "support", "pqh"}) {
      for (std::size_t c = 0; c < width && reference < 0; ++c) {
        if (methods[c].label == candidate && methods[c].metric == methods[j].metric &&
            methods[c].ows_model == methods[j].ows_model && methods[c].contact == methods[j].contact) reference = static_cast<std::ptrdiff_t>(c);
      }
      if (reference >= 0) break;
    }
    for (std::size_t g = 0; g < count && reference >= 0; ++g) {
      const GraspQuality& q = cells[g * width + j].quality;
      const GraspQuality& r = cells[g * width + static_cast<std::size_t>(reference)].quality;
      if (q.force_closure != r.force_closure || q.status != QualityStatus::kOk) {
        worst[j] = std::max(worst[j], 1.0);
      } else {
        worst[j] = std::max(worst[j], relativeDifference(q.value(methods[j].metric), r.value(methods[j].metric)));
      }
    }
  }
  return worst;
}

/// Phase 6: the Fig. 5 plot by the Python package (graspq.plots), run by the first interpreter
/// that can import it: $GRASPQ_PYTHON, then python3 on PATH, then /usr/bin/python3.
void plotFig5(const std::string& csv, const std::string& png) {
  std::vector<std::string> interpreters;
  if (const char* chosen = std::getenv("GRASPQ_PYTHON"); chosen != nullptr && *chosen != '\0') {
    interpreters.emplace_back(chosen);
  }
  interpreters.emplace_back("python3");
  interpreters.emplace_back("/usr/bin/python3");
  auto run = [](const std::vector<std::string>& words, bool quiet) {
    std::vector<char*> argv;
    for (const std::string& w : words) argv.push_back(const_cast<char*>(w.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (quiet) {
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
      posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    }
    pid_t pid = 0;
    const int spawned = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return -1;
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  for (const std::string& python : interpreters) {
    if (run({python, "-c", "import graspq.plots"}, true) != 0) continue;
    if (run({python, "-m", "graspq.plots", "fig5", "--csv", csv, "--png", png}, false) != 0) {
      throw InputError("plotting failed: " + python + " -m graspq.plots fig5 --csv " + csv + " --png " + png);
    }
    std::cerr << "bench: wrote " << png << "\n";
    return;
  }
  throw InputError("--plot needs a Python with the graspq package and matplotlib (set GRASPQ_PYTHON, or run "
                   "scripts/setup.sh); the data is in " + csv + ": plot it with python3 -m graspq.plots fig5 --csv " +
                   csv + " --png " + png);
}

}  // namespace

int runBench(const BenchArguments& a) {
  if (a.grasps < 1) throw InputError("--grasps must be >= 1, got " + std::to_string(a.grasps));
  if (a.contacts < 1) throw InputError("--contacts must be >= 1, got " + std::to_string(a.contacts));
  if (a.threads < 1) throw InputError("--threads must be >= 1, got " + std::to_string(a.threads));
  if (a.repeat < 1) throw InputError("--repeat must be >= 1, got " + std::to_string(a.repeat));
  const std::string& order = a.order;
  if (order != "grasp" && order != "method") {
    throw InputError("--order must be grasp or method, got '" + order + "'");
  }
  const bool from_file = !a.grasp_file.empty();
  const std::vector<ContactModel> contact_models = parseContactModels(a.contact_model.empty() ? "hard" : a.contact_model);
  FrictionModel model{a.friction, a.cone_edges};
  model.torsional_friction = a.torsional_friction;
  for (ContactModel contact : contact_models) {
    model.contact = contact;
    validateFrictionModel(model);
  }
  model.contact = contact_models.front();
  const GwsNorm gws = parseGwsNorm(a.gws);
  // linf: the methods that compute it (the sampling of force-closure grasps by pqh is the same:
  // force closure does not depend on the norm).
  const std::vector<BenchMethod> methods = withContactModels(
      withOwsModels(parseMethods(gws == GwsNorm::kLinf && a.methods == BenchArguments{}.methods
                                     ? "brute,support,qhull-q1,support-q1"
                                     : a.methods),
                    a.ows_models),
      contact_models);
  for (const BenchMethod& m : methods) {
    if (gws == GwsNorm::kLinf && m.method != Method::kSupport && m.method != Method::kBrute) {
      throw InputError("--gws linf: method '" + std::string(m.label) +
                       "' does not compute the L-infinity GWS (brute, support, qhull-q1, support-q1, msv, "
                       "resistance and volume do)");
    }
  }
  const auto owned = loadObject(a.mesh);
  const GraspedObject& object = *owned;
  model = withTorsionalFriction(model, object.properties().rho);  // the object's default when not given
  nlohmann::ordered_json report;
  report["mesh"] = a.mesh.mesh;
  report["vertices"] = object.mesh().vertices.rows();
  report["triangles"] = object.mesh().triangles.rows();
  report["ows_points"] = object.properties().normal_vertices.size() * static_cast<std::size_t>(a.cone_edges);
  if (from_file) {
    report["grasp_file"] = a.grasp_file;
  } else {
    report["contacts"] = a.contacts;
  }
  report["friction"] = a.friction;
  report["cone_edges"] = a.cone_edges;
  report["contact_model"] = a.contact_model.empty() ? "hard" : a.contact_model;
  if (std::find(contact_models.begin(), contact_models.end(), ContactModel::kSoft) != contact_models.end()) {
    report["torsional_friction"] = *model.torsional_friction;
  }
  if (!from_file) report["seed"] = a.seed;
  report["threads"] = a.threads;
  report["repeat"] = a.repeat;
  report["order"] = a.order;
  report["ows_models"] = a.ows_models;
  report["gws"] = a.gws;
  report["max_facets"] = a.max_facets;

  const bool any_ows = std::any_of(methods.begin(), methods.end(), [](const BenchMethod& m) {
    return m.metric == Metric::kQows || m.metric == Metric::kQellipsoid;
  });
  if (a.setup && any_ows) report["setup"] = compareSetup(object, model, a);
  // Each method's options; a grasp file's grasps resolve them with their own parameters, as eval.
  std::vector<EvaluationOptions> method_options;
  for (const BenchMethod& m : methods) {
    method_options.push_back(optionsOf(m, model, gws, a.max_facets));
    if (!a.contact_model.empty()) method_options.back().jaw_contact_model = m.contact;  // named: jaws too
  }
  int candidates = 0;
  std::vector<std::vector<Contact>> grasps;
  std::vector<EvaluationOptions> options;  // options[g * width + j]
  FileGrasps file;
  if (from_file) {
    std::vector<EvaluationOptions> closure;  // pqh's Q1 under each contact model timed
    for (ContactModel contact : contact_models) {
      BenchMethod pqh{"pqh", Method::kPqh, Metric::kQ1};
      pqh.contact = contact;
      closure.push_back(optionsOf(pqh, model));
      if (!a.contact_model.empty()) closure.back().jaw_contact_model = contact;
    }
    file = readFileGrasps(object, a.grasp_file, closure, a.threads);
    report["grasps_read"] = file.read;
    report["grasps_not_force_closure"] = file.not_closure;
    report["grasps_with_errors"] = file.errors;
    if (file.specs.empty()) {
      throw InputError(a.grasp_file + ": no force-closure grasp to time among its " + std::to_string(file.read) +
                       " grasps (" + std::to_string(file.not_closure) + " not force closure, " +
                       std::to_string(file.errors) + " with errors)");
    }
    grasps = std::move(file.contacts);
    for (const GraspSpec& spec : file.specs) {
      for (const EvaluationOptions& o : method_options) options.push_back(resolveGraspOptions(spec, o, object));
    }
  } else {
    grasps = sampleForceClosureGrasps(object, model, contact_models, a, candidates);
    for (std::size_t g = 0; g < grasps.size(); ++g) options.insert(options.end(), method_options.begin(), method_options.end());
  }
  report["grasps"] = grasps.size();
  if (!from_file) report["candidates"] = candidates;
  double wall_s = 0.0;
  const std::size_t count = grasps.size(), width = methods.size();
  const std::vector<Cell> cells = timeMethods(object, grasps, width, options, a.threads, a.repeat, order == "method", wall_s);
  report["wall_seconds"] = wall_s;
  // every evaluation counts, the repeats too
  const double evaluated = static_cast<double>(count) * static_cast<double>(a.repeat);
  report["throughput_grasps_per_second"] = evaluated / wall_s;
  const std::vector<double> worst = agreement(cells, methods, count);
  const bool disagree = std::any_of(worst.begin(), worst.end(), [](double w) { return w > 1e-9; });

  // Phase 5: medians and 90th percentiles, and the median of grasp-by-grasp time ratios.
  auto column = [&](std::string_view label, OwsModel model = OwsModel::kVertex,
                    std::optional<ContactModel> contact = std::nullopt) -> std::ptrdiff_t {
    for (std::size_t j = 0; j < width; ++j) {
      if (methods[j].label == label && methods[j].ows_model == model &&
          methods[j].contact == contact.value_or(contact_models.front())) {
        return static_cast<std::ptrdiff_t>(j);
      }
    }
    return -1;
  };
  const bool several_contacts = contact_models.size() > 1;
  const std::string first_contact(toString(contact_models.front()));
  std::vector<std::vector<std::string>> rows = {
      {"method", "metric", "median_us", "p90_us", "facets", "x_brute", "x_paper", "x_qhull_q1", "max_rel_diff"}};
  // With several contact models: the median grasp-by-grasp time ratio to the same method under the first.
  if (several_contacts) rows.front().insert(rows.front().end() - 1, "t_over_" + first_contact);
  nlohmann::ordered_json per_method = nlohmann::ordered_json::object();
  for (std::size_t j = 0; j < width; ++j) {
    const std::ptrdiff_t brute = column("brute", methods[j].ows_model, methods[j].contact),
                         paper = column("paper", methods[j].ows_model, methods[j].contact),
                         qhull_q1 = column("qhull-q1", OwsModel::kVertex, methods[j].contact),
                         first = column(methods[j].label, methods[j].ows_model);
    std::vector<double> times, facets, over_brute, over_paper, over_qhull, over_first;
    for (std::size_t g = 0; g < count; ++g) {
      const Cell& c = cells[g * width + j];
      times.push_back(c.time_us);
      facets.push_back(static_cast<double>(c.quality.facets_built));
      if (brute >= 0) over_brute.push_back(cells[g * width + static_cast<std::size_t>(brute)].time_us / c.time_us);
      if (paper >= 0) over_paper.push_back(cells[g * width + static_cast<std::size_t>(paper)].time_us / c.time_us);
      if (qhull_q1 >= 0) over_qhull.push_back(cells[g * width + static_cast<std::size_t>(qhull_q1)].time_us / c.time_us);
      if (first >= 0) over_first.push_back(c.time_us / cells[g * width + static_cast<std::size_t>(first)].time_us);
    }
    const std::string metric(toString(methods[j].metric));
    nlohmann::ordered_json m;
    m["method"] = std::string(toString(methods[j].method));
    m["metric"] = metric;
    m["median_us"] = quantile(times, 0.5);
    m["p90_us"] = quantile(times, 0.9);
    m["median_facets"] = quantile(facets, 0.5);
    if (!over_brute.empty()) m["median_speedup_vs_brute"] = quantile(over_brute, 0.5);
    if (!over_paper.empty()) m["median_speedup_vs_paper"] = quantile(over_paper, 0.5);
    if (!over_qhull.empty()) m["median_speedup_vs_qhull_q1"] = quantile(over_qhull, 0.5);
    if (several_contacts) {
      m["contact_model"] = std::string(toString(methods[j].contact));
      if (!over_first.empty()) m["median_time_ratio_to_" + first_contact] = quantile(over_first, 0.5);
    }
    m["max_rel_diff"] = worst[j];
    per_method[nameOf(methods[j])] = m;
    rows.push_back({nameOf(methods[j]), metric, fixed(quantile(times, 0.5), 1), fixed(quantile(times, 0.9), 1),
                    fixed(quantile(facets, 0.5), 0), fixed(over_brute.empty() ? NAN : quantile(over_brute, 0.5), 2),
                    fixed(over_paper.empty() ? NAN : quantile(over_paper, 0.5), 2),
                    fixed(over_qhull.empty() ? NAN : quantile(over_qhull, 0.5), 2), formatValue(worst[j])});
    if (several_contacts) {
      rows.back().insert(rows.back().end() - 1, fixed(over_first.empty() ? NAN : quantile(over_first, 0.5), 2));
    }
  }
  report["exact_methods_agree"] = !disagree;

  std::cout << a.mesh.mesh << ": " << object.mesh().vertices.rows() << " vertices, " << report["ows_points"].get<std::size_t>()
            << " OWS points; " << count << " force-closure grasps of "
            << (from_file ? a.grasp_file + " (of its " + std::to_string(file.read) + " grasps; " +
                                std::to_string(file.not_closure) + " not force closure, " + std::to_string(file.errors) +
                                " with errors; a grasp's own friction and cone edges apply, else"
                          : std::to_string(a.contacts) + " contacts (" + std::to_string(candidates) + " candidates),")
            << " mu = " << a.friction << ", d = " << a.cone_edges << (from_file ? ")" : "")
            << (gws == GwsNorm::kLinf ? ", GWS linf" : "") << ", " << a.threads
            << " thread(s), " << a.order << " order"
            << (a.repeat > 1 ? ", the fastest of " + std::to_string(a.repeat) + " runs a cell" : std::string())
            << "\n";
  if (report.contains("setup")) {
    const auto& s = report["setup"];
    std::cout << "object set-up: graspq (OWS + support index) " << fixed(s["graspq_seconds"].get<double>() * 1e3, 2)
              << " ms, " << fixed(s["graspq_mib"].get<double>(), 1) << " MiB; CH(OWS) by qhull: "
              << s["qhull_status"].get<std::string>() << " after " << fixed(s["qhull_seconds"].get<double>(), 2) << " s, peak "
              << fixed(s["qhull_peak_mib"].get<double>(), 0) << " MiB"
              << (s["qhull_detail"].get<std::string>().empty() ? "" : " (" + s["qhull_detail"].get<std::string>() + ")")
              << "; ratio " << (s["speedup_is_lower_bound"].get<bool>() ? "> " : "")
              << fixed(s["speedup"].get<double>(), 0) << "x\n";
  }
  std::cout << "time per grasp (us), facets built, and the median of grasp-by-grasp speed-ups:\n";
  printTable(rows);
  std::cout << "throughput: " << fixed(evaluated * static_cast<double>(width) / wall_s, 1) << " evaluations/s ("
            << fixed(evaluated / wall_s, 2) << " grasps/s with every method"
            << (a.repeat > 1 ? ", each timed " + std::to_string(a.repeat) + " times" : std::string()) << ")\n";
  // Per partial-hull method: support queries per grasp, index nodes per query (medians), and the
  // worst grasp-by-grasp time ratio against brute over the force-closure grasps.
  for (std::size_t j = 0; j < width; ++j) {
    const std::ptrdiff_t brute = column("brute", methods[j].ows_model, methods[j].contact);
    std::vector<double> exact, bounds, nodes, scanned, expansions, slowest;
    for (std::size_t g = 0; g < count; ++g) {
      const Cell& c = cells[g * width + j];
      if (c.stats.evaluations == 0) continue;
      const double queries = static_cast<double>(c.stats.exact_queries + c.stats.bound_queries);
      exact.push_back(static_cast<double>(c.stats.exact_queries));
      bounds.push_back(static_cast<double>(c.stats.bound_queries));
      if (queries > 0) nodes.push_back(static_cast<double>(c.stats.nodes_visited) / queries);
      scanned.push_back(static_cast<double>(c.stats.points_scanned));
      expansions.push_back(static_cast<double>(c.stats.expansions));
      if (brute >= 0 && c.quality.force_closure) slowest.push_back(c.time_us / cells[g * width + static_cast<std::size_t>(brute)].time_us);
    }
    if (exact.empty()) continue;
    const double worst_ratio = slowest.empty() ? NAN : *std::max_element(slowest.begin(), slowest.end());
    std::cout << nameOf(methods[j]) << ": ";
    if (!nodes.empty()) {
      std::cout << "per grasp (medians) " << fixed(quantile(exact, 0.5), 0) << " exact and " << fixed(quantile(bounds, 0.5), 0)
                << " bound support queries, " << fixed(quantile(nodes, 0.5), 1) << " index nodes per query, "
                << fixed(quantile(scanned, 0.5), 0) << " OWS points scanned, " << fixed(quantile(expansions, 0.5), 0)
                << " expansions; ";
    }
    std::cout << "worst grasp " << (slowest.empty() ? "-" : fixed(1.0 / worst_ratio, 2) + "x brute") << "\n";
    per_method[nameOf(methods[j])]["median_exact_queries"] = quantile(exact, 0.5);
    per_method[nameOf(methods[j])]["median_bound_queries"] = quantile(bounds, 0.5);
    if (!nodes.empty()) per_method[nameOf(methods[j])]["median_nodes_per_query"] = quantile(nodes, 0.5);
    per_method[nameOf(methods[j])]["median_points_scanned"] = quantile(scanned, 0.5);
    per_method[nameOf(methods[j])]["median_expansions"] = quantile(expansions, 0.5);
    if (!slowest.empty()) per_method[nameOf(methods[j])]["worst_speedup_vs_brute"] = 1.0 / worst_ratio;
  }
  report["methods"] = per_method;
  if (disagree) std::cout << "WARNING: exact methods disagree beyond 1e-9 (max_rel_diff)\n";

  // Phase 6: the files.
  if (!a.json.empty()) {
    std::ofstream out(a.json);
    if (!out) throw InputError("cannot write " + a.json);
    out << report.dump(2) << "\n";
  }
  std::string csv = a.csv;
  if (csv.empty() && !a.plot.empty()) csv = a.plot + ".csv";
  if (!csv.empty()) {
    std::ofstream out(csv);
    if (!out) throw InputError("cannot write " + csv);
    out << "grasp,method,time_us,facets_built,force_closure,q1,qows,qellipsoid,status\n";
    out.precision(17);
    for (std::size_t g = 0; g < count; ++g) {
      for (std::size_t j = 0; j < width; ++j) {
        const Cell& c = cells[g * width + j];
        out << g << "," << nameOf(methods[j]) << "," << c.time_us << "," << c.quality.facets_built << ","
            << (c.quality.force_closure ? 1 : 0) << "," << c.quality.q1 << "," << c.quality.qows << ","
            << c.quality.qellipsoid << "," << toString(c.quality.status) << "\n";
      }
    }
  }
  if (!a.plot.empty()) plotFig5(csv, a.plot);
  return disagree ? 4 : 0;
}

}  // namespace graspq::cli
