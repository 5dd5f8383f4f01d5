#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "framesim/io/bitmap_font.hpp"
#include "framesim/io/colormap.hpp"

namespace framesim::io {
namespace {

/// Linear light of an 8-bit sRGB channel (the sRGB transfer function inverted).
double linear(std::uint8_t c) {
  const double s = c / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

/// Relative luminance of an sRGB colour (Rec. 709 weights on linearised channels), 0 for black, 1 for white.
double luminance(Rgb colour) {
  return 0.2126 * linear(colour.r) + 0.7152 * linear(colour.g) + 0.0722 * linear(colour.b);
}

TEST(Colormap, ViridisEndpointsAndClamping) {
  EXPECT_EQ(viridis(0.0), (Rgb{68, 1, 84}));    // #440154
  EXPECT_EQ(viridis(1.0), (Rgb{253, 231, 37})); // #fde725
  EXPECT_EQ(viridis(0.5), (Rgb{38, 130, 142})); // #26828e
  EXPECT_EQ(viridis(-3.0), viridis(0.0));
  EXPECT_EQ(viridis(7.0), viridis(1.0));
  EXPECT_EQ(viridis(std::nan("")), (Rgb{255, 0, 255}));
}

TEST(Colormap, ViridisLuminanceIsMonotone) {
  // Strictly increasing at 1/32 steps; at 1/1024 steps 8-bit rounding of the channels may make neighbours equal
  // or dip by less than one step of green (0.7152 · 1/255 of linear light, about 1e-3 at these levels).
  double previous = -1.0;
  for (int i = 0; i <= 32; ++i) {
    const double y = luminance(viridis(i / 32.0));
    EXPECT_GT(y, previous) << "at t = " << i / 32.0;
    previous = y;
  }
  previous = -1.0;
  for (int i = 0; i <= 1024; ++i) {
    const double y = luminance(viridis(i / 1024.0));
    EXPECT_GT(y, previous - 1e-3) << "at t = " << i / 1024.0;
    previous = std::max(previous, y);
  }
}

TEST(Colormap, CategoricalIsDeterministicAndDistinct) {
  std::set<std::tuple<int, int, int>> seen;
  for (std::int64_t label = 0; label < 10; ++label) {
    const Rgb c = categorical(label);
    seen.insert({c.r, c.g, c.b});
  }
  EXPECT_EQ(seen.size(), 10u);
  for (std::int64_t label = 10; label < 200; ++label) {
    EXPECT_EQ(categorical(label), categorical(label));
    EXPECT_NE(categorical(label), categorical(label + 1));
  }
  EXPECT_EQ(categorical(-1), (Rgb{128, 128, 128}));
}

TEST(Colormap, NormaliseLinearAndLog) {
  EXPECT_DOUBLE_EQ(normalise(5.0, 0.0, 10.0), 0.5);
  EXPECT_DOUBLE_EQ(normalise(-5.0, 0.0, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(normalise(50.0, 0.0, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(normalise(1e4, 1e3, 1e9, true), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(normalise(0.0, 1e3, 1e9, true), 0.0);
  EXPECT_DOUBLE_EQ(normalise(3.0, 3.0, 3.0), 0.5);
  EXPECT_TRUE(std::isnan(normalise(std::nan(""), 0.0, 1.0)));
}

TEST(ColormapFont, GlyphsAndTextWidth) {
  EXPECT_EQ(text_width("1e+06", 1), 29);
  EXPECT_EQ(text_width("", 2), 0);
  EXPECT_EQ(glyph('~'), glyph('?')); // unknown characters draw as '?'
  EXPECT_NE(glyph('e'), glyph('E'));
  auto image = RasterImage::filled(20, 10, {0, 0, 0});
  draw_text(image, 1, 1, "-", {255, 255, 255});
  // '-' is the middle row (row 3) of the glyph, 5 pixels wide.
  for (int x = 1; x < 6; ++x)
    EXPECT_EQ(image.at(x, 4), (Rgb{255, 255, 255}));
  EXPECT_EQ(image.at(1, 3), (Rgb{0, 0, 0}));
  EXPECT_EQ(image.at(6, 4), (Rgb{0, 0, 0}));
}

} // namespace
} // namespace framesim::io
