#include "graspq/grasp/task_wrench_file.h"

#include "graspq/input_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <vector>

namespace graspq {
namespace {

constexpr double kMaxComponent = 1e9;  // |fx| ... |tz| (docs/inputs.md)

std::string quote(std::string_view text) { return quoteForMessage(text); }

}  // namespace

WrenchPoints readTaskWrenchFile(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in = openInputFile(path, "task wrench file");
  std::vector<Wrench> wrenches;
  std::string text;
  for (std::size_t number = 1; std::getline(in, text); ++number) {
    if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    for (char& c : text) {
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    }
    std::vector<double> values;
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && text[i] == ' ') ++i;
      if (i == text.size()) break;
      const std::size_t start = i;
      while (i < text.size() && text[i] != ' ') ++i;
      double value = 0.0;
      const char* first = text.data() + start + (text[start] == '+' ? 1 : 0);
      const auto [end, error] = std::from_chars(first, text.data() + i, value);
      if (error != std::errc() || end != text.data() + i || !std::isfinite(value)) {
        throw InputError(file + ":" + std::to_string(number) + ": wrench " + std::to_string(wrenches.size() + 1) +
                         ", value " + std::to_string(values.size() + 1) + ": " + quote(text.substr(start, i - start)) +
                         " is not a finite number");
      }
      if (std::abs(value) > kMaxComponent) {
        throw InputError(file + ":" + std::to_string(number) + ": wrench " + std::to_string(wrenches.size() + 1) +
                         ", value " + std::to_string(values.size() + 1) + ": " + quote(text.substr(start, i - start)) +
                         " is beyond +-1e9");
      }
      values.push_back(value);
    }
    if (values.empty()) continue;
    if (values.size() != 6) {
      throw InputError(file + ":" + std::to_string(number) + ": a wrench needs 6 numbers (fx fy fz tx ty tz), found " +
                       std::to_string(values.size()));
    }
    wrenches.push_back(Eigen::Map<const Wrench>(values.data()));
  }
  if (wrenches.empty()) throw InputError(file + ": task wrench file holds no wrench");
  WrenchPoints points(static_cast<Eigen::Index>(wrenches.size()), 6);
  for (std::size_t i = 0; i < wrenches.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = wrenches[i].transpose();
  return points;
}

}  // namespace graspq
