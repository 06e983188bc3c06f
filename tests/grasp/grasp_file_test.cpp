#include "graspq/grasp/grasp_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/files.h"

namespace graspq {
namespace {

using testing::writeTempFile;

TEST(GraspFile, ReadsGraspsOverridesAndIds) {
  const auto path = writeTempFile("graspq-grasps-ok.jsonl",
                              R"({"id": "g0", "contacts": [{"position": [1, 0, 0], "normal": [1, 0, 0]}], "friction": 0.3, "cone_edges": 6})"
                              "\n\n"
                              R"({"contacts": [{"position": [0, 1, 0], "normal": [0, 2, 0]}]})"
                              "\n"
                              R"({"id": 17, "contacts": [{"position": [0, 1, 0], "normal": [0, 1, 0]}]})"
                              "\n");
  const std::vector<GraspLine> lines = readGraspFile(path);
  ASSERT_EQ(lines.size(), 3u);
  ASSERT_TRUE(lines[0].grasp);
  EXPECT_EQ(lines[0].id, "g0");
  EXPECT_EQ(*lines[0].grasp->friction, 0.3);
  EXPECT_EQ(*lines[0].grasp->cone_edges, 6);
  EXPECT_EQ(lines[1].line, 3u);  // blank line skipped, numbering kept
  EXPECT_EQ(lines[1].id, "line 3");
  EXPECT_FALSE(lines[1].grasp->friction);
  EXPECT_EQ(lines[2].id, "17");
  // Round trip through the JSON form.
  const GraspSpec back = parseGrasp(graspToJson(*lines[0].grasp), "x", "y");
  EXPECT_EQ(back.id, "g0");
  EXPECT_EQ(back.contacts[0].position, lines[0].grasp->contacts[0].position);
}

TEST(GraspFile, MalformedLinesAreErrorsWithFileAndLineAndTheRestIsRead) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{not json", "not valid JSON"},
      {R"({"id": "a"})", "missing \"contacts\" array"},
      {R"({"id": "a", "contacts": []})", "at least 1 contact"},
      {R"({"id": "a", "contacts": [{"position": [0, 0], "normal": [1, 0, 0]}]})", "\"position\" must be an array of 3 numbers"},
      {R"({"id": "a", "contacts": [{"normal": [1, 0, 0]}]})", "missing \"position\""},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": null}]})", "\"normal\" must be an array of 3 numbers"},
      {R"({"id": "a", "contacts": [{"position": [0, "y", 0]}]})", "\"position\" must be an array of 3 numbers"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [0, 0, 0]}]})", "contact normal has zero length"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, "x"], "normal": [1, 0, 0]}]})", "must be an array of 3 numbers"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 1e999], "normal": [1, 0, 0]}]})", "not valid JSON"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}], "friction": 0})", "\"friction\" must be in (0, 1e6], got 0"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}], "friction": -1})", "\"friction\" must be in (0, 1e6], got -1"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}], "friction": 1e155})", "\"friction\" must be in (0, 1e6]"},
      {R"({"id": "a", "contacts": [{"position": [1e20, 0, 0], "normal": [1, 0, 0]}]})", "grasp a: contact 0: \"position\" has a coordinate 1e+20 beyond +-1e9"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, -1000000001]}]})", "\"position\" has a coordinate -1000000001 beyond +-1e9"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1e300, 0, 0]}]})", "contact 0: \"normal\" has a coordinate"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}], "cone_edges": 4097})", "\"cone_edges\" must be in [3, 4096], got 4097"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}], "cone_edges": 18446744073709551615})", "\"cone_edges\" must be in [3, 4096], got 18446744073709551615"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}], "cone_edges": -9223372036854775808})", "\"cone_edges\" must be in [3, 4096]"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}], "cone_edges": 2})", "\"cone_edges\" must be in [3, 4096]"},
      {R"({"id": "a", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}], "cone_edges": 4.5})", "\"cone_edges\" must be an integer"},
      {R"([1, 2, 3])", "a grasp must be a JSON object"},
  };
  std::string content;
  for (const auto& [line, expected] : cases) content += line + "\n";
  content += R"({"id": "good", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}]})";
  const auto path = writeTempFile("graspq-grasps-bad.jsonl", content);
  const std::vector<GraspLine> lines = readGraspFile(path);
  ASSERT_EQ(lines.size(), cases.size() + 1);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].first);
    EXPECT_FALSE(lines[i].grasp);
    EXPECT_NE(lines[i].error.find(path.string() + ":" + std::to_string(i + 1) + ":"), std::string::npos) << lines[i].error;
    EXPECT_NE(lines[i].error.find(cases[i].second), std::string::npos) << lines[i].error;
  }
  EXPECT_TRUE(lines.back().grasp);
  EXPECT_THROW(readGraspFile("/nonexistent/graspq.jsonl"), InputError);
}

// An invalid UTF-8 byte (in a string or outside one) is that line's error, and the error and the
// ids of every line can be written as JSON records; the lines after it are still read.
TEST(GraspFile, InvalidUtf8IsThatLinesErrorAndRecordsStayValidJson) {
  const std::string good = R"({"id": "caf\u00e9", "contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]}]})";
  const auto path = writeTempFile("graspq-grasps-utf8.jsonl", "{\"id\": \"\xff\xfe\", \"contacts\": []}\n"
                                                          "{\"id\": \"a\", \xc3\x28 \"contacts\": []}\n"
                                                          "\xed\xa0\x80\n" + good + "\n");
  const std::vector<GraspLine> lines = readGraspFile(path);
  ASSERT_EQ(lines.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_FALSE(lines[i].grasp);
    std::string expected(1, ':');  // (not ":" + string: GCC 12 warns -Wrestrict on it)
    expected += std::to_string(i + 1);
    expected += ": not valid JSON";
    EXPECT_NE(lines[i].error.find(expected), std::string::npos) << lines[i].error;
    const nlohmann::json record = {{"id", lines[i].id}, {"status", "error"}, {"message", lines[i].error}};
    EXPECT_NO_THROW((void)record.dump());
  }
  ASSERT_TRUE(lines[3].grasp);
  EXPECT_EQ(lines[3].id, "caf\u00e9");
  EXPECT_NO_THROW((void)graspToJson(*lines[3].grasp).dump());
}

TEST(GraspFile, ContactWithoutNormalIsReadForSnapping) {
  const GraspSpec grasp = parseGrasp(nlohmann::json::parse(R"({"id": "g", "contacts": [
      {"position": [1, 0, 0], "normal": [1, 0, 0]}, {"position": [0, 0.5, 0]}, {"position": [0, 0, 2]}]})"),
                                     "x", "y");
  ASSERT_EQ(grasp.contacts.size(), 3u);
  EXPECT_EQ(grasp.contacts_without_normal, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(grasp.contacts[1].position, Eigen::Vector3d(0, 0.5, 0));
  // Not snapped yet: a zero normal, which evaluation refuses.
  EXPECT_EQ(grasp.contacts[1].normal, Eigen::Vector3d::Zero());
  EXPECT_THROW(validateContact(grasp.contacts[1], "contact 1"), InputError);
  // Written back without the normals it did not have.
  const nlohmann::json back = graspToJson(grasp);
  EXPECT_TRUE(back["contacts"][0].contains("normal"));
  EXPECT_FALSE(back["contacts"][1].contains("normal"));
  EXPECT_FALSE(back["contacts"][2].contains("normal"));
  EXPECT_EQ(parseGrasp(back, "x", "y").contacts_without_normal, grasp.contacts_without_normal);
}

}  // namespace
}  // namespace graspq

namespace graspq {
namespace {

TEST(GraspFile, JsonArraysAndPrettyPrintedGraspsReadLikeJsonLines) {
  const std::string a = R"({"id": "a", "contacts": [{"position": [1, 0, 0], "normal": [1, 0, 0]}], "friction": 0.3})";
  const std::string b = R"({"id": "b", "contacts": [{"position": [0, 1, 0], "normal": [0, 1, 0]}]})";
  const std::vector<GraspLine> jsonl = readGraspText(a + "\n" + b + "\n", "g.jsonl");
  const std::vector<GraspLine> array = readGraspText("[\n  " + a + ",\n  " + b + "\n]\n", "g.json");
  const std::vector<GraspLine> pretty =
      readGraspText(nlohmann::json::parse(a).dump(2) + "\n", "one.json");  // one grasp over many lines
  ASSERT_EQ(jsonl.size(), 2u);
  ASSERT_EQ(array.size(), 2u);
  ASSERT_EQ(pretty.size(), 1u);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(array[i].grasp) << array[i].error;
    EXPECT_EQ(array[i].id, jsonl[i].id);
    EXPECT_EQ(array[i].line, i + 1) << "the element's number";
    EXPECT_EQ(graspToJson(*array[i].grasp), graspToJson(*jsonl[i].grasp));
  }
  ASSERT_TRUE(pretty[0].grasp) << pretty[0].error;
  EXPECT_EQ(graspToJson(*pretty[0].grasp), graspToJson(*jsonl[0].grasp));
  // A bad element is that element's error; the others are read.
  const std::vector<GraspLine> mixed = readGraspText("[" + a + ", {\"id\": \"c\"}, " + b + "]", "m.json");
  ASSERT_EQ(mixed.size(), 3u);
  EXPECT_TRUE(mixed[0].grasp && mixed[2].grasp);
  EXPECT_FALSE(mixed[1].grasp);
  EXPECT_EQ(mixed[1].error, "m.json: grasp 1: grasp c: missing \"contacts\" array (or a \"jaw\")");
  // A broken array is one clear message, not an error a line.
  try {
    readGraspText("[\n" + a + ",\n" + b + "\n", "broken.json");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("broken.json: starts as a JSON array of grasps but is not valid JSON", 0), 0u)
        << e.what();
  }
  // A JSON Lines file whose first line is broken still reads its good lines.
  const std::vector<GraspLine> first_bad = readGraspText("{\"id\": \n" + b + "\n", "f.jsonl");
  ASSERT_EQ(first_bad.size(), 2u);
  EXPECT_FALSE(first_bad[0].grasp);
  EXPECT_TRUE(first_bad[1].grasp);
  EXPECT_TRUE(readGraspText(" \n\n", "empty").empty());
}

}  // namespace
}  // namespace graspq
