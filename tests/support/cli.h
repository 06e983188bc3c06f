// Running the graspq executable from tests, as a user runs it.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/paths.h"

namespace graspq::testing {

struct CliRun {
  int exit_code;
  std::string out;
  std::string err;
};

/// Runs graspq with `arguments` (shell words), capturing stdout and stderr.
CliRun runCli(const std::string& arguments);
/// The same, named as the tests read: graspq("eval --mesh ...").
inline CliRun graspq(const std::string& arguments) { return runCli(arguments); }

/// A fixture for tests of the executable: skips them where it was not built.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (cliPath().empty()) GTEST_SKIP() << "graspq executable not built (GRASPQ_BUILD_APPS=OFF)";
  }
};

/// A file of examples/ (bundled with the sources).
std::string example(const std::string& name);

/// Parses JSON Lines.
std::vector<nlohmann::json> jsonLines(const std::string& text);

}  // namespace graspq::testing
