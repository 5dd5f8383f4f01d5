#pragma once
/// PNG output (libpng).
#include <filesystem>

#include "framesim/io/raster_image.hpp"

namespace framesim::io {

/// Writes `image` (3 channels: RGB, 4: RGBA; 8 bits each) as a PNG file.
/// Precondition: width, height > 0 and pixels.size() == width * height * channels.
/// @throws InputError naming `path` and libpng's message when the file cannot be written.
void write_png(const RasterImage& image, const std::filesystem::path& path);

} // namespace framesim::io
