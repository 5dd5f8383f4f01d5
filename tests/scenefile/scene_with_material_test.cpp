// parse_scene_with_material: a scene whose material image is built in memory (the Python module's arrays).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "framesim/core/error.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"

namespace framesim::scenefile {
namespace {

std::shared_ptr<const material::MaterialImage> block(double E) {
  geometry::VoxelGrid grid;
  grid.dims = {6, 3, 2};
  grid.spacing = Eigen::Vector3d::Constant(0.01);
  grid.origin = Eigen::Vector3d(0.1, 0.0, -0.02);
  material::MaterialImage m = material::MaterialImage::empty(grid);
  m.label_names = {"block"};
  for (std::size_t v = 0; v < m.inside.size(); ++v) {
    m.youngs_modulus[v] = E;
    m.poisson_ratio[v] = 0.3;
    m.density[v] = 1000.0;
    m.inside[v] = 1;
    m.label[v] = 0;
  }
  return std::make_shared<const material::MaterialImage>(m);
}

std::string error_of(const nlohmann::json& document) {
  try {
    (void)parse_scene_with_material(document, block(1e5), "arrays.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneWithMaterial, TheGivenImageIsTheSceneMaterialAndTheOtherSectionsAreParsed) {
  const nlohmann::json document = {{"frames", {{"count", 2}}},
                                   {"model", {{"frame_type", "affine"}}},
                                   {"analysis", {{"type", "dynamic"}, {"steps", 3}, {"time_step", 0.01}}}};
  const Scene scene = parse_scene_with_material(document, block(2e5), "arrays.json", "/tmp");
  ASSERT_TRUE(scene.volume);
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(6, 3, 2));
  EXPECT_EQ(scene.grid.origin, Eigen::Vector3d(0.1, 0.0, -0.02));
  EXPECT_EQ(scene.name, "arrays");
  EXPECT_EQ(scene.directory, std::filesystem::path("/tmp"));
  EXPECT_EQ(scene.simulation.analysis.steps, 3);
  EXPECT_EQ(scene.simulation.model.frame_type, kinematics::FrameType::AFFINE);
  const model::Precomputation pre = pipeline::precompute(scene);
  EXPECT_EQ(pre.material.youngs_modulus, scene.volume->youngs_modulus);
  EXPECT_EQ(pre.material.inside_count(), 36);
  EXPECT_EQ(pre.placement.frames.size(), 2U);
}

TEST(SceneWithMaterial, ShapesArePaintedOverTheImage) {
  const nlohmann::json document = {
      {"materials", {{{"name", "stiff"}, {"E", 1e7}, {"nu", 0.25}, {"rho", 2000}}}},
      {"shapes", {{{"type", "box"}, {"min", {0.1, 0.0, -0.02}}, {"max", {0.12, 0.03, 0.0}}, {"material", "stiff"}}}}};
  const Scene scene = parse_scene_with_material(document, block(1e5), "arrays.json", ".");
  const model::Precomputation pre = pipeline::precompute(scene, false);
  EXPECT_EQ(pre.material.youngs_modulus[0], 1e7); // voxel (0, 0, 0), inside the box
  EXPECT_EQ(pre.material.youngs_modulus[5], 1e5); // voxel (5, 0, 0), outside it
}

TEST(SceneWithMaterial, GridsImagesUnknownKeysAndNonObjectsAreErrorsNamingTheFile) {
  EXPECT_NE(error_of({{"grid", {{"voxel_size", 0.01}}}})
                .find("arrays.json: /grid: the material image is given (arrays), with its grid: remove this section"),
            std::string::npos)
      << error_of({{"grid", {{"voxel_size", 0.01}}}});
  EXPECT_NE(error_of({{"material_image", {{"E", "e.mhd"}}}})
                .find("arrays.json: /material_image: the material image is given"),
            std::string::npos);
  EXPECT_NE(error_of({{"framse", 1}}).find("arrays.json: unknown key /framse"), std::string::npos);
  EXPECT_NE(error_of(nlohmann::json::array()).find("arrays.json: the scene must be a JSON object, got array"),
            std::string::npos);
  EXPECT_THROW((void)parse_scene_with_material(nlohmann::json::object(), nullptr, "arrays.json", "."), InternalError);
}

} // namespace
} // namespace framesim::scenefile
