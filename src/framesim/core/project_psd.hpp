#pragma once
/// The nearest positive semi-definite matrix of a small symmetric matrix: a law's 9×9 tangent ∂P/∂F, a contact
/// point's 3×3 or a point–triangle pair's 12×12 Hessian block (projected so that Newton sees a descent direction;
/// Teran et al. 2005 clamp per sample the same way).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace framesim::core {

/// The nearest (Frobenius) PSD matrix to the symmetric part S = (A + Aᵀ)/2 of the N × N matrix `A`: S with its
/// negative eigenvalues clamped to 0. When S is already PSD (no eigenvalue below −64 eps·max|eigenvalue|, i.e.
/// negative only by round-off, such as the rotation null space of a Hooke tangent) S is returned, so a symmetric
/// PSD `A` comes back bit for bit. N = 3 uses Eigen's closed-form eigensolver.
///
/// @param A  N × N, symmetric up to round-off; any unit (pascals for ∂P/∂F, J/m² for a contact block)
/// @return   N × N, symmetric, PSD, the unit of A
template <int N>
[[nodiscard]] Eigen::Matrix<double, N, N> project_psd(const Eigen::Matrix<double, N, N>& A) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix S = 0.5 * (A + A.transpose());
  Eigen::SelfAdjointEigenSolver<Matrix> eigen;
  if constexpr (N == 3)
    eigen.computeDirect(S);
  else
    eigen.compute(S);
  const Eigen::Matrix<double, N, 1>& values = eigen.eigenvalues();
  // Eigenvalues carry an error of a few eps·‖S‖: a slightly negative one is an exact zero.
  const double round_off = 64.0 * Eigen::NumTraits<double>::epsilon() * values.cwiseAbs().maxCoeff();
  if (values.minCoeff() >= -round_off)
    return S;
  return eigen.eigenvectors() * values.cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
}

} // namespace framesim::core
