/// @file
/// @brief The grasp matrix G of a grasp and its singular values: metrics msv (Dex-Net's
/// min_singular) and isotropy (Dex-Net's grasp_isotropy), docs/design.md section 1, "Grasp matrix".
#pragma once

#include "graspq/types.h"

namespace graspq {

/// The extreme singular values of G, the 6 x N matrix whose columns are the N GWS points (rows of
/// `gws`, torques already divided by the torque scale).
struct GraspMatrixSingularValues {
  double largest = 0.0;   ///< sigma_1(G)
  double smallest = 0.0;  ///< sigma_6(G); 0 when N < 6
};

/// By a Householder QR of G^T (N x 6) and the SVD of its 6 x 6 factor R (same singular values),
/// to about 1e-15 relative to sigma_1.
GraspMatrixSingularValues graspMatrixSingularValues(const Eigen::Ref<const WrenchPoints>& gws);

}  // namespace graspq
