#pragma once
/// Polar decomposition F = R S with R a proper rotation, robust to inverted F.
#include <array>

#include <Eigen/Core>

#include "framesim/constitutive/rotation_variant_svd.hpp"
#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// F = R S: R = U Vᵀ a rotation (det R = +1 even when det F < 0) and S = V diag(σ) Vᵀ symmetric, from the
/// rotation-variant SVD (Irving et al. 2004). For det F < 0, S has one negative eigenvalue.
struct PolarDecomposition {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity(); ///< rotation, det R = +1
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity(); ///< symmetric stretch RᵀF, same unit as F
};

/// The polar decomposition of `svd`'s matrix.
PolarDecomposition polar_decomposition(const RotationVariantSvd& svd);

/// The polar decomposition of `F` (3×3, finite).
PolarDecomposition polar_decomposition(const Eigen::Matrix3d& F);

/// ∂vec(R)/∂vec(F) (9×9, row-major vec, unit 1/[F]) of the rotation of the polar decomposition, from the
/// rotation-variant SVD: Σ over the pairs (a, b) of 2/(σa + σb) vec(T_ab) vec(T_ab)ᵀ with the twist
/// T_ab = U (e_a e_bᵀ − e_b e_aᵀ) Vᵀ / √2 (McAdams et al. 2011; the twist eigenvectors of Kim & Eberle 2020, "Dynamic
/// Deformables" course notes). It is symmetric and PSD for σa + σb > 0.
///
/// Precondition-free but singular where σa + σb = 0 (R is discontinuous there, e.g. F with two zero singular
/// values, or an inverted F with σ1 = −σ2): the denominator is then clamped away from 0 at 1e-12 · max(|σ|, 1).
Matrix9d rotation_derivative(const RotationVariantSvd& svd);

/// The eigensystem of ∂R/∂F behind rotation_derivative(): ∂R/∂F = Σ_k eigenvalue[k] twist[k] twist[k]ᵀ over the
/// orthonormal twist modes vec((u_a v_bᵀ − u_b v_aᵀ)/√2), (a, b) = (0, 1), (1, 2), (0, 2), with eigenvalue
/// 2/(σ_a + σ_b) (the same clamped denominator); every direction orthogonal to them is in the null space.
struct RotationDerivativeModes {
  std::array<Vector9d, 3> twist;
  Eigen::Vector3d eigenvalue;
};
RotationDerivativeModes rotation_derivative_modes(const RotationVariantSvd& svd);

} // namespace framesim::constitutive
