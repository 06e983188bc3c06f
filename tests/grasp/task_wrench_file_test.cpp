#include "graspq/grasp/task_wrench_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "support/files.h"

namespace graspq {
namespace {

using testing::writeTempFile;

std::string errorOf(const std::filesystem::path& path) {
  try {
    readTaskWrenchFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TaskWrenchFile, ReadsWrenchesWithCommentsCommasAndTabs) {
  const auto path = writeTempFile("graspq-tws-ok.tws", "# fx fy fz tx ty tz\n1 0 0 0 0 0\n\n0, -1, 0, 0, 0, 0 # comment\n"
                                                   "0\t0\t+1\t0\t0\t-0.5e-3\r\n");
  const WrenchPoints points = readTaskWrenchFile(path);
  ASSERT_EQ(points.rows(), 3);
  EXPECT_EQ(points(1, 1), -1.0);
  EXPECT_EQ(points(2, 2), 1.0);
  EXPECT_EQ(points(2, 5), -0.5e-3);
}

TEST(TaskWrenchFile, ErrorsNameFileLineWrenchAndValue) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1 0 0 0 0 0\n1 2 3\n", "bad.tws:2: a wrench needs 6 numbers (fx fy fz tx ty tz), found 3"},
      {"1 0 0 0 0 x\n", "bad.tws:1: wrench 1, value 6: 'x' is not a finite number"},
      {"1 0 0 0 0 0\n1 0 0 0 nan 0\n", "bad.tws:2: wrench 2, value 5: 'nan' is not a finite number"},
      {"1 0 0 0 0 1e999\n", "'1e999' is not a finite number"},
      {"1e20 0 0 0 0 0\n", "bad.tws:1: wrench 1, value 1: '1e20' is beyond +-1e9"},
      {"1 0 0 0 0 \xff\n", "value 6: '\\xff' is not a finite number"},
      {"# nothing\n\n", "task wrench file holds no wrench"},
  };
  for (const auto& [content, expected] : cases) {
    const std::string message = errorOf(writeTempFile("bad.tws", content));
    EXPECT_NE(message.find(expected), std::string::npos) << "got: " << message << "\nexpected: " << expected;
  }
  EXPECT_NE(errorOf("/nonexistent/graspq.tws").find("cannot open"), std::string::npos);
  EXPECT_NE(errorOf(std::filesystem::temp_directory_path()).find("is a directory"), std::string::npos);
}

}  // namespace
}  // namespace graspq
