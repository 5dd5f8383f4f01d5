#include <gtest/gtest.h>

#include "framesim/geometry/voxel_grid.hpp"

namespace framesim {
namespace {

geometry::VoxelGrid anisotropic_grid() {
  geometry::VoxelGrid g;
  g.dims = {7, 5, 3};
  g.spacing = {0.1, 0.2, 0.05};
  g.origin = {-1.0, 0.5, 2.0};
  return g;
}

TEST(VoxelGrid, IndexAndCoordinatesAreInverse) {
  const auto g = anisotropic_grid();
  EXPECT_EQ(g.voxel_count(), 105);
  for (std::int64_t v = 0; v < g.voxel_count(); ++v) {
    EXPECT_EQ(g.index(g.coords(v)), v);
    EXPECT_TRUE(g.contains(g.coords(v)));
  }
  EXPECT_EQ(g.index({1, 0, 0}), 1);
  EXPECT_EQ(g.index({0, 1, 0}), 7);
  EXPECT_EQ(g.index({0, 0, 1}), 35);
}

TEST(VoxelGrid, CentresCornersAndPointLookup) {
  const auto g = anisotropic_grid();
  EXPECT_TRUE(g.centre(Eigen::Vector3i(0, 0, 0)).isApprox(Eigen::Vector3d(-0.95, 0.6, 2.025)));
  EXPECT_TRUE(g.upper().isApprox(Eigen::Vector3d(-0.3, 1.5, 2.15)));
  EXPECT_NEAR(g.voxel_volume(), 0.001, 1e-15);
  for (std::int64_t v = 0; v < g.voxel_count(); ++v) {
    const auto found = g.find_voxel(g.centre(v));
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(*found, v);
  }
  EXPECT_FALSE(g.find_voxel(Eigen::Vector3d(-1.01, 0.6, 2.01)).has_value());
  EXPECT_FALSE(g.find_voxel(g.upper() + Eigen::Vector3d::Constant(1e-9)).has_value());
  EXPECT_EQ(g.voxel_of(Eigen::Vector3d(-1.05, 0.6, 2.01)).x(), -1);
  EXPECT_FALSE(g.contains({7, 0, 0}));
  EXPECT_FALSE(g.contains({0, -1, 0}));
}

} // namespace
} // namespace framesim
