#pragma once
/// Dense per (point, frame) Jacobian blocks ∂x/∂q_i, ∂vec(F)/∂q_i, ∂vec(∇F)/∂q_i from LocalCoefficients
/// (R = 1 + M rows of coefficients; the blocks have 3R = dof_count(type) columns).
///
/// With q_i = [t (3), vec(Q) (3M), row-major], row r of D_i = [t_i | Q_i] sits at DOFs {r} ∪ {3 + M r + j}.
/// Any output Y = D_i C (C a (1+M)×K coefficient matrix) therefore has ∂Y(r, col)/∂q_i[r] = C(0, col) and
/// ∂Y(r, col)/∂q_i[3 + M r + j] = C(1 + j, col), zero elsewhere: the blocks are I₃ ⊗ Cᵀ up to the DOF order.
/// Affine: ∂x/∂q_i = [w I₃ | I₃ ⊗ (w u)ᵀ] (docs/derivations/kinematics.md).
#include <Eigen/Core>

namespace framesim::kinematics {

namespace detail {
/// Scatters column `col` of C into row `row` of `block` for output row r of D.
template <int R, int K, class Block>
void scatter_row(const Eigen::Matrix<double, R, K>& C, int col, int r, int row, Block& block) {
  constexpr int M = R - 1;
  block(row, r) = C(0, col);
  for (int j = 0; j < M; ++j)
    block(row, 3 + M * r + j) = C(1 + j, col);
}
} // namespace detail

/// ∂x/∂q_i, 3 × (3 + 3M) (affine 3×12, quadratic 3×30), dimensionless and metres (Q columns).
/// `phi`: LocalCoefficients::phi, (1+M)-vector.
template <int R>
Eigen::Matrix<double, 3, 3 * R> point_jacobian_block(const Eigen::Matrix<double, R, 1>& phi) {
  Eigen::Matrix<double, 3, 3 * R> J = Eigen::Matrix<double, 3, 3 * R>::Zero();
  for (int r = 0; r < 3; ++r)
    detail::scatter_row(phi, 0, r, r, J);
  return J;
}

/// ∂vec(F)/∂q_i, 9 × (3 + 3M); row 3r + c is F(r, c) (row-major vec, core/tensor_layout.hpp).
/// `G`: LocalCoefficients::G, (1+M)×3.
template <int R>
Eigen::Matrix<double, 9, 3 * R> deformation_gradient_jacobian_block(const Eigen::Matrix<double, R, 3>& G) {
  Eigen::Matrix<double, 9, 3 * R> J = Eigen::Matrix<double, 9, 3 * R>::Zero();
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col)
      detail::scatter_row(G, col, r, 3 * r + col, J);
  return J;
}

/// ∂vec(∇F)/∂q_i, 27 × (3 + 3M); row 9k + 3r + c is ∂F(r, c)/∂p_k (∂F/∂p_0, ∂F/∂p_1, ∂F/∂p_2 stacked, each
/// row-major). `H`: LocalCoefficients::H, (1+M)×9.
template <int R>
Eigen::Matrix<double, 27, 3 * R> deformation_gradient_derivative_jacobian_block(const Eigen::Matrix<double, R, 9>& H) {
  Eigen::Matrix<double, 27, 3 * R> J = Eigen::Matrix<double, 27, 3 * R>::Zero();
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col)
        detail::scatter_row(H, 3 * k + col, r, 9 * k + 3 * r + col, J);
  return J;
}

} // namespace framesim::kinematics
