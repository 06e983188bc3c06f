// Helpers every graspq subcommand shares: loading an object (printing what the library warns
// about), number formatting and tables. Everything else is the library's evaluation layer
// (graspq/grasp/evaluation.h).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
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

/// Loads the mesh and prints its warnings (the loader's and the library's objectWarnings()).
std::unique_ptr<const GraspedObject> loadObject(const MeshArguments& arguments);

/// %.6g
std::string formatValue(double value);

/// Prints rows as left-aligned columns, the first row as the header, with a rule under it.
void printTable(const std::vector<std::vector<std::string>>& rows);

}  // namespace graspq::cli
