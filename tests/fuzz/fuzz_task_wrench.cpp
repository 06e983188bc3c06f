// libFuzzer harness: task wrench files (readTaskWrenchFile).
#include "fuzz_file.h"
#include "graspq/grasp/task_wrench_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = fuzzInputFile(".tws", data, size);
  try {
    const graspq::WrenchPoints points = graspq::readTaskWrenchFile(path);
    if (points.rows() == 0 || !points.allFinite() || points.cwiseAbs().maxCoeff() > 1e9) __builtin_trap();
  } catch (const graspq::InputError&) {
  }
  return 0;
}
