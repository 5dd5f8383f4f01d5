#pragma once
/// A scene shape paired with the material it assigns and optional per-voxel overrides.
#include <optional>
#include <string>

#include "framesim/material/field.hpp"
#include "framesim/material/shape.hpp"

namespace framesim::material {

/// A shape of the scene: the voxels whose centre it contains take material `material` (an index into the
/// scene's materials list), unless a later shape also contains them. Each present override replaces that
/// material property with a field evaluated at the voxel centre; the voxel keeps the material's label.
struct MaterialShape {
  Shape shape;
  int material = 0;                          ///< index into the materials list
  std::optional<ScalarField> youngs_modulus; ///< E override, pascals
  std::optional<ScalarField> poisson_ratio;  ///< ν override, dimensionless
  std::optional<ScalarField> density;        ///< ρ override, kg/m³
  std::string name;                          ///< the scene's "name" of the shape, or empty
  std::string where;                         ///< location for error messages, e.g. "scene.json: /shapes/2"
};

} // namespace framesim::material
