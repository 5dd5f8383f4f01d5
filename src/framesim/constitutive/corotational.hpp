#pragma once
/// Corotational linear elasticity: Hooke's law in the frame rotated by the polar decomposition of F.
#include <Eigen/Core>

#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/constitutive/law_evaluation.hpp"
#include "framesim/constitutive/rotation_variant_svd.hpp"
#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// ψ = μ |F − R|² + λ/2 tr(RᵀF − I)², with F = R S the polar decomposition from the rotation-variant SVD
/// F = U Σ Vᵀ, R = U Vᵀ (Irving et al. 2004), so R is a proper rotation even for det F < 0 and the law is defined
/// (and smooth, away from σa + σb = 0) for inverted F. In singular values: ψ = μ Σ(σi − 1)² + λ/2 (Σσi − 3)².
/// (McAdams et al. 2011, "Efficient elasticity for character skinning with contact and collisions";
/// Sifakis & Barbič 2012 course notes.)
struct Corotational {
  /// ψ(F), J/m³. @param F 3×3 deformation gradient (dimensionless) @param lame μ, λ in pascals
  static double energy_density(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// P = 2μ (F − R) + λ tr(S − I) R, pascals (the ∂R/∂F terms vanish in P because RᵀdR is skew).
  static Eigen::Matrix3d first_piola(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// The exact ∂vec(P)/∂vec(F) (9×9, row-major vec), pascals, including the rotation derivative:
  /// 2μ I + λ vec(R) vec(R)ᵀ + (λ tr(S − I) − 2μ) ∂vec(R)/∂vec(F) (rotation_derivative()). Indefinite under
  /// compression; `project_psd` clamps its negative eigenvalues, in closed form (only the three twist modes can be
  /// negative; Smith et al. 2019), equal to core::project_psd() up to round-off.
  static Matrix9d first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame,
                                         bool project_psd = false);

  /// ψ and P together, with one SVD.
  static StressEvaluation energy_and_stress(const Eigen::Matrix3d& F, const LameParameters& lame);
  /// The same, handing out the SVD of F (rotation_variant_svd) for a later first_piola_derivative at the same F.
  static StressEvaluation energy_and_stress(const Eigen::Matrix3d& F, const LameParameters& lame,
                                            RotationVariantSvd& svd);
  /// ∂vec(P)/∂vec(F) from the SVD of F (the same bits as first_piola_derivative(F, ...)).
  static Matrix9d first_piola_derivative(const RotationVariantSvd& svd, const LameParameters& lame,
                                         bool project_psd = false);

  /// ψ, P and ∂P/∂F together, with one SVD.
  static LawEvaluation evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd = false);
};

} // namespace framesim::constitutive
