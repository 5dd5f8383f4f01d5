#pragma once
/// A named homogeneous material.
#include <string>

namespace framesim::material {

/// The largest Young's modulus and density a material may have: 10⁸ times the stiffest solid (diamond, 1.2·10¹²
/// Pa) and 10⁵ times the densest (osmium, 2.26·10⁴ kg/m³). Larger values are typos, and near 10¹⁵⁴ their products
/// in the stiffness, the relaxed stiffness's Gram matrices and the energies overflow (a scene with E = 1e308 stopped
/// with an internal error there). Stiff stand-ins for rigid parts stay far below (10⁶ times the tissue).
inline constexpr double MAX_YOUNGS_MODULUS = 1e20; // Pa
inline constexpr double MAX_DENSITY = 1e10;        // kg/m³

/// E in (0, MAX_YOUNGS_MODULUS] (false for NaN and ±inf).
[[nodiscard]] constexpr bool valid_youngs_modulus(double E) {
  return E > 0.0 && E <= MAX_YOUNGS_MODULUS;
}
/// ρ in (0, MAX_DENSITY].
[[nodiscard]] constexpr bool valid_density(double rho) {
  return rho > 0.0 && rho <= MAX_DENSITY;
}

struct Material {
  std::string name;
  double youngs_modulus = 0.0; ///< E, pascals, > 0
  double poisson_ratio = 0.0;  ///< ν, 0 <= ν < 0.5
  double density = 0.0;        ///< ρ, kg/m³, > 0
};

} // namespace framesim::material
