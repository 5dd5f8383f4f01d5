#include <string>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/png_writer.hpp"
#include "support/paths.hpp"
#include "support/png_reader.hpp"

namespace framesim::io {
namespace {

using framesim::testing::fresh_temp_dir;
using framesim::testing::read_png;

TEST(PngWriter, RgbRoundTripKeepsSizeAndPixels) {
  auto image = RasterImage::filled(37, 21, {10, 20, 30});
  image.set(0, 0, {255, 0, 0});
  image.set(36, 0, {0, 255, 0});
  image.set(0, 20, {0, 0, 255});
  image.set(36, 20, {255, 255, 255});
  const auto path = fresh_temp_dir() / "rgb.png";
  write_png(image, path);
  const auto back = read_png(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.channels, 3);
  EXPECT_EQ(back.at(0, 0), (Rgb{255, 0, 0}));
  EXPECT_EQ(back.at(36, 0), (Rgb{0, 255, 0}));
  EXPECT_EQ(back.at(0, 20), (Rgb{0, 0, 255}));
  EXPECT_EQ(back.at(36, 20), (Rgb{255, 255, 255}));
  EXPECT_EQ(back.at(5, 5), (Rgb{10, 20, 30}));
  EXPECT_EQ(back.pixels, image.pixels);
}

TEST(PngWriter, RgbaKeepsAlpha) {
  RasterImage image;
  image.width = 2;
  image.height = 1;
  image.channels = 4;
  image.pixels = {1, 2, 3, 0, 250, 251, 252, 128};
  const auto path = fresh_temp_dir() / "rgba.png";
  write_png(image, path);
  const auto back = read_png(path);
  EXPECT_EQ(back.channels, 4);
  EXPECT_EQ(back.pixels, image.pixels);
}

TEST(PngWriter, UnwritablePathThrowsInputErrorNamingIt) {
  const auto path = fresh_temp_dir() / "no_dir" / "x.png";
  try {
    write_png(RasterImage::filled(2, 2, {}), path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(PngReader, GarbageAndMissingFilesThrowInputError) {
  const auto dir = fresh_temp_dir();
  framesim::testing::write_file(dir / "garbage.png", "not a png at all");
  framesim::testing::write_file(dir / "empty.png", "");
  for (const auto& name : {"garbage.png", "empty.png", "missing.png"}) {
    try {
      (void)read_png(dir / name);
      ADD_FAILURE() << "no InputError for " << name;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find((dir / name).string()), std::string::npos) << e.what();
    }
  }
}

} // namespace
} // namespace framesim::io
