#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/colormap.hpp"
#include "framesim/io/png_writer.hpp"
#include "framesim/io/slice_image.hpp"
#include "support/paths.hpp"
#include "support/png_reader.hpp"

namespace framesim::io {
namespace {

struct Field {
  geometry::VoxelGrid grid;
  std::vector<double> values;
  std::vector<std::uint8_t> inside;
};

/// 10 × 5 × 3 voxels of 1 × 2 × 1 cm (anisotropic); value = linear index; voxel (0, 0, k) is outside.
Field ramp() {
  Field f;
  f.grid.dims = {10, 5, 3};
  f.grid.spacing = {0.01, 0.02, 0.01};
  f.grid.origin = {-0.3, 0.05, 1.0};
  const auto n = static_cast<std::size_t>(f.grid.voxel_count());
  f.values.resize(n);
  f.inside.assign(n, 1);
  for (std::size_t v = 0; v < n; ++v)
    f.values[v] = static_cast<double>(v);
  for (int k = 0; k < 3; ++k)
    f.inside[static_cast<std::size_t>(f.grid.index({0, 0, k}))] = 0;
  return f;
}

/// Centre pixel of voxel (iu, iv)'s block in the slice.
Eigen::Vector2i block_centre(const SliceImage& s, int iu, int iv) {
  return {iu * s.block_u + s.block_u / 2, s.slice_height - iv * s.block_v - s.block_v / 2};
}

TEST(SliceImage, KeepsPhysicalAspectAndTargetSize) {
  const Field f = ramp();
  SliceOptions options;
  options.index = 2;
  const auto s = render_slice(f.grid, f.values, f.inside, options);
  EXPECT_EQ(s.block_v, 2 * s.block_u); // voxels are twice as tall (y) as wide (x)
  EXPECT_EQ(s.slice_width, 800);
  EXPECT_EQ(s.slice_height, 800);
  EXPECT_EQ(s.image.width, 800);
  EXPECT_GT(s.image.height, 800); // the colour bar panel

  options.axis = 0; // u = y (10 cm), v = z (3 cm)
  options.index = 4;
  const auto x_slice = render_slice(f.grid, f.values, f.inside, options);
  EXPECT_EQ(x_slice.u_axis, 1);
  EXPECT_EQ(x_slice.v_axis, 2);
  EXPECT_EQ(x_slice.slice_width, 800);
  EXPECT_EQ(x_slice.slice_height, 240);
}

TEST(SliceImage, VoxelColoursFollowValuesAndOutside) {
  const Field f = ramp();
  SliceOptions options;
  options.index = 2;
  options.colour_bar = false;
  const auto s = render_slice(f.grid, f.values, f.inside, options);
  EXPECT_EQ(s.min, 1.0);   // smallest inside value (voxel 0 is outside)
  EXPECT_EQ(s.max, 149.0); // the last voxel
  const auto top_right = block_centre(s, 9, 4);
  EXPECT_EQ(s.image.at(top_right.x(), top_right.y()), viridis(1.0));
  const auto bottom_left = block_centre(s, 0, 0);
  EXPECT_EQ(s.image.at(bottom_left.x(), bottom_left.y()), options.outside);
  const auto mid = block_centre(s, 3, 2);
  const double value = f.values[static_cast<std::size_t>(f.grid.index({3, 2, 2}))];
  EXPECT_EQ(s.image.at(mid.x(), mid.y()), viridis((value - 1.0) / 148.0));
  EXPECT_EQ(s.image.height, s.slice_height);
}

TEST(SliceImage, MarkerAtVoxelCentreIsDrawnThere) {
  const Field f = ramp();
  SliceOptions options;
  options.index = 2;
  options.markers = {f.grid.centre(Eigen::Vector3i(2, 1, 2))};
  const auto s = render_slice(f.grid, f.values, f.inside, options);
  const Eigen::Vector2i at = s.pixel_of(options.markers[0]);
  const Eigen::Vector2i expected = block_centre(s, 2, 1); // (200, 560)
  EXPECT_LE((at - expected).cwiseAbs().maxCoeff(), 1) << at.transpose() << " vs " << expected.transpose();
  const Rgb white{255, 255, 255};
  const Rgb black{0, 0, 0};
  EXPECT_EQ(s.image.at(at.x(), at.y()), white);
  EXPECT_EQ(s.image.at(at.x() + 5, at.y()), white);     // horizontal arm
  EXPECT_EQ(s.image.at(at.x(), at.y() - 5), white);     // vertical arm
  EXPECT_EQ(s.image.at(at.x() + 5, at.y() + 1), black); // outline
  EXPECT_EQ(s.image.at(at.x() + 5, at.y() + 3),
            viridis(normalise(f.values[static_cast<std::size_t>(f.grid.index({2, 1, 2}))], s.min, s.max)));
}

TEST(SliceImage, CircleMarkerAndOffSliceMarkersAreSafe) {
  const Field f = ramp();
  SliceOptions options;
  options.marker_shape = MarkerShape::CIRCLE;
  options.markers = {f.grid.centre(Eigen::Vector3i(5, 2, 1)), Eigen::Vector3d(1e30, -1e30, 0.0),
                     Eigen::Vector3d::Constant(std::nan(""))};
  const auto s = render_slice(f.grid, f.values, f.inside, options);
  const Eigen::Vector2i at = s.pixel_of(options.markers[0]);
  EXPECT_EQ(s.image.at(at.x() + 7, at.y()), (Rgb{255, 255, 255})); // on the ring
  EXPECT_NE(s.image.at(at.x(), at.y()), (Rgb{255, 255, 255}));     // hollow
}

TEST(SliceImage, ColourBarRunsFromLowToHigh) {
  const Field f = ramp();
  SliceOptions options;
  const auto s = render_slice(f.grid, f.values, f.inside, options);
  const int y = s.slice_height + 8 + 9; // no title: the bar starts one padding below the slice
  EXPECT_EQ(s.image.at(8, y), viridis(0.0));
  EXPECT_EQ(s.image.at(s.image.width - 9, y), viridis(1.0));
  // Labels are drawn in the text colour below the bar.
  bool text_found = false;
  for (int yy = y; yy < s.image.height; ++yy)
    for (int x = 0; x < 60; ++x)
      text_found |= s.image.at(x, yy) == Rgb{235, 235, 235};
  EXPECT_TRUE(text_found);
}

TEST(SliceImage, LogAndCategoricalModes) {
  Field f = ramp();
  for (auto& v : f.values)
    v = 1e3 * std::pow(10.0, v / 149.0 * 6.0);
  SliceOptions options;
  options.colouring = SliceColouring::LOG;
  options.title = "E [Pa]";
  const auto s = render_slice(f.grid, f.values, f.inside, options);
  EXPECT_NEAR(s.min, f.values[1], 1e-9);
  const auto mid = block_centre(s, 3, 2);
  const double value = f.values[static_cast<std::size_t>(f.grid.index({3, 2, s.index}))];
  EXPECT_EQ(s.image.at(mid.x(), mid.y()), viridis(normalise(value, s.min, s.max, true)));

  Field labels = ramp();
  for (std::size_t v = 0; v < labels.values.size(); ++v)
    labels.values[v] = static_cast<double>(v % 4);
  options.colouring = SliceColouring::CATEGORICAL;
  options.title = "label";
  options.label_names = {"bone", "fat", "muscle"};
  const auto c = render_slice(labels.grid, labels.values, labels.inside, options);
  const auto p = block_centre(c, 3, 2);
  const auto v = static_cast<std::size_t>(labels.grid.index({3, 2, c.index}));
  const auto label = static_cast<std::int64_t>(labels.values[v]);
  EXPECT_EQ(c.image.at(p.x(), p.y()), categorical(label));
  EXPECT_GT(c.image.height, c.slice_height);
  write_png(c.image, framesim::testing::fresh_temp_dir() / "labels.png");
}

TEST(SliceImage, BadOptionsThrowInputError) {
  const Field f = ramp();
  SliceOptions options;
  options.axis = 3;
  EXPECT_THROW((void)render_slice(f.grid, f.values, f.inside, options), InputError);
  options.axis = 1;
  options.index = 5;
  EXPECT_THROW((void)render_slice(f.grid, f.values, f.inside, options), InputError);
  options.index = 0;
  options.colouring = SliceColouring::LOG;
  options.min = 0.0;
  EXPECT_THROW((void)render_slice(f.grid, f.values, f.inside, options), InputError);
  options.colouring = SliceColouring::LINEAR;
  options.min = 2.0;
  options.max = 1.0;
  EXPECT_THROW((void)render_slice(f.grid, f.values, f.inside, options), InputError);
}

TEST(SliceImage, WritesAReadablePng) {
  Field f = ramp();
  for (auto& v : f.values)
    v = 1e3 * std::pow(10.0, v / 149.0 * 6.0);
  SliceOptions options;
  options.colouring = SliceColouring::LOG;
  options.title = "E [Pa]";
  options.markers = {f.grid.centre(Eigen::Vector3i(2, 1, 1)), f.grid.centre(Eigen::Vector3i(7, 3, 1))};
  const auto s = render_slice(f.grid, f.values, f.inside, options);
  const auto path = framesim::testing::fresh_temp_dir() / "slice.png";
  write_png(s.image, path);
  const auto back = framesim::testing::read_png(path);
  EXPECT_EQ(back.width, s.image.width);
  EXPECT_EQ(back.height, s.image.height);
  EXPECT_EQ(back.pixels, s.image.pixels);
}

} // namespace
} // namespace framesim::io
