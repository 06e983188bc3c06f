// Files the tests write and read back.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace graspq::testing {

/// A directory of its own for this process's files, graspq-<name>-<pid> in the temporary
/// directory (CTest runs tests in parallel processes), created on the first call.
inline std::filesystem::path scratchDirectory(const std::string& name) {
  const auto directory = std::filesystem::temp_directory_path() / ("graspq-" + name + "-" + std::to_string(getpid()));
  std::filesystem::create_directories(directory);
  return directory;
}

/// Writes `content` byte for byte to the file `name` in the temporary directory; returns its path.
inline std::filesystem::path writeTempFile(const std::string& name, const std::string& content) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

/// The whole file, byte for byte.
inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace graspq::testing
