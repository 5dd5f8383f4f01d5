#pragma once
/// Per (point, frame) kernel: the constant coefficients that make x, F and ∇F linear in the frame matrix.
#include <Eigen/Core>

#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::kinematics {

/// The coefficients of one frame i at one point p, with u = p − c_i and φ = [w, w m(u)] ((1+M)-vector):
///
///     x(p)      = Σ_i D_i φ_i          phi = φ,                                   (1+M)×1, [1, m]
///     F(p)      = Σ_i D_i G_i          G   = ∂φ/∂p,                               (1+M)×3, [1/m, 1]
///     ∂F/∂p_k   = Σ_i D_i H_i,k        H   = [∂G/∂p_0 | ∂G/∂p_1 | ∂G/∂p_2],       (1+M)×9, [1/m², 1/m]
///
/// where D_i = [t_i | Q_i] is the frame's 3×(1+M) matrix (FrameType). With m = u (affine) these expand to
/// docs/derivations/kinematics.md: F = Σ (t + A u) ∇wᵀ + w A and ∂F/∂p_k = Σ (t + A u) ∂_k∇wᵀ + A e_k ∇wᵀ + ∂_k w A.
/// Storing these instead of the dense 3×12 / 9×12 / 27×12 blocks is 11 times smaller; the blocks are
/// Kronecker expansions of them (jacobian_blocks.hpp).
template <int M>
struct LocalCoefficients {
  Eigen::Matrix<double, 1 + M, 1> phi;
  Eigen::Matrix<double, 1 + M, 3> G;
  Eigen::Matrix<double, 1 + M, 9> H;
};

/// The coefficients of `influence` (w, ∇w, ∇²w of one frame at p) for the offset u = p − c_i, metres.
/// Row 0 of G is ∇wᵀ; rows 1.. are m ∇wᵀ + w ∂m/∂u. Block k of H (columns 3k..3k+2) is ∂G/∂p_k:
/// row 0 ∂_k∇wᵀ; rows 1.. ∂_k m ∇wᵀ + m ∂_k∇wᵀ + ∂_k w ∂m/∂u + w ∂_k(∂m/∂u). ∇²w must be symmetric.
template <class Basis>
LocalCoefficients<Basis::MONOMIALS> local_coefficients(const shape_functions::Influence& influence,
                                                       const Eigen::Vector3d& u) {
  constexpr int M = Basis::MONOMIALS;
  const double w = influence.weight;
  const Eigen::RowVector3d dw = influence.gradient.transpose();
  const typename Basis::Vector m = Basis::monomials(u);
  const typename Basis::Jacobian dm = Basis::jacobian(u);

  LocalCoefficients<M> c;
  c.phi[0] = w;
  c.phi.template tail<M>() = w * m;
  c.G.row(0) = dw;
  c.G.template bottomRows<M>() = m * dw + w * dm;
  for (int k = 0; k < 3; ++k) {
    const Eigen::RowVector3d ddw = influence.hessian.row(k); // ∂_k ∇wᵀ
    auto Hk = c.H.template middleCols<3>(3 * k);
    Hk.row(0) = ddw;
    Hk.template bottomRows<M>() = dm.col(k) * dw + m * ddw + dw[k] * dm + w * Basis::jacobian_derivative(k);
  }
  return c;
}

} // namespace framesim::kinematics
