// Where the tests find the project's files, ../shared and the graspq executable.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace graspq::testing {

inline std::filesystem::path sourceDir() { return GRASPQ_SOURCE_DIR; }
inline std::filesystem::path sharedDir() { return GRASPQ_SHARED_DIR; }
inline bool haveShared() { return std::filesystem::is_directory(sharedDir() / "meshes"); }
inline std::filesystem::path cliPath() { return GRASPQ_CLI_PATH; }

}  // namespace graspq::testing

/// Skips the current test, visibly, when ../shared is not beside the checkout.
#define GRASPQ_REQUIRE_SHARED()                                                                  \
  do {                                                                                           \
    if (!::graspq::testing::haveShared()) {                                                      \
      GTEST_SKIP() << "../shared not found at " << ::graspq::testing::sharedDir()                \
                   << ": skipping a test that needs the shared meshes or reference values";      \
    }                                                                                            \
  } while (false)
