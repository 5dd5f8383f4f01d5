#pragma once
/// A tiny hand-made 5×7 pixel font for labels on pictures (colour-bar limits, titles).
#include <array>
#include <cstdint>
#include <string_view>

#include "framesim/io/raster_image.hpp"

namespace framesim::io {

/// Rows of the 5×7 glyph of `c`, top to bottom; bit 4 of each row is the leftmost pixel. Covers digits,
/// A–Z, a–z, space and . , + - _ = : / % ( ) [ ] ^ *; any other character draws as '?'.
[[nodiscard]] std::array<std::uint8_t, 7> glyph(char c);

/// Width in pixels of `text` drawn by draw_text() at `scale` (6·scale per character: 5 + 1 spacing, minus the
/// trailing space). Height is 7·scale.
[[nodiscard]] int text_width(std::string_view text, int scale = 1);

/// Draws `text` with its top-left corner at pixel (x, y), each font pixel a scale × scale block, clipped to
/// the image.
void draw_text(RasterImage& image, int x, int y, std::string_view text, Rgb colour, int scale = 1);

} // namespace framesim::io
