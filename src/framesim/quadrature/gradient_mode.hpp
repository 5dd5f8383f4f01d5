#pragma once
/// Where the samples' weight gradients ∇w come from (docs/derivations/quadrature.md "Smoothed gradients").
#include <string_view>

#include "framesim/core/parse_name.hpp"

namespace framesim::quadrature {

enum class GradientMode {
  /// The least-squares fits: the voxel's fitted ∇w (VOXEL), the region fit's slope (REGION / ELASTON).
  FITTED,
  /// Stabilised conforming nodal integration (Chen et al. 2001): ∇̃w_i = (1/V_s) Σ_faces w_i(f) n_f A_f over the
  /// sample's boundary faces, so Σ_s V_s ∇̃w_i = ∮ w_i n dA exactly (the integration constraint: linear patch test).
  SMOOTHED,
};

/// "fitted" / "smoothed", the names used in scene files.
inline std::string_view to_string(GradientMode mode) {
  switch (mode) {
  case GradientMode::FITTED:
    return "fitted";
  case GradientMode::SMOOTHED:
    return "smoothed";
  }
  return "unknown";
}
/// The mode named `name`; returns false (leaving `out` unchanged) for an unknown name.
inline bool parse_gradient_mode(std::string_view name, GradientMode& out) {
  static constexpr GradientMode ALL_GRADIENT_MODE[] = {GradientMode::FITTED, GradientMode::SMOOTHED};
  return parse_name<GradientMode>(name, ALL_GRADIENT_MODE, out);
}

} // namespace framesim::quadrature
