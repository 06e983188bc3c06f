// What readGraspText reads of a text, as lines of text: the fuzz harness of grasp lines and
// tests/grasp/grasp_file_parser_test.cpp compare simdjson's reading (JsonLineParser::kFast) with
// nlohmann-json's alone by it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspq/grasp/grasp_file.h"

namespace graspq::testing {

/// A line of text a GraspLine (its number, id, error, grasp and warnings; graspToJson prints each
/// double in its shortest round-trip form, so equal text is equal bits, -0.0 included), or the
/// message of the InputError readGraspText threw (a text that starts as a JSON array but is not
/// valid JSON: one error for the whole file). `grasps`, if given, counts the lines read as grasps;
/// `threads`: readGraspText's.
inline std::vector<std::string> describeReading(const std::string& text, JsonLineParser parser, int* grasps = nullptr,
                                                int threads = 1) {
  std::vector<std::string> described;
  try {
    for (const GraspLine& line : readGraspText(text, "file.jsonl", parser, threads)) {
      std::string row = std::to_string(line.line) + " | " + line.id + " | " + line.error;
      if (line.grasp) {
        row += " | " + graspToJson(*line.grasp).dump();
        for (const std::string& warning : line.grasp->warnings) row += " | " + warning;
        if (grasps != nullptr) ++*grasps;
      }
      described.push_back(std::move(row));
    }
  } catch (const InputError& e) {
    described.push_back(std::string("InputError: ") + e.what());
  }
  return described;
}

}  // namespace graspq::testing
