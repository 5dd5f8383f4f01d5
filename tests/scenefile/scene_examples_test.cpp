// Every examples/*.json loads (world files: every body), rasterizes to a non-empty small image, and declares at least
// one frame.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/material/rasterize_shapes.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/scenefile/world_scene.hpp"
#include "support/paths.hpp"

namespace {

std::vector<std::filesystem::path> example_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::directory_iterator(framesim::testing::source_dir() / "examples"))
    if (entry.path().extension() == ".json")
      out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t at(const framesim::geometry::VoxelGrid& g, int i, int j, int k) {
  return static_cast<std::size_t>(g.index({i, j, k}));
}

} // namespace

TEST(SceneExamples, EveryExampleLoadsAndRasterizes) {
  const auto scenes = example_scenes();
  ASSERT_GE(scenes.size(), 4u);
  for (const auto& path : scenes) {
    SCOPED_TRACE(path.string());
    const std::string text = framesim::scenefile::read_scene_file(path);
    if (framesim::scenefile::is_world_document(framesim::scenefile::parse_scene_text(text, path.string()))) {
      // A world file: every body is a scene of its own.
      const auto world = framesim::scenefile::load_world(path);
      EXPECT_GE(world.bodies.size(), 2u);
      for (const auto& body : world.bodies)
        EXPECT_GT(framesim::material::rasterize_shapes(body.grid, body.materials, body.shapes).inside_count(), 0);
      continue;
    }
    const auto scene = framesim::scenefile::load_scene(path);
    // The steak's labelled volume has 51,744 voxels (38,400 inside) and runs in 3 s.
    EXPECT_LE(scene.grid.voxel_count(), 60'000) << "examples must run in a few seconds";
    const auto image =
        scene.volume ? *scene.volume : framesim::material::rasterize_shapes(scene.grid, scene.materials, scene.shapes);
    EXPECT_GT(image.inside_count(), 0);
    EXPECT_GE(scene.placement.count + static_cast<int>(scene.user_frames.size()), 1);
  }
}

TEST(SceneExamples, LayeredBar) {
  const auto scene = framesim::scenefile::load_scene(framesim::testing::source_dir() / "examples" / "layered_bar.json");
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(60, 2, 2));
  EXPECT_EQ(scene.placement.count, 0);
  ASSERT_EQ(scene.user_frames.size(), 2u);
  const auto image = framesim::material::rasterize_shapes(scene.grid, scene.materials, scene.shapes);
  EXPECT_EQ(image.inside_count(), 240);
  EXPECT_EQ(image.youngs_modulus[at(scene.grid, 0, 0, 0)], 1e5);
  EXPECT_EQ(image.youngs_modulus[at(scene.grid, 19, 1, 1)], 1e5);
  EXPECT_EQ(image.youngs_modulus[at(scene.grid, 20, 0, 1)], 1e7);
  EXPECT_EQ(image.youngs_modulus[at(scene.grid, 39, 0, 0)], 1e7);
  EXPECT_EQ(image.youngs_modulus[at(scene.grid, 40, 1, 0)], 1e6);
  EXPECT_EQ(image.youngs_modulus[at(scene.grid, 59, 1, 1)], 1e6);
  // The end regions contain exactly the end voxel layers' centres.
  int left = 0;
  int right = 0;
  for (std::int64_t v = 0; v < scene.grid.voxel_count(); ++v) {
    left += scene.user_frames[0].box.contains(scene.grid.centre(v));
    right += scene.user_frames[1].box.contains(scene.grid.centre(v));
  }
  EXPECT_EQ(left, 4);
  EXPECT_EQ(right, 4);
}

TEST(SceneExamples, GradedBeamIsLogGraded) {
  const auto scene = framesim::scenefile::load_scene(framesim::testing::source_dir() / "examples" / "graded_beam.json");
  const auto image = framesim::material::rasterize_shapes(scene.grid, scene.materials, scene.shapes);
  // E(x) = 1e4 · 100^(x / 0.5) at the voxel centres x = 0.005 + 0.01 i.
  for (int i : {0, 10, 25, 49}) {
    const double x = 0.005 + 0.01 * i;
    const double expected = 1e4 * std::pow(100.0, x / 0.5);
    EXPECT_NEAR(image.youngs_modulus[at(scene.grid, i, 5, 5)], expected, 1e-9 * expected) << i;
  }
}
