#include "framesim/quadrature/gradient_mode.hpp"

#include "framesim/core/parse_name.hpp"

namespace framesim::quadrature {

std::string_view to_string(GradientMode mode) {
  switch (mode) {
  case GradientMode::FITTED:
    return "fitted";
  case GradientMode::SMOOTHED:
    return "smoothed";
  }
  return "unknown";
}

bool parse_gradient_mode(std::string_view name, GradientMode& out) {
  static constexpr GradientMode ALL_GRADIENT_MODE[] = {GradientMode::FITTED, GradientMode::SMOOTHED};
  return parse_name<GradientMode>(name, ALL_GRADIENT_MODE, out);
}

} // namespace framesim::quadrature
