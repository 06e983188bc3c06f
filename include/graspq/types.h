/// @file
/// @brief Eigen types shared by every graspq module, and the error graspq throws on bad input.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace graspq {

/// A wrench [force; torque] in R^6.
using Wrench = Eigen::Matrix<double, 6, 1>;
/// A set of wrenches, one per row, row-major so that rows are contiguous (qhull, SIMD).
using WrenchPoints = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
/// A set of 3-D points (or vectors), one per row.
using Points3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// Triangles as rows of three vertex indices.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Thrown when an input (file, parameter, grasp) is invalid. The message names what was wrong.
/// Numerical outcomes (not force closure, rank < 6) are never exceptions: they are statuses.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace graspq
