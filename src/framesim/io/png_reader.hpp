#pragma once
/// PNG input (libpng), for tests and image-based inputs.
#include <filesystem>

#include "framesim/io/raster_image.hpp"

namespace framesim::io {

/// Reads a PNG file of any colour type and bit depth as 8-bit RGB, or RGBA when the file has transparency.
/// @throws InputError naming `path` and libpng's message when the file is missing, unreadable or not a PNG.
[[nodiscard]] RasterImage read_png(const std::filesystem::path& path);

} // namespace framesim::io
