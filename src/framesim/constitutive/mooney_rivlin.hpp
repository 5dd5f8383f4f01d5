#pragma once
/// Compressible two-term Mooney–Rivlin with isochoric invariants.
#include <Eigen/Core>

#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/constitutive/law_evaluation.hpp"
#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// ψ = C10 (Ī1 − 3) + C01 (Ī2 − 3) + κ/2 (J − 1)² with C = FᵀF, I1 = tr C, I2 = ½(I1² − tr C²), J = det F and
/// the isochoric invariants Ī1 = J^(−2/3) I1, Ī2 = J^(−4/3) I2 (the decoupled form of e.g. Bonet & Wood,
/// "Nonlinear continuum mechanics for FEA", §6.6, and Abaqus' Mooney–Rivlin).
///
/// Material constants from the Hooke μ, λ: the shear modulus μ = 2(C10 + C01) is split equally,
/// C10 = C01 = μ/4, and κ = λ + 2μ/3 is the bulk modulus, so the tangent at F = I is exactly Hooke's (tested).
/// (A different C10 : C01 ratio changes only the large-strain response; it is fixed here because the law takes
/// only μ and λ.)
///
/// Defined for J > 0 only (J^(−1/3) has no meaning for an inverted element). For J <= 0, energy_density returns
/// +∞ so a backtracking line search rejects the step, and P and ∂P/∂F are filled with quiet NaN so that any use
/// of them is loud; callers evaluate ψ first (or check det F > 0).
struct MooneyRivlin {
  /// C10, C01 (pascals) and κ (pascals) derived from μ, λ.
  struct Parameters {
    double c10 = 0.0;   ///< C10 = μ/4, pascals
    double c01 = 0.0;   ///< C01 = μ/4, pascals
    double kappa = 0.0; ///< κ = λ + 2μ/3, pascals
  };

  /// C10, C01, κ from the Hooke Lamé parameters (pascals).
  static Parameters reparameterise(const LameParameters& lame);

  /// ψ(F), J/m³; +∞ for det F <= 0. @param F 3×3 deformation gradient @param lame Hooke μ, λ in pascals
  static double energy_density(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// P = ∂ψ/∂F, pascals; NaN for det F <= 0.
  static Eigen::Matrix3d first_piola(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// ∂vec(P)/∂vec(F) (9×9, row-major vec), pascals, by the chain rule through (I1, I2, J); NaN for det F <= 0.
  static Matrix9d first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame,
                                         bool project_psd = false);

  /// ψ, P and ∂P/∂F together (ψ = +∞, P and ∂P/∂F NaN for det F <= 0).
  static LawEvaluation evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd = false);
};

} // namespace framesim::constitutive
