#pragma once
/// PNG input (libpng): reads back the images the library writes (io::write_png, the viewer's screenshots).
#include <filesystem>

#include "framesim/io/raster_image.hpp"

namespace framesim::testing {

/// Reads a PNG file of any colour type and bit depth as 8-bit RGB, or RGBA when the file has transparency.
/// @throws InputError naming `path` and libpng's message when the file is missing, unreadable or not a PNG.
[[nodiscard]] io::RasterImage read_png(const std::filesystem::path& path);

} // namespace framesim::testing
