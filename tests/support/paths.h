// Where the tests find the project's files, its data/ folder and the graspq executable.
#pragma once

#include <filesystem>

namespace graspq::testing {

inline std::filesystem::path sourceDir() { return GRASPQ_SOURCE_DIR; }
/// data/ of the checkout: the meshes, bad inputs and reference values (data/README.md).
inline std::filesystem::path dataDir() { return sourceDir() / "data"; }
inline std::filesystem::path cliPath() { return GRASPQ_CLI_PATH; }

}  // namespace graspq::testing
