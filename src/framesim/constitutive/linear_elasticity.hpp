#pragma once
/// Small-strain linear elasticity (Hooke's law) written on the deformation gradient.
#include <Eigen/Core>

#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/constitutive/law_evaluation.hpp"
#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// ψ = μ ε:ε + λ/2 tr(ε)² with the infinitesimal strain ε = ½(F + Fᵀ) − I (Hooke's law, e.g. Sifakis & Barbič
/// 2012, "FEM simulation of 3D deformable solids"). Defined for every F, including inverted ones, but not
/// invariant under rotation: ψ(RF) − ψ(F) is of second order in the rotation angle, so large rotations produce
/// spurious stress. Its tangent is constant and is the small-strain limit every other law reproduces.
struct LinearElasticity {
  /// ψ(F), J/m³. @param F 3×3 deformation gradient (dimensionless) @param lame μ, λ in pascals
  static double energy_density(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// P = 2μ ε + λ tr(ε) I, pascals (symmetric).
  static Eigen::Matrix3d first_piola(const Eigen::Matrix3d& F, const LameParameters& lame);

  /// ∂vec(P)/∂vec(F) (9×9, row-major vec), pascals: μ(δik δjl + δil δjk) + λ δij δkl, independent of F. It is PSD
  /// already, so `project_psd` changes nothing.
  static Matrix9d first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame,
                                         bool project_psd = false);

  /// ψ, P and ∂P/∂F together.
  static LawEvaluation evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd = false);

  /// The constant Hooke tangent μ(δik δjl + δil δjk) + λ δij δkl (9×9, row-major vec), pascals.
  static Matrix9d hooke_tangent(const LameParameters& lame);
};

} // namespace framesim::constitutive
