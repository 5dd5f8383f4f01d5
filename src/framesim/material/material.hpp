#pragma once
/// A named homogeneous material.
#include <string>

namespace framesim::material {

struct Material {
  std::string name;
  double youngs_modulus = 0.0; ///< E, pascals, > 0
  double poisson_ratio = 0.0;  ///< ν, 0 <= ν < 0.5
  double density = 0.0;        ///< ρ, kg/m³, > 0
};

} // namespace framesim::material
