#pragma once
/// An 8-bit RGB or RGBA picture in memory (what the PNG writer writes and the slice renderer draws).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "framesim/io/rgb.hpp"

namespace framesim::io {

/// width × height pixels, `channels` bytes each (3: RGB, 4: RGBA), rows stored top to bottom, left to right.
struct RasterImage {
  int width = 0;
  int height = 0;
  int channels = 3;
  std::vector<std::uint8_t> pixels; ///< height * width * channels bytes

  /// A width × height RGB image filled with `colour`.
  static RasterImage filled(int width, int height, Rgb colour) {
    RasterImage image;
    image.width = width;
    image.height = height;
    image.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
    for (std::size_t i = 0; i < image.pixels.size(); i += 3) {
      image.pixels[i] = colour.r;
      image.pixels[i + 1] = colour.g;
      image.pixels[i + 2] = colour.b;
    }
    return image;
  }
  /// True when pixel (x, y) (x right, y down from the top-left) lies in the image.
  [[nodiscard]] bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  /// Byte offset of pixel (x, y); precondition: contains(x, y).
  [[nodiscard]] std::size_t offset(int x, int y) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
           static_cast<std::size_t>(channels);
  }
  /// Colour of pixel (x, y); precondition: contains(x, y).
  [[nodiscard]] Rgb at(int x, int y) const {
    const std::size_t o = offset(x, y);
    return {pixels[o], pixels[o + 1], pixels[o + 2]};
  }
  /// Sets pixel (x, y) to `colour` (opaque); does nothing outside the image (drawing clips).
  void set(int x, int y, Rgb colour) {
    if (!contains(x, y))
      return;
    const std::size_t o = offset(x, y);
    pixels[o] = colour.r;
    pixels[o + 1] = colour.g;
    pixels[o + 2] = colour.b;
    if (channels == 4)
      pixels[o + 3] = 255;
  }
  /// Fills the rectangle [x0, x0 + w) × [y0, y0 + h), clipped to the image.
  void fill_rect(int x0, int y0, int w, int h, Rgb colour) {
    for (int y = y0; y < y0 + h; ++y)
      for (int x = x0; x < x0 + w; ++x)
        set(x, y, colour);
  }
};

} // namespace framesim::io
