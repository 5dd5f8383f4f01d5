// The voxel boundary surface: counts, orientation (enclosed volume by the divergence theorem) and watertightness.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <utility>

#include <Eigen/Geometry>

#include "framesim/geometry/boundary_surface.hpp"

namespace framesim::geometry {
namespace {

VoxelGrid grid_of(int nx, int ny, int nz) {
  VoxelGrid g;
  g.dims = Eigen::Vector3i(nx, ny, nz);
  g.spacing = Eigen::Vector3d(0.1, 0.2, 0.3);
  g.origin = Eigen::Vector3d(-1.0, 0.5, 2.0);
  return g;
}

/// Volume enclosed by the quads: Σ (1/3) c·n A (divergence theorem with div x = 3).
double enclosed_volume(const BoundarySurface& s) {
  double v = 0.0;
  for (std::size_t q = 0; q < s.size(); ++q) {
    const auto& quad = s.quads[q];
    const Eigen::Vector3d a =
        s.vertices[static_cast<std::size_t>(quad[1])] - s.vertices[static_cast<std::size_t>(quad[0])];
    const Eigen::Vector3d b =
        s.vertices[static_cast<std::size_t>(quad[3])] - s.vertices[static_cast<std::size_t>(quad[0])];
    const Eigen::Vector3d area_normal = a.cross(b); // outward when counter-clockwise from outside
    EXPECT_GT(area_normal.dot(s.normal(q)), 0.0) << "quad " << q << " is not oriented outward";
    v += s.centre(q).dot(area_normal) / 3.0;
  }
  return v;
}

/// Every directed edge a→b is matched by as many b→a edges (closed, consistently oriented).
bool watertight(const BoundarySurface& s) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& quad : s.quads)
    for (int c = 0; c < 4; ++c)
      ++edges[{quad[static_cast<std::size_t>(c)], quad[static_cast<std::size_t>((c + 1) % 4)]}];
  for (const auto& [edge, count] : edges) {
    const auto reverse = edges.find({edge.second, edge.first});
    if (reverse == edges.end() || reverse->second != count)
      return false;
  }
  return true;
}

TEST(BoundarySurface, OneVoxelIsACube) {
  const VoxelGrid g = grid_of(1, 1, 1);
  const std::vector<std::uint8_t> inside = {1};
  const BoundarySurface s = boundary_surface(g, inside);
  EXPECT_EQ(s.size(), 6u);
  EXPECT_EQ(s.vertices.size(), 8u);
  EXPECT_TRUE(watertight(s));
  EXPECT_NEAR(enclosed_volume(s), g.voxel_volume(), 1e-15);
  for (std::size_t q = 0; q < 6; ++q) {
    EXPECT_EQ(s.quad_voxel[q], 0);
    EXPECT_EQ(s.quad_normal[q], static_cast<std::int8_t>(q));
  }
}

TEST(BoundarySurface, SharedFacesAreInternalAndEmptyGivesNothing) {
  const VoxelGrid g = grid_of(3, 1, 1);
  const BoundarySurface s = boundary_surface(g, std::vector<std::uint8_t>{1, 1, 1});
  EXPECT_EQ(s.size(), 14u); // 3·6 − 2·2 internal faces
  EXPECT_EQ(s.vertices.size(), 16u);
  EXPECT_TRUE(watertight(s));
  EXPECT_NEAR(enclosed_volume(s), 3 * g.voxel_volume(), 1e-14);
  EXPECT_EQ(boundary_surface(g, std::vector<std::uint8_t>{0, 0, 0}).size(), 0u);
}

TEST(BoundarySurface, RandomObjectsAreClosedAndEncloseTheirVolume) {
  const unsigned seed = 12345;
  std::mt19937 rng(seed);
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  const VoxelGrid g = grid_of(6, 5, 4);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::uint8_t> inside(static_cast<std::size_t>(g.voxel_count()));
    int count = 0;
    for (auto& flag : inside) {
      flag = static_cast<std::uint8_t>(rng() % 2);
      count += flag;
    }
    const BoundarySurface s = boundary_surface(g, inside);
    EXPECT_TRUE(watertight(s));
    EXPECT_NEAR(enclosed_volume(s), count * g.voxel_volume(), 1e-12);
    for (std::size_t q = 0; q < s.size(); ++q)
      EXPECT_EQ(inside[static_cast<std::size_t>(s.quad_voxel[q])], 1);
  }
}

} // namespace
} // namespace framesim::geometry
