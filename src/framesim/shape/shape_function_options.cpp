#include "framesim/shape/shape_function_options.hpp"

namespace framesim::shape {

std::string_view to_string(ShapeFunctionKind kind) {
  switch (kind) {
  case ShapeFunctionKind::VORONOI:
    return "voronoi";
  case ShapeFunctionKind::SHEPARD:
    return "shepard";
  case ShapeFunctionKind::HAT:
    return "hat";
  }
  return "unknown";
}

bool parse_shape_function_kind(std::string_view name, ShapeFunctionKind& out) {
  for (ShapeFunctionKind k : {ShapeFunctionKind::VORONOI, ShapeFunctionKind::SHEPARD, ShapeFunctionKind::HAT})
    if (name == to_string(k)) {
      out = k;
      return true;
    }
  return false;
}

} // namespace framesim::shape
