// The simdjson reading of JSON Lines (JsonLineParser::kFast) against nlohmann-json alone
// (kNlohmann): the same lines, ids, errors, warnings and grasps, to the bit, on every grasp file of
// the repository, on lines made to find where two JSON parsers differ, and on seeded mutations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/grasp_reading.h"
#include "graspq/grasp/grasp_file.h"
#include "support/files.h"
#include "support/paths.h"

namespace graspq {
namespace {

/// Reads `text` both ways and expects the same; returns how many lines were grasps.
int expectSameReading(const std::string& text, const std::string& what) {
  int grasps = 0;
  const std::vector<std::string> fast = testing::describeReading(text, JsonLineParser::kFast, &grasps);
  const std::vector<std::string> reference = testing::describeReading(text, JsonLineParser::kNlohmann);
  EXPECT_EQ(fast.size(), reference.size()) << what;
  for (std::size_t i = 0; i < std::min(fast.size(), reference.size()); ++i) {
    EXPECT_EQ(fast[i], reference[i]) << what << ", line " << i + 1;
  }
  return grasps;
}

/// The non-blank lines of the JSON Lines files under `folders` of the repository.
std::vector<std::string> repositoryLines(std::initializer_list<const char*> folders = {"data", "examples", "tests/fuzz/corpus"}) {
  std::vector<std::string> lines;
  for (const char* folder : folders) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(testing::sourceDir() / folder)) {
      if (entry.path().extension() != ".jsonl") continue;
      std::istringstream in(testing::readFile(entry.path()));
      for (std::string line; std::getline(in, line);) {
        if (line.find_first_not_of(" \t\r\n") != std::string::npos) lines.push_back(line);
      }
    }
  }
  return lines;
}

/// a and b are the same value with the same types throughout (nlohmann-json's == would take the
/// unsigned 1 for the signed 1 and -0.0 for 0.0), numbers to the bit, keys in the same order.
bool identical(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
      if (i.key() != j.key() || !identical(*i, *j)) return false;
    }
    return true;
  }
  if (a.is_array()) {
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (!identical(a[k], b[k])) return false;
    }
    return true;
  }
  if (a.is_number_float()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::memcmp(&x, &y, sizeof x) == 0;
  }
  return a == b;
}

constexpr const char* kContact = R"({"position": [1, 0, 0], "normal": [-1, 0, 0]})";

std::string graspWith(const std::string& value) {
  return std::string(R"({"id": "g", "contacts": [)") + kContact + "," + kContact + "], " + value + "}";
}

TEST(GraspFileParser, SimdjsonReadsEveryValidLineAsNlohmannJsonDoes) {
  // The fast path is taken: every line of data/ and examples/ is valid JSON, and simdjson's reading
  // is nlohmann-json's, types and bits included.
  const std::vector<std::string> lines = repositoryLines({"data", "examples"});
  ASSERT_GE(lines.size(), 200u);
  for (const std::string& line : lines) {
    const std::optional<nlohmann::json> fast = parseJsonLineFast(line);
    ASSERT_TRUE(fast.has_value()) << line;
    EXPECT_TRUE(identical(*fast, nlohmann::json::parse(line))) << line;
  }
  for (const char* line : {R"({"cone_edges": 8, "friction": 0.5, "id": -3, "big": 18446744073709551615})",
                           R"({"a": [-0.0, -0e0, 0, 1.5e-320, -9223372036854775808, "-0.", "x-0.5", true, null, {}]})",
                           R"({"a": 1, "a": 2, "b": [], "\u00e9": "\ud83d\ude00"})", R"({"id": "grasp-0", "b": "2-0"})"}) {
    const std::optional<nlohmann::json> fast = parseJsonLineFast(line);
    ASSERT_TRUE(fast.has_value()) << line;
    EXPECT_TRUE(identical(*fast, nlohmann::json::parse(line))) << line << "\n" << fast->dump();
  }
  EXPECT_TRUE(parseJsonLineFast(R"({"cone_edges": 8})")->at("cone_edges").is_number_unsigned());
  // A 20 MiB line reads, and the next one after it (its buffers are not kept).
  const std::string huge = R"({"id": "x-0", "huge": ")" + std::string(std::size_t{20} << 20, 'x') + "\"}";
  const std::optional<nlohmann::json> read = parseJsonLineFast(huge);
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->at("huge").get_ref<const std::string&>().size(), std::size_t{20} << 20);
  EXPECT_TRUE(identical(*parseJsonLineFast(R"({"a": [1, 2.5]})"), nlohmann::json::parse(R"({"a": [1, 2.5]})")));
  // Left to nlohmann-json: errors, and the integer "-0" (its signed 0).
  for (const char* line : {R"({"a": -0})", R"([1,-0])", R"([ -0 ])", "-0", "{\"a\":\t-0, \"b\": 1}", "\xef\xbb\xbf-0",
                           R"({"a": "x", "b":-0})", R"({"id": "x -0"})", R"({"a": 1,})", "{\"a\": \"\xff\"}",
                           R"({"a": 1e400})", R"({"a": 18446744073709551616})", "{\"a\": 1} {}", "{\"a\": \"\x01\"}"}) {
    EXPECT_FALSE(parseJsonLineFast(line).has_value()) << line;
  }
}

TEST(GraspFileParser, RepositoryFilesReadTheSameWithBothParsers) {
  const std::vector<std::string> lines = repositoryLines();
  ASSERT_GT(lines.size(), 250u);
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  EXPECT_GT(expectSameReading(text, "the repository's lines"), 120);  // the rest: records without contacts
}

TEST(GraspFileParser, WhereJsonParsersDisagreeBothReadTheSame) {
  const std::vector<std::string> cases = {
      // negative zeros: "-0" is the signed integer 0 for nlohmann-json, an int64 0 for simdjson
      R"({"contacts": [{"position": [-0, -0.0, 0], "normal": [-1, -0, 0]}, {"position": [-0e0, 0, -0E+3], "normal": [1, 0, 0]}]})",
      R"({"contacts": [{"position": [-0.0, 0, 0], "normal": [-1, -0e1, 0]}, {"position": [1, 0, 0], "normal": [1, 0, -0.0]}]})",
      graspWith(R"("friction": -0)"), graspWith(R"("friction": -0.0)"), graspWith(R"("cone_edges": -0)"),
      // integers and their limits, exponents, underflow and overflow
      graspWith(R"("cone_edges": 8)"), graspWith(R"("cone_edges": 8.0)"), graspWith(R"("cone_edges": 8e0)"),
      graspWith(R"("cone_edges": 9223372036854775807)"), graspWith(R"("cone_edges": 9223372036854775808)"),
      graspWith(R"("cone_edges": 18446744073709551615)"), graspWith(R"("cone_edges": 18446744073709551616)"),
      graspWith(R"("cone_edges": -9223372036854775808)"), graspWith(R"("cone_edges": -9223372036854775809)"),
      graspWith(R"("id": 12345678901234567890123)"), graspWith(R"("id": -7)"), graspWith(R"("id": 7.5)"),
      graspWith(R"("friction": 1e-400)"), graspWith(R"("friction": 4.9e-324)"), graspWith(R"("friction": 1e400)"),
      graspWith(R"("friction": 0.1000000000000000055511151231257827)"), graspWith(R"("friction": 2.2250738585072011e-308)"),
      graspWith(R"("friction": 0.30000000000000004)"), graspWith(R"("friction": 1E+0)"), graspWith(R"("friction": 01)"),
      graspWith(R"("friction": .5)"), graspWith(R"("friction": 5.)"), graspWith(R"("friction": +1)"), graspWith(R"("friction": 1e)"),
      graspWith(R"("friction": NaN)"), graspWith(R"("friction": Infinity)"), graspWith(R"("friction": -)"),
      // repeated keys (the last one stays), strings and their escapes
      graspWith(R"("friction": 0.3, "friction": 0.7)"), R"({"id": "a", "id": "b", "contacts": []})",
      graspWith(R"("id": "\u00e9\ud83d\ude00\n\t\"\\\/")"), graspWith(R"("id": "\ud800")"), graspWith(R"("id": "\udc00\ud800")"),
      graspWith(R"("id": "\u0000 nul")"), graspWith("\"id\": \"raw\x01control\""), graspWith(R"("id": "\x")"),
      graspWith("\"id\": \"\xc3\xa9 UTF-8\""), graspWith("\"id\": \"\xff\xfe bad UTF-8\""),
      graspWith("\"id\": \"\xed\xa0\x80 surrogate in UTF-8\""), graspWith("\"id\": \"\xc0\xaf overlong\""),
      graspWith("\"id\": \"\xf4\x90\x80\x80 past U+10FFFF\""),
      // unknown keys (warnings, in key order), values of every type, nesting, structure errors
      graspWith(R"("frction": 0.5, "zzz": [1, {"a": null}], "comment": true)"),
      graspWith(R"("extra": [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]])"),
      graspWith(R"("extra": )" + std::string(2000, '[') + std::string(2000, ']')),
      graspWith(R"("contact_model": "soft", "torsional_friction": 0.01)"),
      R"({"jaw": {"center": [0, 0, 0], "axis": [1, 0, 0], "width": 0.1, "approach": [0, 0, 1]}})",
      R"({"contacts": [{"position": [1, 0, 0]}, {"position": [-1, 0, 0], "normal": [1, 0, 0]}]})",
      "\xef\xbb\xbf" + graspWith(R"("friction": 0.5)"),  // a UTF-8 byte order mark
      graspWith(R"("friction": 0.5)") + " trailing", graspWith(R"("friction": 0.5)") + " {}",
      graspWith(R"("friction": 0.5)") + "\r", " \t" + graspWith(R"("friction": 0.5)") + " \t",
      "[1, 2]", "[]", "{}", "null", "3", "\"text\"", "true", "{", "}", "{\"a\":}", "{\"a\" 1}", "{'a': 1}",
      "{\"a\": 1,}", "[1,]", "{\"contacts\": [1, 2,]}",
  };
  int grasps = 0;
  for (const std::string& line : cases) grasps += expectSameReading(line + "\n", "line " + line.substr(0, 120));
  EXPECT_GT(grasps, 15);  // the cases are not all errors
}

TEST(GraspFileParser, MutatedLinesReadTheSameWithBothParsers) {
  const std::vector<std::string> lines = repositoryLines();
  ASSERT_FALSE(lines.empty());
  std::mt19937_64 random(20261225);
  const std::string alphabet = "{}[]:,\" \t-+.0123456789eE\\u/ntfrlsabd\x01\x7f\xc3\xa9\xff\xed\xa0\x80";
  int grasps = 0, errors = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    std::string line = lines[random() % lines.size()];
    const int edits = 1 + static_cast<int>(random() % 3);
    for (int e = 0; e < edits && !line.empty(); ++e) {
      const std::size_t at = random() % line.size();
      const char c = alphabet[random() % alphabet.size()];
      switch (random() % 4) {
        case 0: line[at] = c; break;                                                    // replace
        case 1: line.insert(line.begin() + static_cast<std::ptrdiff_t>(at), c); break;  // insert
        case 2: line.erase(at, 1 + random() % 8); break;                                // delete a few
        default: line.insert(at, line.substr(random() % line.size(), random() % 16));   // repeat a piece
      }
    }
    line.erase(std::remove(line.begin(), line.end(), '\n'), line.end());
    const int read = expectSameReading(line + "\n", "trial " + std::to_string(trial));
    grasps += read;
    errors += read == 0;
  }
  // Both kinds are exercised: mutations that still read as grasps, and ones that are errors.
  EXPECT_GT(grasps, 300);
  EXPECT_GT(errors, 1000);
}

// Lines read in parallel are read as alone: a file of 3,000 lines (the repository's, mutated ones
// that are errors or still grasps, blank lines, CRLF endings) reads the same on 1, 2 and every
// thread, line numbers, ids, errors and grasps; so does a file below the parallel threshold.
TEST(GraspFileParser, ParallelReadingGivesTheSameLinesInTheSameOrder) {
  const std::vector<std::string> lines = repositoryLines();
  ASSERT_FALSE(lines.empty());
  std::mt19937_64 random(1225);
  std::string text;
  for (int k = 0; k < 3000; ++k) {
    std::string line = lines[random() % lines.size()];
    if (k % 7 == 3) line.erase(random() % line.size(), 1 + random() % 5);  // most of these are errors
    if (k % 50 == 0) text += " \t\n";                                   // a blank line
    text += line + (k % 11 == 0 ? "\r\n" : "\n");
  }
  int grasps = 0;
  const std::vector<std::string> serial = testing::describeReading(text, JsonLineParser::kFast, &grasps, 1);
  ASSERT_GE(serial.size(), 2900u);  // (a few mutated lines are left blank)
  EXPECT_GT(grasps, 1000);  // (the corpus has many bad lines of its own)
  EXPECT_LT(grasps, 3000) << "some lines must be errors";
  for (int threads : {2, 0}) {
    EXPECT_EQ(testing::describeReading(text, JsonLineParser::kFast, nullptr, threads), serial) << threads << " threads";
  }
  EXPECT_EQ(testing::describeReading(text, JsonLineParser::kNlohmann, nullptr, 2), serial);
  const std::string small = text.substr(0, text.find('\n', 20000) + 1);  // fewer than 512 lines
  EXPECT_EQ(testing::describeReading(small, JsonLineParser::kFast, nullptr, 2),
            testing::describeReading(small, JsonLineParser::kFast, nullptr, 1));
  EXPECT_THROW(readGraspText(text, "file.jsonl", JsonLineParser::kFast, -1), InputError);
}

}  // namespace
}  // namespace graspq
