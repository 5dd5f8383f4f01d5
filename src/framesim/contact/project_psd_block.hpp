#pragma once
/// The nearest positive semi-definite matrix of a small symmetric block (a contact pair's Hessian).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace framesim::contact {

/// (K + Kᵀ)/2 with its negative eigenvalues clamped to 0 (N × N, fixed size: 3 for a point, 12 for a
/// point–triangle pair); returned unchanged when already PSD.
template <int N>
[[nodiscard]] Eigen::Matrix<double, N, N> project_psd_block(const Eigen::Matrix<double, N, N>& K) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix S = 0.5 * (K + K.transpose());
  Eigen::SelfAdjointEigenSolver<Matrix> eigen;
  if constexpr (N == 3)
    eigen.computeDirect(S);
  else
    eigen.compute(S);
  const Eigen::Matrix<double, N, 1> lambda = eigen.eigenvalues();
  if (lambda.minCoeff() >= 0.0)
    return S;
  return eigen.eigenvectors() * lambda.cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
}

} // namespace framesim::contact
