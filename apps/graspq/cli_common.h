// Helpers every graspq subcommand shares: loading an object (printing what the library warns
// about), number formatting and tables. Everything else is the library's evaluation layer
// (graspq/grasp/evaluation.h).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "graspq/grasp/evaluation.h"

namespace graspq::cli {

/// Adds --mesh and --lenient-stl to a subcommand.
void addMeshOptions(CLI::App* command, MeshArguments& mesh);

/// A subcommand of `app` about one object: `name`, `description`, and the mesh options.
CLI::App* addMeshCommand(CLI::App& app, const std::string& name, const std::string& description, MeshArguments& mesh);

/// Prints "graspq: warning: <message>" on stderr.
void warn(const std::string& message);

/// Prints the warnings of many grasps on stderr without flooding it: the first `limit` in full,
/// then, at finish(), one line with how many more there were (they are all in the records).
class GraspWarnings {
 public:
  explicit GraspWarnings(std::size_t limit = 10) : limit_(limit) {}
  void add(const std::string& message);
  void add(const std::vector<std::string>& messages) {
    for (const std::string& m : messages) add(m);
  }
  /// "N more warnings (...)" when some were not printed; `where` says where they all are.
  void finish(const std::string& where);
  std::size_t count() const { return count_; }

 private:
  std::size_t limit_;
  std::size_t count_ = 0;
};

/// Adds --normal-tolerance-deg and --distance-tolerance (docs/inputs.md).
void addContactCheckOptions(CLI::App* command, ContactCheckArguments& arguments);

/// Adds --ows-model vertex|face (docs/ows-model.md), one definition for every subcommand.
void addOwsModelOption(CLI::App* command, std::string& ows_model);

/// Adds --gws l1|linf (the norm of the contact forces; docs/design.md, "The L-infinity GWS").
void addGwsOption(CLI::App* command, std::string& gws);
/// The contact model of a subcommand's grasps (FrictionModel::contact and torsional_friction).
struct ContactModelArguments {
  /// Empty when --contact-model is not given: hard contacts, and soft ones for jaw grasps.
  std::string contact_model;
  std::optional<double> torsional_friction;  // not given: the object's default
  /// `model` with this contact model (hard when none is named) and gamma (validated with the rest by
  /// validateFrictionModel).
  void applyTo(FrictionModel& model) const;
  /// `options.friction` as applyTo() does, and a named model for jaw grasps too
  /// (EvaluationOptions::jaw_contact_model).
  void applyTo(EvaluationOptions& options) const;
};

/// Adds --contact-model hard|soft|frictionless and --torsional-friction (docs/design.md section 1,
/// "Contact models"), one definition for every subcommand. `per_grasp`: the help says that a
/// grasp line's (or contact's) own "contact_model" and "torsional_friction" override them.
/// `several`: --contact-model takes a comma-separated list (bench: each method once per model).
void addContactModelOptions(CLI::App* command, std::string& contact_model, std::optional<double>& torsional_friction,
                            bool per_grasp = true, bool several = false);
inline void addContactModelOptions(CLI::App* command, ContactModelArguments& arguments, bool per_grasp = true) {
  addContactModelOptions(command, arguments.contact_model, arguments.torsional_friction, per_grasp);
}

/// Adds every option of `graspq eval` (--grasps, --metric, --method, ..., --progress-interval): one
/// definition for eval and robust.
void addEvalOptions(CLI::App* command, EvalArguments& eval);

/// The evaluation options of eval's arguments (not yet validated: validateEvaluationOptions()).
/// @throws InputError for a task wrench file that cannot be read, an unknown name, qtws without
/// --tws, resistance without a wrench, a bad --mass.
EvaluationOptions evaluationOptions(const EvalArguments& arguments);

/// Loads the mesh and prints its warnings (the loader's and the library's objectWarnings()).
std::unique_ptr<const GraspedObject> loadObject(const MeshArguments& arguments);

/// What eval and robust read before their first grasp, in the order that fails fast: the options
/// (validated), the contact check, the grasp file, and only then the mesh.
struct EvalInputs {
  EvaluationOptions options;
  ContactCheckOptions check;
  std::vector<GraspLine> lines;
  std::unique_ptr<const GraspedObject> object;
};
/// @throws InputError for bad options, --threads < 1, or a grasp file or mesh that cannot be read.
EvalInputs readEvalInputs(const EvalArguments& arguments);

/// Appends the name of every selected metric, in metricNames() order, followed by `suffix`.
void appendMetricColumns(std::vector<std::string>& header, const MetricSelection& metrics,
                         const std::string& suffix = "");

/// %.6g
std::string formatValue(double value);

/// Prints rows as left-aligned columns, the first row as the header, with a rule under it.
void printTable(const std::vector<std::vector<std::string>>& rows);

}  // namespace graspq::cli
