#include "commands.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/evaluation.h"
#include "graspq/grasp/task_wrench_file.h"

namespace graspq::cli {
namespace {

// The signal that stopped `graspq eval` (SIGINT or SIGTERM), 0 while none did. A lock-free atomic
// is safe to store to from a signal handler.
std::atomic<int> g_eval_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

void onEvalSignal(int signal) { g_eval_signal.store(signal, std::memory_order_relaxed); }

int evalInterrupted() { return g_eval_signal.load(std::memory_order_relaxed); }

/// Routes SIGINT and SIGTERM to g_eval_signal while it lives. SA_RESETHAND: a second signal ends
/// the process at once.
class SignalsStopEvaluation {
 public:
  SignalsStopEvaluation() {
    g_eval_signal.store(0);
    struct sigaction action {};
    action.sa_handler = onEvalSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    installed_int_ = sigaction(SIGINT, &action, &previous_int_) == 0;
    installed_term_ = sigaction(SIGTERM, &action, &previous_term_) == 0;
  }
  ~SignalsStopEvaluation() {
    if (installed_int_) sigaction(SIGINT, &previous_int_, nullptr);
    if (installed_term_) sigaction(SIGTERM, &previous_term_, nullptr);
  }
  SignalsStopEvaluation(const SignalsStopEvaluation&) = delete;
  SignalsStopEvaluation& operator=(const SignalsStopEvaluation&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
  bool installed_int_ = false;
  bool installed_term_ = false;
};

}  // namespace

int runInfo(const InfoArguments& arguments) {
  if (arguments.cone_edges < 3) throw InputError("a friction cone needs at least 3 edges, got " + std::to_string(arguments.cone_edges));
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;
  const MeshProperties& p = object.properties();
  const OrientationReport& o = object.orientation();
  // Self-intersections only here (about 0.3 s for 70k triangles): nothing else depends on them.
  const bool self_intersecting = orientMesh(object.mesh(), {.check_self_intersections = true}).report.self_intersecting;
  nlohmann::json out = {
      {"mesh", arguments.mesh.mesh},
      {"vertices", object.mesh().vertices.rows()},
      {"triangles", object.mesh().triangles.rows()},
      {"closed", p.closed},
      {"boundary_edges", p.boundary_edges},
      {"nonmanifold_edges", p.nonmanifold_edges},
      {"degenerate_triangles", p.degenerate_triangles},
      {"orientation_flipped", p.orientation_flipped},
      {"reoriented_triangles", o.reoriented_triangles},
      {"orientable", o.orientable},
      {"incompatible_edges", o.incompatible_edges},
      {"nonmanifold_vertices", o.nonmanifold_vertices},
      {"components", o.components},
      {"closed_components", o.closed_components},
      {"self_intersecting", self_intersecting},
      {"area", p.area},
      {"volume", p.closed ? nlohmann::json(p.volume) : nlohmann::json(nullptr)},
      {"area_centroid", toJson(p.area_centroid)},
      {"center_of_mass", toJson(p.center_of_mass)},
      {"center_of_mass_is_area_centroid", p.center_is_area_centroid},
      {"rho", p.rho},
      {"ows_vertices", p.normal_vertices.size()},
      {"cone_edges", arguments.cone_edges},
      {"ows_points", p.normal_vertices.size() * static_cast<std::size_t>(arguments.cone_edges)},
  };
  std::cout << out.dump(2) << "\n";
  return 0;
}

int runEval(const EvalArguments& arguments) {
  const EvalInputs inputs = readEvalInputs(arguments);
  const EvaluationOptions& options = inputs.options;
  const ContactCheckOptions& check = inputs.check;
  const std::vector<GraspLine>& lines = inputs.lines;
  const GraspedObject& object = *inputs.object;

  const bool table = arguments.format == "table";
  std::vector<std::string> header = {"id", "fc"};
  appendMetricColumns(header, options.metrics);
  header.insert(header.end(), {"mu", "d", "status", "facets", "time_us"});
  std::vector<std::vector<std::string>> rows = {header};
  std::vector<std::string> notes;  // a table's last column: snapped contacts, warnings
  GraspWarnings warnings;
  std::size_t ok = 0, not_closure = 0, limited = 0, failed = 0, errors = 0, jaws_open = 0;
  double total_us = 0.0;
  auto write = [&](const GraspLine& line, const GraspEvaluation* evaluation) {
    nlohmann::ordered_json record;
    if (evaluation == nullptr) {
      record = errorRecord(line.id, line.error);
      ++errors;
      warn(line.error);
    } else {
      record = evaluationRecord(*evaluation, options.metrics);
      warnings.add(evaluation->warnings);
      if (!evaluation->ok()) {
        ++errors;
        warn(evaluation->error);
      } else {
        total_us += evaluation->time_us;
        switch (evaluation->quality.status) {
          case QualityStatus::kOk: ++ok; break;
          case QualityStatus::kNotForceClosure: ++not_closure; break;
          case QualityStatus::kLimitExceeded:
          case QualityStatus::kTimeLimit: ++limited; break;
          case QualityStatus::kJawsMiss:
          case QualityStatus::kJawsCannotClose: ++jaws_open; break;
          default: ++failed; break;
        }
      }
    }
    const std::string status = record["status"].get<std::string>();
    if (table) {
      auto value = [&](std::string_view key) {
        return record.contains(key) ? formatValue(record[std::string(key)].get<double>()) : std::string("-");
      };
      const std::string fc = record.contains("force_closure") ? (record["force_closure"].get<bool>() ? "yes" : "no") : "-";
      std::vector<std::string> row = {line.id, fc};
      for (const NamedValue<Metric>& metric : metricNames()) {
        if (options.metrics.has(metric.value)) row.push_back(value(metric.name));
      }
      row.insert(row.end(), {value("friction"), value("cone_edges"), status, value("facets_built"), value("time_us")});
      rows.push_back(row);
      std::string note;
      if (record.contains("snapped")) note = "snapped";
      if (record.contains("warnings")) {
        const std::size_t n = record["warnings"].size();
        note += std::string(note.empty() ? "" : ", ") + std::to_string(n) + (n == 1 ? " warning" : " warnings");
      }
      notes.push_back(note);
    } else {
      std::cout << record.dump() << "\n";
    }
  };

  // Chunks of lines, each evaluated in parallel and written (in input order) and flushed as soon
  // as it is done, so that a killed run keeps every record it finished. A chunk grows while it
  // takes under a quarter of a second, so records reach the output at least about every second
  // (or one slow grasp later); SIGINT and SIGTERM stop the run between chunks.
  const SignalsStopEvaluation signals;
  const auto run_start = std::chrono::steady_clock::now();
  auto last_progress = run_start;
  std::size_t done = 0, chunk = static_cast<std::size_t>(arguments.threads);
  while (done < lines.size() && !evalInterrupted()) {
    const std::size_t end = std::min(lines.size(), done + chunk);
    std::vector<GraspSpec> grasps;
    for (std::size_t i = done; i < end; ++i) {
      if (lines[i].grasp) grasps.push_back(*lines[i].grasp);
    }
    const auto chunk_start = std::chrono::steady_clock::now();
    const std::vector<GraspEvaluation> evaluations = evaluateGrasps(object, grasps, options, arguments.threads, check);
    std::size_t next = 0;
    for (std::size_t i = done; i < end; ++i) write(lines[i], lines[i].grasp ? &evaluations[next++] : nullptr);
    if (!table) std::cout.flush();
    done = end;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - chunk_start).count() < 0.25) chunk = std::min<std::size_t>(chunk * 2, 4096);
    if (arguments.progress_interval_s > 0.0 && done < lines.size() &&
        std::chrono::duration<double>(now - last_progress).count() >= arguments.progress_interval_s) {
      last_progress = now;
      std::cerr << "graspq: eval: " << done << " of " << lines.size() << " grasps, "
                << formatValue(std::chrono::duration<double>(now - run_start).count()) << " s" << std::endl;
    }
  }
  if (table) {
    // The notes column only when a grasp has a note, and what the notes mean under the table.
    if (std::any_of(notes.begin(), notes.end(), [](const std::string& n) { return !n.empty(); })) {
      rows.front().push_back("notes");
      for (std::size_t r = 0; r < notes.size(); ++r) rows[r + 1].push_back(notes[r]);
    }
    printTable(rows);
    if (rows.front().back() == "notes") {
      std::cout << "\nsnapped: contacts without a normal were moved onto the surface; warnings: the contact check "
                   "or the grasp line (printed on stderr; --format jsonl has them in each record)\n";
    }
  }
  warnings.finish("every record has its own \"warnings\"");
  std::cout.flush();
  std::cerr << "graspq: " << done << " grasps: " << ok << " force closure, " << not_closure
            << " not force closure, " << limited << " stopped by a limit, " << failed << " numerical failures, "
            << (jaws_open > 0 ? std::to_string(jaws_open) + " jaw grasps whose jaws did not close, " : std::string())
            << errors << " malformed; method " << toString(options.method) << ", " << formatValue(total_us / 1000.0)
            << " ms in metrics (object set-up excluded)\n";
  if (const int signal = evalInterrupted(); signal != 0) {
    std::cerr << "graspq: interrupted by " << (signal == SIGTERM ? "SIGTERM" : "SIGINT") << ": evaluated " << done
              << " of " << lines.size() << " grasps; the records of those were written\n";
    return 128 + signal;  // 130 for SIGINT, 143 for SIGTERM, as a shell reports them
  }
  return errors > 0 ? 2 : 0;
}

}  // namespace graspq::cli
