#pragma once
/// ψ, P and ∂P/∂F of one sample, computed together so shared work (an SVD, invariants) is done once.
#include <Eigen/Core>

#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// The value and first derivative of an energy density at one deformation gradient F.
struct StressEvaluation {
  double psi = 0.0;                            ///< ψ(F), J/m³
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero(); ///< ∂ψ/∂F, pascals
};

/// The value and both derivatives of an energy density at one deformation gradient F.
struct LawEvaluation {
  double psi = 0.0;                            ///< ψ(F), energy per unit rest volume, J/m³ = Pa
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero(); ///< first Piola–Kirchhoff stress ∂ψ/∂F, pascals
  Matrix9d dPdF = Matrix9d::Zero();            ///< ∂vec(P)/∂vec(F), row-major vec (tensor_layout.hpp), pascals
};

} // namespace framesim::constitutive
