#pragma once
/// A law chosen at run time (from a scene string) with its parameters, and the free functions that dispatch on
/// LawKind to the per-law kernels (LinearElasticity, Corotational, StVenantKirchhoff, StableNeoHookean,
/// MooneyRivlin).
#include <Eigen/Core>

#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/constitutive/law_evaluation.hpp"
#include "framesim/constitutive/law_kind.hpp"
#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// ψ(F) of law `kind`, J/m³ (+∞ where the law is undefined: MOONEY_RIVLIN with det F <= 0).
/// @param F 3×3 deformation gradient (dimensionless) @param lame Hooke μ, λ in pascals (lame_parameters())
double energy_density(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame);

/// First Piola–Kirchhoff stress P = ∂ψ/∂F, 3×3, pascals.
Eigen::Matrix3d first_piola(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame);

/// ∂vec(P)/∂vec(F), 9×9 with row-major vec (tensor_layout.hpp), pascals; projected to PSD (project_psd()) when
/// `project_psd` is set.
Matrix9d first_piola_derivative(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame,
                                bool project_psd = false);

/// ψ and P at once, sharing the work between them (one SVD for COROTATIONAL).
StressEvaluation energy_and_stress(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame);

/// ψ, P and ∂P/∂F at once, sharing the work between them (one SVD for COROTATIONAL).
LawEvaluation evaluate(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd = false);

/// A constitutive law as a value: which energy and its Lamé parameters. What a material hands to the energy
/// terms and to the reference FEM.
struct ConstitutiveLaw {
  LawKind kind = LawKind::LINEAR;
  LameParameters lame; ///< Hooke μ, λ in pascals; laws that re-parameterise do so internally

  /// The law of `kind` for Young's modulus E (pascals) and Poisson ratio ν; throws InputError for bad E or ν.
  static ConstitutiveLaw from_youngs_modulus(LawKind kind, double youngs_modulus, double poisson_ratio) {
    return {kind, lame_parameters(youngs_modulus, poisson_ratio)};
  }

  double energy_density(const Eigen::Matrix3d& F) const { return constitutive::energy_density(kind, F, lame); }
  Eigen::Matrix3d first_piola(const Eigen::Matrix3d& F) const { return constitutive::first_piola(kind, F, lame); }
  Matrix9d first_piola_derivative(const Eigen::Matrix3d& F, bool project_psd = false) const {
    return constitutive::first_piola_derivative(kind, F, lame, project_psd);
  }
  StressEvaluation energy_and_stress(const Eigen::Matrix3d& F) const {
    return constitutive::energy_and_stress(kind, F, lame);
  }
  LawEvaluation evaluate(const Eigen::Matrix3d& F, bool project_psd = false) const {
    return constitutive::evaluate(kind, F, lame, project_psd);
  }
};

} // namespace framesim::constitutive
