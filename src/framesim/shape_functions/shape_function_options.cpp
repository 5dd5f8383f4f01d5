#include "framesim/shape_functions/shape_function_options.hpp"

#include "framesim/core/parse_name.hpp"

namespace framesim::shape_functions {

std::string_view to_string(ShapeFunctionKind kind) {
  switch (kind) {
  case ShapeFunctionKind::VORONOI:
    return "voronoi";
  case ShapeFunctionKind::SHEPARD:
    return "shepard";
  case ShapeFunctionKind::HAT:
    return "hat";
  case ShapeFunctionKind::HARMONIC:
    return "harmonic";
  }
  return "unknown";
}

bool parse_shape_function_kind(std::string_view name, ShapeFunctionKind& out) {
  static constexpr ShapeFunctionKind ALL_SHAPE_FUNCTION_KIND[] = {
      ShapeFunctionKind::VORONOI, ShapeFunctionKind::SHEPARD, ShapeFunctionKind::HAT, ShapeFunctionKind::HARMONIC};
  return parse_name<ShapeFunctionKind>(name, ALL_SHAPE_FUNCTION_KIND, out);
}

} // namespace framesim::shape_functions
