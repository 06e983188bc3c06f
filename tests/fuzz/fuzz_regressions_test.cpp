// Replays every seed (tests/fuzz/corpus/<harness>/) and every input a fuzz run found a problem with
// (tests/fuzz/regressions/<harness>/) through the real readers and evaluation, as the harnesses
// do: each must give a result or a clear InputError naming the file, never a crash or another
// exception. (The sanitizer build of the suite, scripts/test.sh --sanitize, also catches memory
// errors and undefined behaviour on them.)
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fuzz/evaluate_input.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/task_wrench_file.h"
#include "graspq/mesh/load_mesh.h"
#include "support/paths.h"

namespace graspq {
namespace {

std::vector<std::filesystem::path> inputsOf(const std::string& harness) {
  std::vector<std::filesystem::path> files;
  for (const char* folder : {"corpus", "regressions"}) {
    const std::filesystem::path dir = testing::sourceDir() / "tests" / "fuzz" / folder / harness;
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Copies `input` to a temporary file with the extension the reader needs.
std::filesystem::path withExtension(const std::filesystem::path& input, const std::string& extension) {
  const std::filesystem::path copy =
      std::filesystem::temp_directory_path() / ("graspq-fuzz-replay-" + input.filename().string() + extension);
  std::filesystem::copy_file(input, copy, std::filesystem::copy_options::overwrite_existing);
  return copy;
}

/// Runs `f`; an InputError must name `file` and be one line.
template <typename F>
void acceptsOrRefusesClearly(const std::filesystem::path& file, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

class MeshInputs : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshInputs, LoadOrGiveAClearError) {
  const std::string harness = GetParam();
  const std::vector<std::filesystem::path> inputs = inputsOf(harness);
  ASSERT_FALSE(inputs.empty()) << "no seeds for " << harness;
  for (const auto& input : inputs) {
    SCOPED_TRACE(input.string());
    const std::filesystem::path file = withExtension(input, "." + harness);
    for (const bool strict : {true, false}) {
      acceptsOrRefusesClearly(file, [&] { loadMesh(file, MeshLoadOptions{.strict_stl = strict}); });
    }
    std::filesystem::remove(file);
  }
}

INSTANTIATE_TEST_SUITE_P(FuzzReplay, MeshInputs, ::testing::Values("off", "stl", "obj", "ply"));

TEST(FuzzReplay, GraspFilesGiveEveryLineAGraspOrAnErrorThatDumpsAsJson) {
  const std::vector<std::filesystem::path> inputs = inputsOf("grasp_line");
  ASSERT_FALSE(inputs.empty());
  for (const auto& input : inputs) {
    SCOPED_TRACE(input.string());
    std::size_t lines = 0;
    {
      std::ifstream in(input, std::ios::binary);
      for (std::string text; std::getline(in, text);) lines += text.find_first_not_of(" \t\r") != std::string::npos;
    }
    const std::vector<GraspLine> read = readGraspFile(input);
    EXPECT_EQ(read.size(), lines);
    for (const GraspLine& line : read) {
      EXPECT_NE(line.grasp.has_value(), !line.error.empty());
      nlohmann::json record = {{"id", line.id}, {"error", line.error}};
      if (line.grasp) record["grasp"] = graspToJson(*line.grasp);
      EXPECT_NO_THROW((void)record.dump()) << line.error;
    }
  }
}

TEST(FuzzReplay, TaskWrenchFilesLoadOrGiveAClearError) {
  const std::vector<std::filesystem::path> inputs = inputsOf("task_wrench");
  ASSERT_FALSE(inputs.empty());
  for (const auto& input : inputs) {
    SCOPED_TRACE(input.string());
    acceptsOrRefusesClearly(input, [&] { readTaskWrenchFile(input); });
  }
}

TEST(FuzzReplay, EvaluationOfFuzzedContactsGivesAStatusOrAnInputError) {
  const std::vector<std::filesystem::path> inputs = inputsOf("evaluate");
  ASSERT_FALSE(inputs.empty());
  for (const auto& input : inputs) {
    SCOPED_TRACE(input.string());
    std::ifstream in(input, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string data = bytes.str();
    EXPECT_NO_THROW(fuzz::evaluateFuzzInput(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
  }
}

}  // namespace
}  // namespace graspq
