#include "framesim/constitutive/project_psd.hpp"

#include <Eigen/Eigenvalues>

namespace framesim::constitutive {

Matrix9d project_psd(const Matrix9d& dPdF) {
  const Matrix9d symmetric = 0.5 * (dPdF + dPdF.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix9d> eigen(symmetric);
  const Vector9d& values = eigen.eigenvalues();
  // Eigenvalues carry an error of a few eps·‖H‖, so a slightly negative one is an exact zero (the rotation null
  // space of a Hooke tangent, say): such a matrix is PSD and is returned as it is.
  const double round_off = 64.0 * Eigen::NumTraits<double>::epsilon() * values.cwiseAbs().maxCoeff();
  if (values.minCoeff() >= -round_off)
    return dPdF;
  const Vector9d clamped = values.cwiseMax(0.0);
  return eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
}

} // namespace framesim::constitutive
