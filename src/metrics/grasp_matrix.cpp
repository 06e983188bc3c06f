#include "graspq/metrics/grasp_matrix.h"

#include <Eigen/QR>
#include <Eigen/SVD>

namespace graspq {

GraspMatrixSingularValues graspMatrixSingularValues(const Eigen::Ref<const WrenchPoints>& gws) {
  GraspMatrixSingularValues out;
  if (gws.rows() == 0) return out;
  Eigen::Matrix<double, 6, 6> r = Eigen::Matrix<double, 6, 6>::Zero();
  if (gws.rows() >= 6) {
    const Eigen::MatrixXd columns = gws;  // G^T, N x 6
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(columns);
    r = qr.matrixQR().topRows(6).triangularView<Eigen::Upper>();
  } else {
    r.topRows(gws.rows()) = gws;  // fewer than 6 columns of G: sigma_6 = 0
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(r);
  out.largest = svd.singularValues()(0);
  out.smallest = gws.rows() >= 6 ? svd.singularValues()(5) : 0.0;
  return out;
}

}  // namespace graspq
