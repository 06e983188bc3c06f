// What the library's sources share (not installed): the dimension of the wrench space, infinity,
// and how numbers and vectors are written in messages. One definition each, so that the sources
// also compile as one unity translation unit (GRASPQ_UNITY_BUILD).
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <limits>
#include <string>

namespace graspq::detail {

/// The dimension of the wrench space R^6 (force, then torque).
inline constexpr int kDim = 6;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// %.6g
inline std::string formatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

/// "(x, y, z)" with 6 significant digits.
inline std::string vectorText(const Eigen::Vector3d& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g)", v.x(), v.y(), v.z());
  return buffer;
}

}  // namespace graspq::detail
