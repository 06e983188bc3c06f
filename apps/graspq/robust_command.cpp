#include "robust_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>

#include "cli_common.h"
#include "graspq/grasp/grasp_file.h"

namespace graspq::cli {

RobustOptions robustOptions(long long samples, const PerturbationArguments& sigmas, std::uint64_t seed,
                            const std::string& samples_flag) {
  if (samples < 1) throw InputError(samples_flag + " must be at least 1, got " + std::to_string(samples));
  RobustOptions options;
  options.samples = static_cast<std::size_t>(samples);
  options.sigma_position = sigmas.sigma_position;
  options.sigma_rotation_deg = sigmas.sigma_rotation_deg;
  options.sigma_friction = sigmas.sigma_friction;
  options.sigma_normal_deg = sigmas.sigma_normal_deg;
  options.seed = seed;
  try {
    validateRobustOptions(options);
  } catch (const InputError& e) {
    // The library names its parameters (samples, sigma_position); the flags are --sigma-position, ...
    std::string message = e.what();
    if (message.rfind("samples ", 0) == 0) throw InputError(samples_flag + message.substr(7));
    for (char& c : message) {
      if (c == '_') c = '-';
    }
    throw InputError("--" + message);
  }
  return options;
}

void addPerturbationOptions(CLI::App* command, PerturbationArguments& arguments) {
  command->add_option("--sigma-position", arguments.sigma_position,
                      "object translation, standard deviation per axis (mesh units; 0: none)")
      ->default_val(0.0);
  command->add_option("--sigma-rotation", arguments.sigma_rotation_deg,
                      "object rotation about the centre of mass: angle standard deviation in degrees, uniform axis")
      ->default_val(0.0);
  command->add_option("--sigma-friction", arguments.sigma_friction,
                      "friction coefficient standard deviation (absolute; clamped to [0.001, 1e6])")
      ->default_val(0.0);
  command->add_option("--sigma-normal", arguments.sigma_normal_deg,
                      "tilt of each contact normal: angle standard deviation in degrees, uniform direction")
      ->default_val(0.0);
}

CLI::App* addRobustCommand(CLI::App& app, RobustArguments& arguments) {
  CLI::App* command = addMeshCommand(
      app, "robust",
      "robust quality: every eval option, plus S perturbed copies of each grasp (object pose, friction, normals) "
      "and the statistics of their metrics (docs/robust.md); JSON Lines out",
      arguments.eval.mesh);
  addEvalOptions(command, arguments.eval);
  command->add_option("--samples,-s", arguments.samples, "perturbed copies per grasp, S >= 1")->required();
  addPerturbationOptions(command, arguments.sigmas);
  command->add_option("--seed", arguments.seed, "random seed: sample s of grasp line g is drawn from (seed, g, s) alone")
      ->default_val(1);
  return command;
}

int runRobust(const RobustArguments& arguments) {
  const EvalArguments& eval = arguments.eval;
  const RobustOptions robust = robustOptions(arguments.samples, arguments.sigmas, arguments.seed);
  const EvalInputs inputs = readEvalInputs(eval);
  const EvaluationOptions& options = inputs.options;
  const ContactCheckOptions& check = inputs.check;
  const std::vector<GraspLine>& lines = inputs.lines;
  const GraspedObject& object = *inputs.object;

  const bool table = eval.format == "table";
  std::vector<std::string> header = {"id", "fc"};
  appendMetricColumns(header, options.metrics);
  header.emplace_back("p_fc");
  appendMetricColumns(header, options.metrics, "_mean");
  header.insert(header.end(), {"errors", "status"});
  std::vector<std::vector<std::string>> rows = {header};
  GraspWarnings warnings;
  std::size_t errors = 0, sample_errors = 0, done = 0;
  double total_us = 0.0;
  auto write = [&](const GraspLine& line, const RobustEvaluation* evaluation) {
    nlohmann::ordered_json record;
    if (evaluation == nullptr) {
      record = errorRecord(line.id, line.error);
      ++errors;
      warn(line.error);
    } else {
      record = robustRecord(*evaluation, options.metrics);
      warnings.add(evaluation->nominal.warnings);
      if (!evaluation->nominal.ok()) {
        ++errors;
        warn(evaluation->nominal.error);
      } else {
        total_us += evaluation->nominal.time_us + evaluation->time_us;
        sample_errors += evaluation->errors;
      }
    }
    if (!table) {
      std::cout << record.dump() << "\n";
      return;
    }
    auto number = [](const nlohmann::ordered_json& j) {
      return j.is_number() ? formatValue(j.get<double>()) : std::string("-");
    };
    std::vector<std::string> row = {
        line.id, record.contains("force_closure") ? (record["force_closure"].get<bool>() ? "yes" : "no") : "-"};
    for (const NamedValue<Metric>& metric : metricNames()) {
      if (options.metrics.has(metric.value)) {
        row.push_back(record.contains(metric.name) ? number(record[std::string(metric.name)]) : "-");
      }
    }
    const bool has_robust = record.contains("robust");
    row.push_back(has_robust ? number(record["robust"]["p_force_closure"]) : "-");
    for (const NamedValue<Metric>& metric : metricNames()) {
      if (!options.metrics.has(metric.value)) continue;
      const bool stats = has_robust && record["robust"][std::string(metric.name)].is_object();
      row.push_back(stats ? number(record["robust"][std::string(metric.name)]["mean"]) : "-");
    }
    row.push_back(has_robust ? std::to_string(record["robust"]["errors"].get<std::size_t>()) : "-");
    row.push_back(record["status"].get<std::string>());
    rows.push_back(row);
  };

  // Chunks of lines (growing while a chunk takes under a quarter of a second), each evaluated in
  // parallel over its (grasp, sample) pairs and written in input order as soon as it is done.
  std::size_t chunk = 1;
  while (done < lines.size()) {
    const std::size_t end = std::min(lines.size(), done + chunk);
    std::vector<GraspSpec> grasps;
    std::vector<std::size_t> indices;  // the line's index in the file: the grasp's seed index
    for (std::size_t i = done; i < end; ++i) {
      if (!lines[i].grasp) continue;
      grasps.push_back(*lines[i].grasp);
      indices.push_back(i);
    }
    const auto start = std::chrono::steady_clock::now();
    const std::vector<RobustEvaluation> evaluations =
        evaluateRobust(object, grasps, options, robust, eval.threads, check, indices);
    std::size_t next = 0;
    for (std::size_t i = done; i < end; ++i) write(lines[i], lines[i].grasp ? &evaluations[next++] : nullptr);
    if (!table) std::cout.flush();
    done = end;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 0.25) {
      chunk = std::min<std::size_t>(chunk * 2, 1024);
    }
  }
  if (table) printTable(rows);
  warnings.finish("every record has its own \"warnings\"");
  std::cout.flush();
  std::cerr << "graspq: robust: " << done << " grasps x " << robust.samples << " samples, " << sample_errors
            << " error samples, " << errors << " malformed or invalid grasps; method " << toString(options.method)
            << ", " << formatValue(total_us / 1000.0) << " ms in metrics (object set-up excluded)\n";
  return errors > 0 ? 2 : 0;
}

}  // namespace graspq::cli
