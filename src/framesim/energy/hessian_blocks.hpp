#pragma once
/// The frame-pair Hessian blocks of one integration point, J_aᵀ C J_b, formed from the Kronecker structure of the
/// deformation-gradient Jacobians instead of dense 9 × 3R products (the Performance issue).
///
/// For frame type with R = 1 + M coefficients per output (kinematics/jacobian_blocks.hpp), ∂F(r, c)/∂q_a is
/// G_a(0, c) at DOF r and G_a(1 + j, c) at DOF 3 + M r + j: the Jacobian block is I₃ ⊗ G_aᵀ up to the DOF order.
/// So the (r, s) part of the block, over the R DOFs of row r of frame a and the R DOFs of row s of frame b, is
///
///     H_ab(r, s) = G_a C_rs G_bᵀ     (R×3 · 3×3 · 3×R),  C_rs = C(3r .. 3r+2, 3s .. 3s+2),
///
/// 9·(9R + 3R²) multiply-adds per pair instead of 3R·81 + 9R² (affine: 756 instead of 2,268), and only the
/// upper blocks are formed: the tangent is symmetrised, so H_ba = H_abᵀ.
#include <cstdint>

#include <Eigen/Core>

#include "framesim/core/tensor_layout.hpp"

namespace framesim::energy {

/// Doubles of workspace add_kronecker_hessian_blocks<M> needs for k slots.
template <int M>
constexpr std::size_t kronecker_workspace_size(int k) {
  return static_cast<std::size_t>(k) * 3 * 3 * 3 * (1 + M);
}

/// blocks[pair[b·k + a]] += J_aᵀ C J_b for the slot pairs whose frames satisfy frames[a] <= frames[b] (the upper
/// block triangle; BlockPattern::mirror_upper fills the rest once all points are in). J_a = ∂vec(F)/∂q_{frame a}
/// is given by its coefficients G[a] ((1+M)×3 column-major, kinematics::LinearMap::gradient_coefficients); each
/// block is (3R)² column-major doubles at blocks + pair·(3R)². C is symmetrised first, (C + Cᵀ)/2, so the lower
/// blocks are the transposes. `workspace`: kronecker_workspace_size<M>(k) doubles (no allocation here).
template <int M>
void add_kronecker_hessian_blocks(const Matrix9d& C_in, const double* const* G, const std::int32_t* frames, int k,
                                  const std::int64_t* pair, double* blocks, double* workspace) {
  constexpr int R = 1 + M;
  constexpr int N = 3 * R;
  constexpr std::size_t N2 = static_cast<std::size_t>(N) * N;
  using Coefficients = Eigen::Matrix<double, R, 3>;
  using Rows = Eigen::Matrix<double, 3, 3 * R>; // [C_r0 G_bᵀ | C_r1 G_bᵀ | C_r2 G_bᵀ]
  const Matrix9d C = 0.5 * (C_in + C_in.transpose());
  // W(b, r) = [C_r0 G_bᵀ | C_r1 G_bᵀ | C_r2 G_bᵀ]: 3 × 3R, shared by every a.
  const auto W = [&](int b, int r) {
    return Eigen::Map<Rows>(workspace + (static_cast<std::size_t>(b) * 3 + static_cast<std::size_t>(r)) * 9 * R);
  };
  for (int b = 0; b < k; ++b) {
    const Eigen::Map<const Coefficients> Gb(G[b]);
    for (int r = 0; r < 3; ++r) {
      auto Wbr = W(b, r);
      for (int s = 0; s < 3; ++s)
        Wbr.template middleCols<R>(R * s).noalias() = C.template block<3, 3>(3 * r, 3 * s) * Gb.transpose();
    }
  }
  Eigen::Matrix<double, R, 3 * R> H;
  for (int i = 0; i < k; ++i)
    for (int j = i; j < k; ++j) {
      // The unordered slot pair {i, j}, ordered so that frames[a] <= frames[b].
      const int a = frames[i] <= frames[j] ? i : j;
      const int b = a == i ? j : i;
      const Eigen::Map<const Coefficients> Ga(G[a]);
      double* ab = blocks + static_cast<std::size_t>(pair[b * k + a]) * N2; // rows: a's DOFs, columns: b's
      for (int r = 0; r < 3; ++r) {
        H.noalias() = Ga * W(b, r); // H(m, R s + n) = H_ab(r, s)(m, n)
        // Row r of frame a: DOF r (m = 0), then the M contiguous DOFs 3 + M r ...; the same for columns s of b.
        for (int s = 0; s < 3; ++s) {
          double* column = ab + static_cast<std::size_t>(N) * s; // column DOF s (n = 0)
          column[r] += H(0, R * s);
          for (int m = 1; m < R; ++m)
            column[3 + M * r + m - 1] += H(m, R * s);
          for (int n = 1; n < R; ++n) {
            double* col = ab + static_cast<std::size_t>(N) * static_cast<std::size_t>(3 + M * s + n - 1);
            col[r] += H(0, R * s + n);
            for (int m = 1; m < R; ++m)
              col[3 + M * r + m - 1] += H(m, R * s + n);
          }
        }
      }
    }
}

} // namespace framesim::energy
