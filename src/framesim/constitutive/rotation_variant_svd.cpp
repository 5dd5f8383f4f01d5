#include "framesim/constitutive/rotation_variant_svd.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace framesim::constitutive {

RotationVariantSvd rotation_variant_svd(const Eigen::Matrix3d& F) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  RotationVariantSvd out{svd.matrixU(), svd.singularValues(), svd.matrixV()};
  // Jacobi SVD sorts σ descending, so column 2 is the smallest: flipping it moves F the least.
  if (out.U.determinant() < 0.0) {
    out.U.col(2) *= -1.0;
    out.sigma[2] *= -1.0;
  }
  if (out.V.determinant() < 0.0) {
    out.V.col(2) *= -1.0;
    out.sigma[2] *= -1.0;
  }
  return out;
}

} // namespace framesim::constitutive
