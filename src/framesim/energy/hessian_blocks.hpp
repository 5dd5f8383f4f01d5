#pragma once
/// The frame-pair Hessian blocks of one integration point, J_aᵀ C J_b, formed from the Kronecker structure of the
/// deformation-gradient Jacobians instead of dense 9 × 3R products (docs/design/009-fixed-pattern-assembly.md).
///
/// For frame type with R = 1 + M coefficients per output (kinematics/jacobian_blocks.hpp), ∂F(r, c)/∂q_a is
/// G_a(0, c) at DOF r and G_a(1 + j, c) at DOF 3 + M r + j: the Jacobian block is I₃ ⊗ G_aᵀ up to the DOF order.
/// In the *row-interleaved* order of a frame's DOFs, i = R r + m (the R DOFs that move row r of F, m = 0 the
/// translation), the block is a plain Kronecker product,
///
///     H_ab = (I₃ ⊗ G_a) C (I₃ ⊗ G_bᵀ),  its (r, s) part G_a C_rs G_bᵀ (R×3 · 3×3 · 3×R),
///
/// formed as W_b = C (I₃ ⊗ G_bᵀ) (9 × 3R, once per frame b) and then the R × 3R row strips G_a W_b(3r .. 3r+2, :):
/// 9·(9R + 3R²) multiply-adds per pair instead of 3R·81 + 9R² (affine: 756 instead of 2,268), written as
/// contiguous R-vectors (one SIMD register per column for affine frames). Only the upper blocks are formed: the
/// tangent is symmetrised, so H_ba = H_abᵀ.
#include <cstdint>

#include <Eigen/Core>

#include "framesim/core/tensor_layout.hpp"

namespace framesim::energy {

/// Doubles of workspace add_kronecker_hessian_blocks<M> needs for k slots.
template <int M>
constexpr std::size_t kronecker_workspace_size(int k) {
  return static_cast<std::size_t>(k) * 3 * 3 * 3 * (1 + M);
}

/// The frame DOF (kinematics order: translation, then the M coefficients of each row) at row-interleaved index
/// i = (1 + M) r + m of a frame with M monomials.
constexpr int frame_dof_of_interleaved(int monomials, int i) {
  const int r = i / (1 + monomials);
  const int m = i - (1 + monomials) * r;
  return m == 0 ? r : 3 + monomials * r + m - 1;
}

/// blocks[pair[b·k + a]] += J_aᵀ C J_b for the slot pairs whose frames satisfy frames[a] <= frames[b] (the upper
/// block triangle; BlockPattern::mirror_upper fills the rest once all points are in). J_a = ∂vec(F)/∂q_{frame a}
/// is given by its coefficients G[a] ((1+M)×3 column-major, kinematics::LinearMap::gradient_coefficients); each
/// block is (3R)² column-major doubles at blocks + pair·(3R)², rows and columns in the row-interleaved order
/// (frame_dof_of_interleaved). C is symmetrised first, (C + Cᵀ)/2, so the lower blocks are the transposes.
/// `workspace`: kronecker_workspace_size<M>(k) doubles (no allocation here).
template <int M>
void add_kronecker_hessian_blocks(const Matrix9d& C_in, const double* const* G, const std::int32_t* frames, int k,
                                  const std::int64_t* pair, double* blocks, double* workspace) {
  constexpr int R = 1 + M;
  constexpr int N = 3 * R;
  constexpr std::size_t N2 = static_cast<std::size_t>(N) * N;
  using Coefficients = Eigen::Matrix<double, R, 3>;
  using Strips = Eigen::Matrix<double, 9, N>; // W_b = C (I₃ ⊗ G_bᵀ)
  using Block = Eigen::Matrix<double, N, N>;
  const Matrix9d C = 0.5 * (C_in + C_in.transpose());
  const auto W = [&](int b) { return Eigen::Map<Strips>(workspace + static_cast<std::size_t>(b) * 9 * N); };
  for (int b = 0; b < k; ++b) {
    const Eigen::Map<const Coefficients> Gb(G[b]);
    auto Wb = W(b);
    for (int s = 0; s < 3; ++s)
      Wb.template middleCols<R>(R * s).noalias() = C.template middleCols<3>(3 * s) * Gb.transpose();
  }
  for (int i = 0; i < k; ++i)
    for (int j = i; j < k; ++j) {
      // The unordered slot pair {i, j}, ordered so that frames[a] <= frames[b].
      const int a = frames[i] <= frames[j] ? i : j;
      const int b = a == i ? j : i;
      const Eigen::Map<const Coefficients> Ga(G[a]);
      const auto Wb = W(b);
      Eigen::Map<Block> ab(blocks + static_cast<std::size_t>(pair[b * k + a]) * N2); // rows: a's DOFs, columns: b's
      for (int r = 0; r < 3; ++r)
        ab.template middleRows<R>(R * r).noalias() += Ga * Wb.template middleRows<3>(3 * r);
    }
}

} // namespace framesim::energy
