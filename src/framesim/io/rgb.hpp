#pragma once
/// An 8-bit sRGB colour.
#include <cstdint>

namespace framesim::io {

/// One sRGB colour, 0..255 per channel.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

} // namespace framesim::io
