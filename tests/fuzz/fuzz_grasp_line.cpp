// libFuzzer harness: grasp files (readGraspFile, parseGrasp) and the records made of what they
// return. Every line must come back as a grasp or an error; ids and errors must dump as JSON (an
// invalid UTF-8 byte must not make nlohmann throw when the record is written).
#include <nlohmann/json.hpp>

#include "fuzz_file.h"
#include "graspq/grasp/grasp_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = fuzzInputFile(".jsonl", data, size);
  try {
    for (const graspq::GraspLine& line : graspq::readGraspFile(path)) {
      if (line.grasp.has_value() == !line.error.empty()) __builtin_trap();  // exactly one of them
      nlohmann::json record = {{"id", line.id}, {"line", line.line}};
      if (line.grasp) {
        record["grasp"] = graspq::graspToJson(*line.grasp);
        for (const graspq::Contact& c : line.grasp->contacts) {
          if (!c.position.allFinite() || c.position.cwiseAbs().maxCoeff() > 1e9) __builtin_trap();
        }
      } else {
        record["error"] = line.error;
      }
      (void)record.dump();  // throws type_error.316 on invalid UTF-8: a finding
    }
  } catch (const graspq::InputError&) {  // the file cannot be opened: not expected here
    __builtin_trap();
  }
  return 0;
}
