// libFuzzer harness: grasp files (readGraspFile, parseGrasp) and the records made of what they
// return. Every line must come back as a grasp or an error; ids and errors must dump as JSON (an
// invalid UTF-8 byte must not make nlohmann throw when the record is written). A file that starts
// as a JSON array and is not valid JSON is one InputError, and only such a file. simdjson's reading
// of the lines (JsonLineParser::kFast, readGraspFile's) must be nlohmann-json's alone: the same
// ids, errors and grasps to the bit.
#include <nlohmann/json.hpp>
#include <string>

#include "fuzz_file.h"
#include "grasp_reading.h"
#include "graspq/grasp/grasp_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = fuzzInputFile(".jsonl", data, size);
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (graspq::testing::describeReading(text, graspq::JsonLineParser::kFast) !=
      graspq::testing::describeReading(text, graspq::JsonLineParser::kNlohmann)) {
    __builtin_trap();
  }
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
  } catch (const graspq::InputError& e) {
    // One message for the whole file is right only for a file that starts as a JSON array but is
    // not valid JSON (readGraspFile); anything else would mean the file could not be opened.
    std::size_t first = 0;
    while (first < size && (data[first] == ' ' || data[first] == '\t' || data[first] == '\r' || data[first] == '\n')) {
      ++first;
    }
    if (first == size || data[first] != '[' ||
        std::string(e.what()).find("starts as a JSON array of grasps but is not valid JSON") == std::string::npos) {
      __builtin_trap();
    }
  }
  return 0;
}
