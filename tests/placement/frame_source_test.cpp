#include <gtest/gtest.h>

#include "distance/material_blocks.hpp"
#include "framesim/core/error.hpp"
#include "framesim/placement/frame_placement.hpp"

namespace framesim::placement {
namespace {

using framesim::testing::grid_of;
using framesim::testing::material_of;

/// A 10x6x4 grid of 0.1 m voxels whose inside is x < 8 (voxels), y >= 1.
material::MaterialImage plate() {
  return material_of(grid_of({10, 6, 4}, Eigen::Vector3d::Constant(0.1)),
                     [](const Eigen::Vector3i& c) { return c.x() < 8 && c.y() >= 1 ? 1e6 : 0.0; });
}

FrameSource point_source(const Eigen::Vector3d& p) {
  FrameSource s;
  s.kind = FrameSource::Kind::POINT;
  s.point = p;
  s.name = "tip";
  s.where = "scene.json: /frames/user/3";
  return s;
}

TEST(FrameSource, PointTakesTheInsideVoxelContainingIt) {
  const material::MaterialImage m = plate();
  const Frame f = resolve_frame_source(m, point_source({0.33, 0.42, 0.11}));
  ASSERT_EQ(f.seed_voxels.size(), 1u);
  EXPECT_EQ(f.seed_voxels[0], m.grid.index({3, 4, 1}));
  EXPECT_TRUE(f.rest_position.isApprox(m.grid.centre(Eigen::Vector3i(3, 4, 1))));
  EXPECT_TRUE(f.user);
  EXPECT_EQ(f.source, FrameSource::Kind::POINT); // not a rigid region
  EXPECT_EQ(f.name, "tip");
}

TEST(FrameSource, PointJustOutsideSnapsToTheNearestInsideVoxel) {
  const material::MaterialImage m = plate();
  // In the outside voxel (8, 2, 1), close to the face x = 0.8 m; and outside the grid below y = 0.
  const Frame f = resolve_frame_source(m, point_source({0.81, 0.27, 0.15}));
  EXPECT_EQ(f.seed_voxels.at(0), m.grid.index({7, 2, 1}));
  const Frame g = resolve_frame_source(m, point_source({0.55, 0.08, -0.02}));
  EXPECT_EQ(g.seed_voxels.at(0), m.grid.index({5, 1, 0}));
}

TEST(FrameSource, PointFarOutsideThrowsNamingWhere) {
  const material::MaterialImage m = plate();
  try {
    (void)resolve_frame_source(m, point_source({0.97, 0.05, 0.2}));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.json: /frames/user/3"), std::string::npos) << what;
    EXPECT_NE(what.find("tip"), std::string::npos) << what;
    EXPECT_NE(what.find("0.97"), std::string::npos) << what;
  }
}

TEST(FrameSource, RegionTakesEveryInsideVoxelCentreInTheBox) {
  const material::MaterialImage m = plate();
  FrameSource s;
  s.kind = FrameSource::Kind::REGION;
  s.box = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0.1, 10, 10)); // the face x = 0
  s.where = "scene.json: /frames/user/0";
  const Frame f = resolve_frame_source(m, s);
  EXPECT_EQ(f.seed_voxels.size(), 5u * 4u); // y = 1..5, z = 0..3
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const std::int64_t v : f.seed_voxels) {
    EXPECT_EQ(m.grid.coords(v).x(), 0);
    EXPECT_EQ(m.inside[static_cast<std::size_t>(v)], 1);
    centroid += m.grid.centre(v);
  }
  EXPECT_TRUE(f.rest_position.isApprox(centroid / 20.0));
  EXPECT_NEAR(f.rest_position.y(), 0.35, 1e-12);
  EXPECT_TRUE(f.user);
  EXPECT_EQ(f.source, FrameSource::Kind::REGION); // the shape functions make these voxels rigid
}

TEST(FrameSource, RegionWithoutInsideVoxelsThrowsNamingWhere) {
  const material::MaterialImage m = plate();
  FrameSource s;
  s.kind = FrameSource::Kind::REGION;
  s.box = Eigen::AlignedBox3d(Eigen::Vector3d(0.85, 0, 0), Eigen::Vector3d(2, 1, 1)); // only outside voxels
  s.where = "scene.json: /frames/user/1";
  try {
    (void)resolve_frame_source(m, s);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: /frames/user/1"), std::string::npos) << e.what();
  }
  s.box = Eigen::AlignedBox3d(); // empty box
  EXPECT_THROW((void)resolve_frame_source(m, s), InputError);
}

} // namespace
} // namespace framesim::placement
