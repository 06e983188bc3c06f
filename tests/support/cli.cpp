#include "support/cli.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "support/paths.h"

namespace graspq::testing {

CliRun runCli(const std::string& arguments) {
  // One file per process and call: CTest runs tests in parallel processes.
  static int calls = 0;
  const auto err_path = std::filesystem::temp_directory_path() /
                        ("graspq-cli-" + std::to_string(getpid()) + "-" + std::to_string(++calls) + ".err");
  const std::string command = cliPath().string() + " " + arguments + " 2>" + err_path.string();
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  std::stringstream err;
  {
    std::ifstream err_file(err_path);
    err << err_file.rdbuf();
  }
  std::filesystem::remove(err_path);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err.str()};
}

std::string example(const std::string& name) { return (sourceDir() / "examples" / name).string(); }

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> records;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) records.push_back(nlohmann::json::parse(line));
  return records;
}

}  // namespace graspq::testing
