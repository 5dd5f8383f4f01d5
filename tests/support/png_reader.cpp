#include "support/png_reader.hpp"

#include <cstdint>
#include <cstring>
#include <system_error>

#include <fmt/format.h>
#include <png.h>

#include "framesim/core/error.hpp"

namespace framesim::testing {

io::RasterImage read_png(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(fmt::format("cannot read PNG '{}': {}", path.string(),
                                 std::filesystem::exists(path, ec) ? "not a regular file" : "file does not exist"));
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  const auto failed = [&](const char* stage) {
    const std::string message = png.message;
    png_image_free(&png);
    return InputError(fmt::format("cannot read PNG '{}' ({}): {}", path.string(), stage, message));
  };
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0)
    throw failed("header");
  if (static_cast<std::uint64_t>(png.width) * png.height > (std::uint64_t{1} << 28)) {
    png_image_free(&png);
    throw InputError(
        fmt::format("cannot read PNG '{}': {} x {} pixels is too large", path.string(), png.width, png.height));
  }
  const bool alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  png.format = alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  io::RasterImage image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.channels = alpha ? 4 : 3;
  image.pixels.resize(static_cast<std::size_t>(png.width) * png.height * static_cast<std::size_t>(image.channels));
  const auto stride = static_cast<png_int_32>(png.width * static_cast<png_uint_32>(image.channels));
  if (png_image_finish_read(&png, nullptr, image.pixels.data(), stride, nullptr) == 0)
    throw failed("data");
  return image;
}

} // namespace framesim::testing
