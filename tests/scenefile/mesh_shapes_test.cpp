// Mesh shapes in scene files ("type": "mesh") and embedded output meshes (/output/meshes).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "framesim/core/error.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "support/paths.hpp"

namespace framesim::scenefile {
namespace {

/// A scene in examples/ (so assets/ resolves) with `shapes` and optional `output` sections.
std::string scene_text(const std::string& shapes, const std::string& output = "") {
  return R"({"grid": {"voxel_size": 0.002}, "materials": [{"name": "tissue", "E": 5e4, "nu": 0.3},
             {"name": "bone", "E": 1e8, "nu": 0.3}], "shapes": )" +
         shapes + (output.empty() ? "" : ", \"output\": " + output) + "}";
}

Scene parse(const std::string& text) {
  return parse_scene(text, testing::source_dir() / "examples" / "mesh_test.json");
}

std::string error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const std::string SKIN = R"({"type": "mesh", "name": "skin", "file": "assets/finger_skin.obj", "material": "tissue")";

TEST(MeshShapes, FingerSkinVoxelisesToTheCapsuleVolume) {
  const Scene scene = parse(scene_text("[" + SKIN + "}]"));
  ASSERT_EQ(scene.shapes.size(), 1u);
  EXPECT_EQ(scene.shapes[0].shape.type_name(), "mesh");
  // The grid covers the mesh's bounds: 80 × 18 × 18 mm at 2 mm.
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(40, 9, 9));
  const model::Precomputation pre = pipeline::precompute(scene, /*frames=*/false);
  const double h = 0.002, r = 0.009, length = 0.062;
  const double exact = std::numbers::pi * r * r * length + 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double area = 2.0 * std::numbers::pi * r * length + 4.0 * std::numbers::pi * r * r;
  const double voxelised = static_cast<double>(pre.material.inside_count()) * h * h * h;
  // The polygonal capsule (48 segments) is 0.3% smaller than the exact one; voxel centres decide the rest.
  EXPECT_LT(std::abs(voxelised - exact), 0.5 * area * h) << voxelised << " vs " << exact;
  EXPECT_LT(std::abs(voxelised - exact) / exact, 0.05);
}

TEST(MeshShapes, BonesInsideTheSkinTakeTheirMaterialAndTranslationMovesTheMask) {
  const std::string bones = R"({"type": "mesh", "file": "assets/finger_bone_proximal.stl", "material": "bone"},
      {"type": "mesh", "file": "assets/finger_bone_distal.ply", "material": "bone"})";
  const Scene scene = parse(scene_text("[" + SKIN + "}, " + bones + "]"));
  const model::Precomputation pre = pipeline::precompute(scene, /*frames=*/false);
  std::int64_t bone = 0;
  for (std::size_t v = 0; v < pre.material.inside.size(); ++v)
    if (pre.material.label[v] == 1) {
      ++bone;
      EXPECT_EQ(pre.material.youngs_modulus[v], 1e8);
      // Inside one of the two bone capsules (radius 4 mm around the x axis).
      const Eigen::Vector3d c = pre.material.grid.centre(static_cast<std::int64_t>(v));
      EXPECT_LE(std::hypot(c.y(), c.z()), 0.004 + 1e-9) << c.transpose();
    }
  EXPECT_GT(bone, 100);

  // The skin translated by exactly 3 voxels along x on a grid 3 voxels longer: the same voxels, shifted.
  const Scene moved = parse(R"({"grid": {"voxel_size": 0.002, "bounds": {"min": [0, -0.009, -0.009],
      "max": [0.086, 0.009, 0.009]}}, "materials": [{"name": "tissue", "E": 5e4, "nu": 0.3}], "shapes": [)" +
                            SKIN + R"(, "translation": [0.006, 0, 0]}]})");
  const Scene still = parse(R"({"grid": {"voxel_size": 0.002, "bounds": {"min": [0, -0.009, -0.009],
      "max": [0.086, 0.009, 0.009]}}, "materials": [{"name": "tissue", "E": 5e4, "nu": 0.3}], "shapes": [)" +
                            SKIN + "}]}");
  const model::Precomputation a = pipeline::precompute(still, false), b = pipeline::precompute(moved, false);
  const geometry::VoxelGrid& grid = a.material.grid;
  ASSERT_EQ(grid.dims.x(), 43);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const Eigen::Vector3i ijk = grid.coords(v);
    if (ijk.x() + 3 >= grid.dims.x())
      continue;
    const Eigen::Vector3i shifted(ijk.x() + 3, ijk.y(), ijk.z());
    ASSERT_EQ(a.material.inside[static_cast<std::size_t>(v)],
              b.material.inside[static_cast<std::size_t>(grid.index(shifted))])
        << ijk.transpose();
  }
}

TEST(MeshShapes, GridMarginPadsTheMeshBounds) {
  const Scene scene = parse(R"({"grid": {"voxel_size": 0.002, "margin": 0.004}, "materials": [{"name": "tissue",
      "E": 5e4, "nu": 0.3}], "shapes": [)" +
                            SKIN + "}]}");
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(44, 13, 13)); // 40 × 9 × 9 plus 2 voxels on each side
  EXPECT_NEAR(scene.grid.origin.x(), -0.004, 1e-12);
  const std::string e = error_of(R"({"grid": {"voxel_size": 0.002, "margin": 0.004, "bounds": {"min": [0, 0, 0],
      "max": [1, 1, 1]}}, "materials": [{"name": "tissue", "E": 5e4, "nu": 0.3}], "shapes": [)" +
                                 SKIN + "}]}");
  EXPECT_NE(e.find("\"margin\" goes with"), std::string::npos) << e;
  EXPECT_NE(error_of(R"({"grid": {"voxel_size": 0.002, "margin": -1}, "materials": [{"name": "tissue", "E": 5e4,
      "nu": 0.3}], "shapes": [)" +
                     SKIN + "}]}")
                .find("margin must be >= 0"),
            std::string::npos);
}

TEST(MeshShapes, GridFromTheMeshBoundsAndATargetVoxelCount) {
  const Scene scene = parse(R"({"grid": {"voxel_count": 20000, "margin": 0.002}, "materials": [{"name": "tissue",
      "E": 5e4, "nu": 0.3}], "shapes": [)" +
                            SKIN + "}]}");
  EXPECT_LE(scene.grid.voxel_count(), 20000);
  EXPECT_GE(scene.grid.voxel_count(), 18000);
  EXPECT_NEAR(scene.grid.origin.x(), -0.002, 1e-12);
  const double h = scene.grid.spacing.x();
  EXPECT_EQ(scene.grid.spacing, Eigen::Vector3d::Constant(h));
  // The finger's box is 0.08 x 0.018 x 0.018 m; with the margin 0.084 x 0.022 x 0.022 m.
  EXPECT_EQ(scene.grid.dims.x(), static_cast<int>(std::ceil(0.084 / h - 1e-9)));
}

TEST(MeshShapes, OutputMeshesDefaultToTheMeshShapes) {
  const Scene scene = parse(scene_text("[" + SKIN + R"(}, {"type": "box", "min": [0, 0, 0], "max": [0.01, 0.01,
      0.01], "material": "bone"}])"));
  ASSERT_EQ(scene.simulation.output.meshes.size(), 1u);
  EXPECT_EQ(scene.simulation.output.meshes[0].name, "skin");
  EXPECT_EQ(scene.simulation.output.meshes[0].mesh->vertex_count(), 1106u);
  EXPECT_FALSE(scene.simulation.output.meshes[0].obj);
  // An explicit list replaces the default; a file mesh is named after its file.
  const Scene listed = parse(scene_text("[" + SKIN + "}]", R"({"meshes": [{"file": "assets/finger_bone_distal.ply",
      "obj": true, "scale": 1.0}]})"));
  ASSERT_EQ(listed.simulation.output.meshes.size(), 1u);
  EXPECT_EQ(listed.simulation.output.meshes[0].name, "finger_bone_distal");
  EXPECT_TRUE(listed.simulation.output.meshes[0].obj);
  EXPECT_TRUE(parse(scene_text("[" + SKIN + "}]", R"({"meshes": []})")).simulation.output.meshes.empty());
}

TEST(MeshShapes, BadMeshInputNamesTheKey) {
  std::string e = error_of(scene_text(R"([{"type": "mesh", "file": "assets/nothing.obj", "material": "tissue"}])"));
  EXPECT_NE(e.find("/shapes/0/file"), std::string::npos) << e;
  EXPECT_NE(e.find("nothing.obj"), std::string::npos) << e;
  e = error_of(scene_text("[" + SKIN + R"(, "method": "magic"}])"));
  EXPECT_NE(e.find("/shapes/0/method"), std::string::npos) << e;
  e = error_of(scene_text("[" + SKIN + R"(, "scale": -1}])"));
  EXPECT_NE(e.find("scale must be > 0"), std::string::npos) << e;
  e = error_of(scene_text("[" + SKIN + R"(, "radius": 1}])"));
  EXPECT_NE(e.find("radius"), std::string::npos) << e;
  e = error_of(scene_text("[" + SKIN + "}, " + SKIN + "}]"));
  EXPECT_NE(e.find("duplicate shape name"), std::string::npos) << e;
  e = error_of(scene_text("[" + SKIN + "}]", R"({"meshes": [{"shape": "bone"}]})"));
  EXPECT_NE(e.find("no mesh shape has this name"), std::string::npos) << e;
  e = error_of(scene_text("[" + SKIN + "}]", R"({"meshes": [{"shape": "skin"}, {"shape": "skin"}]})"));
  EXPECT_NE(e.find("duplicate output mesh name"), std::string::npos) << e;
}

} // namespace
} // namespace framesim::scenefile
