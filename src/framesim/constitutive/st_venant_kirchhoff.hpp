#pragma once
/// St Venant–Kirchhoff: Hooke's law on the Green–Lagrange strain.
#include <Eigen/Core>

#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/constitutive/law_evaluation.hpp"
#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// ψ = μ E:E + λ/2 tr(E)² with the Green strain E = ½(FᵀF − I); second Piola stress S = 2μ E + λ tr(E) I and
/// P = F S (e.g. Bonet & Wood, "Nonlinear continuum mechanics for finite element analysis", §6.4). Defined for
/// every F, but it does not resist inversion: ψ(F) = ψ(−F), and it softens (P → 0) under strong compression.
struct StVenantKirchhoff {
  /// ψ(F), J/m³. @param F 3×3 deformation gradient (dimensionless) @param lame μ, λ in pascals
  static double energy_density(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// P = F (2μ E + λ tr(E) I), pascals.
  static Eigen::Matrix3d first_piola(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// ∂P_ij/∂F_kl = δik S_lj + μ F_il F_kj + μ (FFᵀ)_ik δjl + λ F_ij F_kl (9×9, row-major vec), pascals.
  static Matrix9d first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame,
                                         bool project_psd = false);

  /// ψ, P and ∂P/∂F together.
  static LawEvaluation evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd = false);
};

} // namespace framesim::constitutive
