// Scenes whose material comes from a volume image (/material_image): labels with a table, or E (ν, ρ) images.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/scene/precompute.hpp"
#include "framesim/scene/scene.hpp"
#include "support/paths.hpp"

namespace framesim::scene {
namespace {

Scene parse_in(const std::filesystem::path& dir, const std::string& text) {
  return parse_scene(text, dir / "volume_test.json");
}

std::string error_in(const std::filesystem::path& dir, const std::string& text) {
  try {
    (void)parse_in(dir, text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const std::string MATERIALS = R"("materials": [{"name": "meat", "E": 1e5, "nu": 0.3}, {"name": "fat", "E": 2e4,
    "nu": 0.3}, {"name": "bone", "E": 2e10, "nu": 0.3}])";

TEST(VolumeScene, SteakExampleTakesTheImageGridAndTheLabelTable) {
  const Scene scene = load_scene(testing::source_dir() / "examples" / "steak.json");
  ASSERT_TRUE(scene.volume);
  EXPECT_TRUE(scene.shapes.empty());
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(84, 44, 14));
  EXPECT_NEAR(scene.grid.spacing.x(), 0.0025, 1e-15);
  EXPECT_NEAR(scene.grid.origin.x(), -0.105, 1e-12); // first voxel centre − ½ spacing
  const Precomputation pre = precompute(scene, /*frames=*/false);
  std::vector<std::int64_t> count(3, 0);
  for (std::size_t v = 0; v < pre.material.inside.size(); ++v)
    if (pre.material.inside[v]) {
      ++count[static_cast<std::size_t>(pre.material.label[v])];
      EXPECT_EQ(pre.material.youngs_modulus[v],
                scene.materials[static_cast<std::size_t>(pre.material.label[v])].youngs_modulus);
    }
  EXPECT_EQ(count, (std::vector<std::int64_t>{31776, 3840, 2784})); // meat, fat, bone (the generator's counts)
}

TEST(VolumeScene, TranslatedImageGivesATranslatedGridAndFieldsWork) {
  const auto dir = testing::fresh_temp_dir();
  image::VoxelGrid grid;
  grid.dims = {6, 4, 3};
  grid.spacing = Eigen::Vector3d(0.01, 0.01, 0.01);
  std::vector<double> e(static_cast<std::size_t>(grid.voxel_count()), 1e6);
  e[0] = 0.0; // one outside voxel
  io::write_metaimage(grid, e, dir / "e.mhd");
  grid.origin = Eigen::Vector3d(0.5, -0.25, 1.0);
  io::write_metaimage(grid, e, dir / "e_moved.mhd");
  const std::string rest = R"(, "frames": {"count": 2}})";
  const Scene a = parse_in(dir, R"({"material_image": {"E": "e.mhd", "nu": 0.25, "rho": 500})" + rest);
  const Scene b = parse_in(dir, R"({"material_image": {"E": "e_moved.mhd"})" + rest);
  EXPECT_TRUE(a.grid.origin.isApprox(Eigen::Vector3d::Zero(), 1e-15));
  EXPECT_TRUE((b.grid.origin - Eigen::Vector3d(0.5, -0.25, 1.0)).norm() < 1e-12);
  EXPECT_EQ(a.grid.dims, b.grid.dims);
  ASSERT_TRUE(a.volume && b.volume);
  EXPECT_EQ(a.volume->inside_count(), grid.voxel_count() - 1);
  EXPECT_EQ(a.volume->poisson_ratio[5], 0.25);
  EXPECT_EQ(a.volume->density[5], 500.0);
  EXPECT_EQ(b.volume->poisson_ratio[5], 0.3); // defaults
  // Millimetre files: lengths scaled.
  const Scene mm = parse_in(dir, R"({"material_image": {"E": "e_moved.mhd", "unit": "mm"})" + rest);
  EXPECT_NEAR(mm.grid.spacing.x(), 1e-5, 1e-18);
}

TEST(VolumeScene, BadVolumeInputNamesTheKey) {
  const auto dir = testing::fresh_temp_dir();
  image::VoxelGrid grid;
  grid.dims = {4, 4, 4};
  grid.spacing = Eigen::Vector3d::Constant(0.01);
  std::vector<std::int32_t> labels(static_cast<std::size_t>(grid.voxel_count()), 1);
  labels[3] = 7;
  io::write_metaimage(grid, labels, dir / "labels.mha");
  std::string e =
      error_in(dir, "{" + MATERIALS + R"(, "material_image": {"labels": "labels.mha", "table": {"1": "meat"}}})");
  EXPECT_NE(e.find("label 7 (1 voxel) is not in the label table"), std::string::npos) << e;
  EXPECT_NE(e.find("/material_image/table"), std::string::npos) << e;
  e = error_in(dir, "{" + MATERIALS +
                        R"(, "material_image": {"labels": "labels.mha", "table": {"1": "steak", "7": null}}})");
  EXPECT_NE(e.find("/material_image/table/1"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown material"), std::string::npos) << e;
  e = error_in(dir, "{" + MATERIALS + R"(, "material_image": {"labels": "labels.mha", "table": {"one": "meat"}}})");
  EXPECT_NE(e.find("not an integer"), std::string::npos) << e;
  e = error_in(dir, "{" + MATERIALS + R"(, "material_image": {"labels": "missing.nrrd", "table": {}}})");
  EXPECT_NE(e.find("/material_image/labels"), std::string::npos) << e;
  EXPECT_NE(e.find("missing.nrrd"), std::string::npos) << e;
  e = error_in(dir, "{" + MATERIALS + R"(, "material_image": {"labels": "labels.png", "table": {}}})");
  EXPECT_NE(e.find("unknown image format"), std::string::npos) << e;
  e = error_in(dir,
               "{" + MATERIALS + R"(, "material_image": {"labels": "labels.mha", "E": "labels.mha", "table": {}}})");
  EXPECT_NE(e.find("either \"labels\""), std::string::npos) << e;
  e = error_in(dir, "{" + MATERIALS + R"(, "shapes": [], "material_image": {"E": "labels.mha"}})");
  EXPECT_NE(e.find("not both"), std::string::npos) << e;
  e = error_in(dir, R"({"grid": {"voxel_size": 1}, "material_image": {"E": "labels.mha"}})");
  EXPECT_NE(e.find("brings its own grid"), std::string::npos) << e;
}

} // namespace
} // namespace framesim::scene
