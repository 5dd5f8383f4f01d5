#include "framesim/constitutive/lame_parameters.hpp"

#include <cmath>

#include "framesim/core/error.hpp"

namespace framesim::constitutive {

LameParameters lame_parameters(double youngs_modulus, double poisson_ratio) {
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
