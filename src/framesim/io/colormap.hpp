#pragma once
/// Colour maps for pictures of fields: a perceptual map for continuous values, a palette for labels.
#include <cstdint>

#include "framesim/io/rgb.hpp"

namespace framesim::io {

/// The viridis colour map (matplotlib's perceptually uniform map, dark purple → yellow): linear interpolation
/// in sRGB between 9 equally spaced samples of it. Its lightness increases monotonically, so it reads correctly
/// in grey scale and for colour-blind viewers.
/// @param t  position in [0, 1]; values outside are clamped, NaN gives magenta (255, 0, 255) to stand out.
[[nodiscard]] Rgb viridis(double t);

/// A distinct colour for material label `label`: labels 0..9 take the Tableau-10 palette, larger labels a
/// deterministic hash of the label (a hue with moderate saturation and brightness); negative labels (outside)
/// are mid grey (128, 128, 128). The same label always gets the same colour.
[[nodiscard]] Rgb categorical(std::int64_t label);

/// Maps `value` to [0, 1] over the range [lo, hi]: linearly, or linearly in log10 when `log_scale` (then
/// values <= 0 map to 0; precondition: lo > 0). Values outside the range are clamped; a degenerate range
/// (hi <= lo) maps everything to 0.5; NaN stays NaN.
[[nodiscard]] double normalise(double value, double lo, double hi, bool log_scale = false);

} // namespace framesim::io
