#include "framesim/io/png_writer.hpp"

#include <cstring>
#include <vector>

#include <fmt/format.h>
#include <png.h>

#include "framesim/core/error.hpp"
#include "framesim/io/atomic_file.hpp"

namespace framesim::io {

void write_png(const RasterImage& image, const std::filesystem::path& path) {
  FRAMESIM_CHECK(image.width > 0 && image.height > 0, "image is {} x {}", image.width, image.height);
  FRAMESIM_CHECK(image.channels == 3 || image.channels == 4, "image has {} channels", image.channels);
  FRAMESIM_CHECK(image.pixels.size() == static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                            static_cast<std::size_t>(image.channels),
                 "image of {} x {} x {} has {} bytes", image.width, image.height, image.channels, image.pixels.size());
  // libpng's simplified API reports errors in png.message instead of longjmp-ing through our frames.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = image.channels == 4 ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  const auto stride = static_cast<png_int_32>(image.width * image.channels);
  // Encoded in memory (the first call sizes it), then written under a temporary name and renamed (AtomicFile).
  png_alloc_size_t size = 0;
  std::vector<unsigned char> bytes;
  bool ok = png_image_write_to_memory(&png, nullptr, &size, 0, image.pixels.data(), stride, nullptr) != 0;
  if (ok) {
    bytes.resize(size);
    ok = png_image_write_to_memory(&png, bytes.data(), &size, 0, image.pixels.data(), stride, nullptr) != 0;
  }
  if (!ok) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError(fmt::format("cannot write PNG '{}': {}", path.string(), message));
  }
  AtomicFile file(path);
  file.stream().write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
  file.commit();
}

} // namespace framesim::io
