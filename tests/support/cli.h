// Running the graspq executable from tests, as a user runs it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace graspq::testing {

struct CliRun {
  int exit_code;
  std::string out;
  std::string err;
};

/// Runs graspq with `arguments` (shell words), capturing stdout and stderr.
CliRun runCli(const std::string& arguments);

/// A file of examples/ (bundled with the sources).
std::string example(const std::string& name);

/// Parses JSON Lines.
std::vector<nlohmann::json> jsonLines(const std::string& text);

}  // namespace graspq::testing
