#pragma once
/// Stable Neo-Hookean (Smith, de Goes & Kim 2018, "Stable Neo-Hookean Flesh Simulation", ACM TOG 37(2)).
#include <Eigen/Core>

#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/constitutive/law_evaluation.hpp"
#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// The paper's full energy, Eq. 14, with its rest-stability log term:
///   ψ = μ'/2 (I_C − 3) + λ'/2 (J − α)² − μ'/2 log(I_C + 1) − ψ0,   I_C = tr(FᵀF), J = det F,
///   α = 1 + μ'/λ' − μ'/(4λ') = 1 + 3μ'/(4λ'),
/// and the paper's re-parameterised Lamé constants μ' = 4μ/3, λ' = λ + 5μ/6 computed from the Hooke μ, λ the
/// caller passes, so that the tangent at F = I is exactly Hooke's with the ORIGINAL μ, λ (tested). The constant
/// ψ0 = λ'/2 (1 − α)² − μ'/2 log 4 makes ψ(I) = 0; the paper drops it. Note α = 1 + μ'/λ' (no log term) would need
/// λ' = λ + μ, μ' = μ instead; mixing the two forms breaks the small-strain limit. Defined and smooth for every F,
/// including inverted ones (J <= 0), where the (J − α)² term pushes back.
struct StableNeoHookean {
  /// The constants the energy actually uses.
  struct Parameters {
    double mu = 0.0;     ///< μ' = 4μ/3, pascals
    double lambda = 0.0; ///< λ' = λ + 5μ/6, pascals
    double alpha = 1.0;  ///< α = 1 + 3μ'/(4λ'), dimensionless rest volume ratio of the volumetric term
  };

  /// μ', λ', α from the Hooke Lamé parameters (pascals).
  static Parameters reparameterise(const LameParameters& lame);

  /// ψ(F), J/m³. @param F 3×3 deformation gradient (dimensionless) @param lame Hooke μ, λ in pascals
  static double energy_density(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// P = μ'(1 − 1/(I_C + 1)) F + λ'(J − α) ∂J/∂F, pascals.
  static Eigen::Matrix3d first_piola(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// ∂vec(P)/∂vec(F) (9×9, row-major vec), pascals: μ'(1 − 1/(I_C + 1)) I + 2μ'/(I_C + 1)² vec(F) vec(F)ᵀ
  ///   + λ' vec(∂J/∂F) vec(∂J/∂F)ᵀ + λ'(J − α) ∂²J/∂F².
  static Matrix9d first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame,
                                         bool project_psd = false);

  /// ψ, P and ∂P/∂F together.
  static LawEvaluation evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd = false);
};

} // namespace framesim::constitutive
