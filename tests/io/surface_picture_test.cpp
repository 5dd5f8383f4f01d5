// The surface picture: a unit square seen along z fills the plot, the colour follows the value, the rest
// silhouette shows in grey where the deformed shape left it, NaN is magenta.
#include <gtest/gtest.h>

#include <cmath>

#include "framesim/io/colormap.hpp"
#include "framesim/io/surface_picture.hpp"

namespace framesim::io {
namespace {

bool same(Rgb a, Rgb b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}

TEST(SurfacePicture, TwoQuadsColouredByValueOverTheRestSilhouette) {
  // Two unit quads side by side in the z = 0 plane, normals +z; the deformed copy is shifted up by 0.5.
  const std::vector<Eigen::Vector3d> rest = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  std::vector<Eigen::Vector3d> moved = rest;
  for (auto& p : moved)
    p.y() += 0.5;
  const std::vector<std::array<std::int32_t, 4>> quads = {{0, 1, 2, 3}, {1, 4, 5, 2}};
  const std::vector<double> values = {1.0, 3.0};
  SurfacePictureOptions options;
  options.view_axis = 2;
  options.width = 200;
  options.title = "test";
  const RasterImage image = surface_picture(moved, rest, quads, values, options);
  // Extent 2 × 1.5 m scaled to 200 px wide: 200 × 150 plot plus margins, title and colour bar.
  EXPECT_EQ(image.width, 200 + 2 * 20);
  EXPECT_EQ(image.height, 150 + 2 * 20 + 24 + 44);
  // Pixel rows: y = 1.5 m at the top of the plot (row 44), y = 0 at its bottom (row 194).
  const auto at = [&](double x, double y) {
    return image.at(20 + static_cast<int>(x * 100), 44 + static_cast<int>((1.5 - y) * 100));
  };
  // Faces seen head-on (facing 1) are unshaded: the lowest value is viridis(0), the highest viridis(1).
  EXPECT_TRUE(same(at(0.5, 1.0), viridis(0.0)));
  EXPECT_TRUE(same(at(1.5, 1.0), viridis(1.0)));
  // Below the deformed shape, inside the rest shape: grey silhouette; outside both: white.
  EXPECT_TRUE(same(at(0.5, 0.25), Rgb{215, 215, 215}));
  EXPECT_TRUE(same(image.at(5, 100), Rgb{255, 255, 255}));

  const std::vector<double> nan_values = {std::nan(""), 2.0};
  const RasterImage with_nan = surface_picture(moved, rest, quads, nan_values, options);
  EXPECT_TRUE(same(with_nan.at(20 + 50, 44 + 50), Rgb{255, 0, 255}));
}

} // namespace
} // namespace framesim::io
