// Scenes whose material comes from a volume image (/material_image): labels with a table, or E (ν, ρ) images.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "support/paths.hpp"

namespace framesim::scenefile {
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
  const model::Precomputation pre = pipeline::precompute(scene, /*frames=*/false);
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
  geometry::VoxelGrid grid;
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
  geometry::VoxelGrid grid;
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
  e = error_in(dir, R"({"shapes": [{"type": "box", "min": [0, 0, 0], "max": [1, 1, 1], "material": "meat"}],
      "material_image": {"E": "labels.mha"}})");
  EXPECT_NE(e.find("materials"), std::string::npos) << e; // shapes name materials
  e = error_in(dir, R"({"grid": {"voxel_size": 1}, "material_image": {"E": "labels.mha"}})");
  EXPECT_NE(e.find("brings its own grid"), std::string::npos) << e;
}

TEST(VolumeScene, ShapesArePaintedOverALabelImage) {
  // A stiff implant (a box of "bone") drawn into the steak, partly sticking out of it into the air.
  const Scene plain = load_scene(testing::source_dir() / "examples" / "steak.json");
  const std::vector<std::string> implant = {
      R"(shapes=[{"type": "box", "min": [-0.02, -0.02, -0.05], "max": [0.02, 0.02, 0.05], "material": "bone"}])"};
  const Scene scene = load_scene(testing::source_dir() / "examples" / "steak.json", implant);
  ASSERT_TRUE(scene.volume);
  ASSERT_EQ(scene.shapes.size(), 1u);
  const model::Precomputation a = pipeline::precompute(plain, /*frames=*/false);
  const model::Precomputation b = pipeline::precompute(scene, /*frames=*/false);
  EXPECT_EQ(b.material.label_names, a.material.label_names); // a label image: labels stay the material indices
  const int bone = 2;
  std::int64_t painted = 0, unchanged = 0, added = 0;
  for (std::int64_t v = 0; v < scene.grid.voxel_count(); ++v) {
    const auto i = static_cast<std::size_t>(v);
    const Eigen::Vector3d c = scene.grid.centre(scene.grid.coords(v));
    const bool in_box = (c.array().abs() < Eigen::Array3d(0.02, 0.02, 0.05)).all();
    if (in_box) {
      ASSERT_EQ(b.material.label[i], bone) << v;
      ASSERT_EQ(b.material.youngs_modulus[i], scene.materials[bone].youngs_modulus);
      ++painted;
      added += a.material.inside[i] == 0;
    } else {
      ASSERT_EQ(b.material.label[i], a.material.label[i]) << v;
      ASSERT_EQ(b.material.youngs_modulus[i], a.material.youngs_modulus[i]);
      ++unchanged;
    }
  }
  EXPECT_EQ(painted, 16 * 16 * 14); // 4 cm / 2.5 mm voxels across, the whole 14-voxel thickness
  EXPECT_GT(added, 0);              // the box sticks out of the slab: air voxels become bone
  EXPECT_EQ(b.material.inside_count(), a.material.inside_count() + added);
}

TEST(VolumeScene, ShapesOverAnImageOfEGetLabelsOfTheirOwn) {
  const auto dir = testing::fresh_temp_dir();
  geometry::VoxelGrid grid;
  grid.dims = {6, 4, 3};
  grid.spacing = Eigen::Vector3d::Constant(0.01);
  io::write_metaimage(grid, std::vector<double>(static_cast<std::size_t>(grid.voxel_count()), 1e6), dir / "e.mhd");
  const std::string shapes = R"(, "frames": {"count": 2}, "shapes": [{"type": "box", "min": [0, 0, 0],
      "max": [0.02, 0.04, 0.03], "material": "bone"}]})";
  const Scene scene = parse_in(dir, "{" + MATERIALS + R"(, "material_image": {"E": "e.mhd"})" + shapes);
  const model::Precomputation pre = pipeline::precompute(scene, /*frames=*/false);
  EXPECT_EQ(pre.material.label_names, (std::vector<std::string>{"volume", "meat", "fat", "bone"}));
  EXPECT_EQ(pre.material.label[0], 3); // x = 0.005: in the box
  EXPECT_EQ(pre.material.youngs_modulus[0], 2e10);
  EXPECT_EQ(pre.material.label[static_cast<std::size_t>(grid.index({5, 0, 0}))], 0); // the image's
  // A shape that misses the image entirely is an error naming it.
  const Scene off = parse_in(dir, "{" + MATERIALS + R"(, "material_image": {"E": "e.mhd"}, "frames": {"count": 2},
      "shapes": [{"type": "sphere", "centre": [5, 5, 5], "radius": 0.1, "material": "bone"}]})");
  try {
    (void)pipeline::precompute(off, /*frames=*/false);
    ADD_FAILURE() << "a shape outside the image was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no voxel centre of the material image lies inside any shape"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("/shapes/0"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace framesim::scenefile
