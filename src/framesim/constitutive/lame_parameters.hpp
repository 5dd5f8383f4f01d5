#pragma once
/// Lamé parameters of an isotropic material, the only material input the constitutive laws take.
#include <cmath>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::constitutive {

/// First and second Lamé parameters (Hooke's law σ = 2μ ε + λ tr(ε) I).
struct LameParameters {
  double mu = 0.0;     ///< shear modulus μ, pascals, > 0
  double lambda = 0.0; ///< first Lamé parameter λ, pascals, >= 0 for 0 <= ν < 0.5
};

/// Lamé parameters of Young's modulus E and Poisson ratio ν: μ = E / (2(1 + ν)), λ = E ν / ((1 + ν)(1 − 2ν)).
///
/// @param youngs_modulus  E, pascals; must be finite and > 0
/// @param poisson_ratio   ν, dimensionless; must satisfy 0 <= ν < 0.5 (auxetic ν < 0 is not supported; ν = 0.5 is
///                        incompressible and has λ = ∞)
/// @throws InputError naming the bad value and the allowed range
inline LameParameters lame_parameters(double youngs_modulus, double poisson_ratio) {
  if (!std::isfinite(youngs_modulus) || youngs_modulus <= 0.0)
    throw InputError(
        fmt::format("Young's modulus E = {} Pa is not allowed: it must be finite and > 0", youngs_modulus));
  // Written so that NaN fails too.
  if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5))
    throw InputError(fmt::format("Poisson ratio nu = {} is not allowed: it must satisfy 0 <= nu < 0.5", poisson_ratio));
  const double E = youngs_modulus;
  const double nu = poisson_ratio;
  return {E / (2.0 * (1.0 + nu)), E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))};
}

} // namespace framesim::constitutive
