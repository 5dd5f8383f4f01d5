// Valid scenes: grid forms, defaults, a full round trip through the rasterizer, relative paths.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "framesim/material/rasterize_shapes.hpp"
#include "scenefile/scene_test_util.hpp"
#include "support/paths.hpp"

namespace fs = framesim::scenefile;
using framesim::testing::minimal_scene;

namespace {
fs::Scene parse(const nlohmann::json& j) {
  return fs::parse_scene(j.dump(2), "dir/scene.json");
}
} // namespace

TEST(SceneGrid, DimsFromBoundsSurviveRoundOff) {
  auto j = minimal_scene();
  // 0.6 / 0.01 = 59.99999999999999 and 0.02 / 0.01 = 2: the guard must neither add nor drop a layer.
  j["grid"] = {{"voxel_size", 0.01}, {"bounds", {{"min", {0, 0, 0}}, {"max", {0.6, 0.02, 0.02}}}}};
  const auto scene = parse(j);
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(60, 2, 2));
  EXPECT_EQ(scene.grid.origin, Eigen::Vector3d::Zero());
  EXPECT_EQ(scene.grid.spacing, Eigen::Vector3d::Constant(0.01));
}

TEST(SceneGrid, PartialVoxelRoundsUpAndAnisotropicSpacing) {
  auto j = minimal_scene();
  j["grid"] = {{"voxel_size", {0.1, 0.2, 0.05}}, {"bounds", {{"min", {-1, 0, 0.5}}, {"max", {0.05, 1, 0.6}}}}};
  const auto scene = parse(j);
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(11, 5, 2)); // 1.05 / 0.1 = 10.5 → 11
  EXPECT_EQ(scene.grid.origin, Eigen::Vector3d(-1, 0, 0.5));
  EXPECT_EQ(scene.grid.spacing, Eigen::Vector3d(0.1, 0.2, 0.05));
}

TEST(SceneGrid, DimsAndOrigin) {
  auto j = minimal_scene();
  j["grid"] = {{"voxel_size", 0.1}, {"dims", {10, 5, 4}}, {"origin", {1, 2, 3}}};
  const auto scene = parse(j);
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(10, 5, 4));
  EXPECT_EQ(scene.grid.origin, Eigen::Vector3d(1, 2, 3));
  j["grid"].erase("origin");
  EXPECT_EQ(parse(j).grid.origin, Eigen::Vector3d::Zero());
}

TEST(SceneGrid, DefaultBoundsAreTheShapesBoundingBoxes) {
  auto j = minimal_scene();
  j["grid"] = {{"voxel_size", 0.1}};
  j["shapes"].push_back({{"type", "sphere"}, {"centre", {1.0, 0.25, 0.25}}, {"radius", 0.3}, {"material", "stiff"}});
  const auto scene = parse(j);
  EXPECT_TRUE(scene.grid.origin.isApprox(Eigen::Vector3d(0, -0.05, -0.05)));
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(13, 6, 6)); // [0, 1.3] x [-0.05, 0.55]²
}

TEST(SceneGrid, VoxelCountSizesCubicVoxels) {
  auto j = minimal_scene();
  // The box is 1 x 0.5 x 0.5 m³ = 0.25 m³; 2,000 voxels → h = cbrt(0.25 / 2000) = 0.05 m exactly: 20 x 10 x 10.
  j["grid"] = {{"voxel_count", 2000}, {"bounds", {{"min", {0, 0, 0}}, {"max", {1, 0.5, 0.5}}}}};
  auto scene = parse(j);
  EXPECT_EQ(scene.grid.dims, Eigen::Vector3i(20, 10, 10));
  EXPECT_NEAR(scene.grid.spacing.x(), 0.05, 1e-12);
  EXPECT_EQ(scene.grid.spacing.x(), scene.grid.spacing.y());
  EXPECT_EQ(scene.grid.spacing.x(), scene.grid.spacing.z());
  // Without bounds: the shapes' box plus the margin, never more voxels than asked, and close to it.
  j["grid"] = {{"voxel_count", 100000}, {"margin", 0.1}};
  j["shapes"].push_back({{"type", "sphere"}, {"centre", {1.0, 0.25, 0.25}}, {"radius", 0.3}, {"material", "stiff"}});
  scene = parse(j);
  EXPECT_LE(scene.grid.voxel_count(), 100000);
  EXPECT_GE(scene.grid.voxel_count(), 90000);
  EXPECT_TRUE(scene.grid.origin.isApprox(Eigen::Vector3d(-0.1, -0.15, -0.15)));
  const Eigen::Vector3d covered = scene.grid.origin + scene.grid.spacing.cwiseProduct(scene.grid.dims.cast<double>());
  EXPECT_TRUE((covered.array() >= Eigen::Array3d(1.4, 0.65, 0.65) - 1e-9).all()) << covered.transpose();
  // A thin plate: rounding each axis up matters; the count still holds.
  j = minimal_scene();
  j["grid"] = {{"voxel_count", 1000}, {"bounds", {{"min", {0, 0, 0}}, {"max", {1, 1, 0.01}}}}};
  scene = parse(j);
  EXPECT_LE(scene.grid.voxel_count(), 1000);
  EXPECT_GE(scene.grid.voxel_count(), 900);
  EXPECT_EQ(scene.grid.dims.z(), 1);
}

TEST(SceneGrid, VoxelCountErrors) {
  auto j = minimal_scene();
  j["grid"] = {{"voxel_count", 1000}, {"voxel_size", 0.1}};
  EXPECT_NE(framesim::testing::scene_error(j).find("either \"voxel_size\" or \"voxel_count\""), std::string::npos);
  j["grid"] = {{"voxel_count", 1000}, {"dims", {10, 10, 10}}};
  EXPECT_NE(framesim::testing::scene_error(j).find("with \"dims\" give \"voxel_size\""), std::string::npos);
  j["grid"] = {{"voxel_count", 0}};
  EXPECT_NE(framesim::testing::scene_error(j).find("/grid/voxel_count"), std::string::npos);
  j["grid"] = {{"voxel_count", 2.5}};
  EXPECT_NE(framesim::testing::scene_error(j).find("/grid/voxel_count"), std::string::npos);
  j["grid"] = nlohmann::json::object();
  EXPECT_NE(framesim::testing::scene_error(j).find("voxel_size"), std::string::npos);
}

TEST(SceneDefaults, FramesAndShapeFunctions) {
  auto j = minimal_scene();
  j.erase("frames");
  const auto scene = parse(j);
  EXPECT_EQ(scene.name, "scene");
  EXPECT_EQ(scene.placement.count, 8);
  EXPECT_EQ(scene.placement.method, framesim::placement::PlacementMethod::FARTHEST_POINT_LLOYD);
  EXPECT_EQ(scene.placement.metric, framesim::distance::Metric::COMPLIANCE);
  EXPECT_EQ(scene.placement.distance_method, framesim::distance::Method::DIJKSTRA);
  EXPECT_EQ(scene.placement.lloyd_iterations, 20);
  EXPECT_EQ(scene.placement.seed, 0u);
  EXPECT_TRUE(scene.user_frames.empty());
  EXPECT_EQ(scene.shape_functions.kind, framesim::shape_functions::ShapeFunctionKind::VORONOI);
  EXPECT_EQ(scene.shape_functions.influences, 4);
  EXPECT_EQ(scene.shape_functions.shepard_power, 2.0);
  EXPECT_EQ(scene.shape_functions.hat_radius, 0.0);
  EXPECT_EQ(scene.shape_functions.region_transition, 2.0);
  EXPECT_FALSE(scene.shape_functions.hessians);
  EXPECT_EQ(scene.materials[0].density, 1000.0);

  // The shape functions' metric and distance default to the frames' choices.
  j["frames"] = {{"metric", "euclidean"}, {"distance", "fast_marching"}};
  const auto euclidean = parse(j);
  EXPECT_EQ(euclidean.shape_functions.metric, framesim::distance::Metric::EUCLIDEAN);
  EXPECT_EQ(euclidean.shape_functions.distance_method, framesim::distance::Method::FAST_MARCHING);
}

TEST(SceneRoundTrip, FullSceneParsesAndRasterizes) {
  const char* text = R"({
    "name": "everything",
    "description": "every key once",
    "grid": { "voxel_size": 0.1, "bounds": { "min": [0, 0, 0], "max": [1, 0.5, 0.5] } },
    "materials": [
      { "name": "soft", "E": 1e4, "nu": 0.3, "rho": 900 },
      { "name": "stiff", "E": 1e7, "nu": 0.2 }
    ],
    "shapes": [
      { "type": "box", "name": "body", "min": [0, 0, 0], "max": [1, 0.5, 0.5], "material": "soft",
        "E": { "axis": "x", "start": 0.05, "end": 0.95, "start_value": 1e4, "end_value": 1e6, "interpolation": "log" },
        "nu": { "axis": "z", "start": 0, "end": 0.5, "start_value": 0.1, "end_value": 0.3 },
        "rho": 1200 },
      { "type": "sphere", "centre": [0.25, 0.25, 0.25], "radius": 0.1, "material": "stiff" },
      { "type": "cylinder", "a": [0.6, 0.1, 0.1], "b": [0.9, 0.4, 0.4], "radius": 0.08, "material": "stiff",
        "E": 2e7 }
    ],
    "frames": {
      "count": 3, "placement": "farthest_point", "metric": "euclidean", "lloyd_iterations": 5,
      "distance": "fast_marching", "seed": 42,
      "user": [
        { "name": "root", "region": { "min": [0, 0, 0], "max": [0.1, 0.5, 0.5] } },
        { "point": [0.95, 0.25, 0.25] }
      ]
    },
    "shape_functions": { "type": "hat", "influences": 6, "metric": "compliance", "distance": "dijkstra",
                         "shepard_power": 3, "hat_radius": 0.4, "hessians": true }
  })";
  const auto scene = fs::parse_scene(text, "dir/scene.json");
  EXPECT_EQ(scene.name, "everything");
  EXPECT_EQ(scene.file, std::filesystem::path("dir/scene.json"));
  EXPECT_EQ(scene.directory, std::filesystem::path("dir"));
  EXPECT_EQ(scene.raw.at("description"), "every key once");

  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[0].name, "soft");
  EXPECT_EQ(scene.materials[0].density, 900.0);
  EXPECT_EQ(scene.materials[1].youngs_modulus, 1e7);
  EXPECT_EQ(scene.materials[1].poisson_ratio, 0.2);
  EXPECT_EQ(scene.materials[1].density, 1000.0);

  ASSERT_EQ(scene.shapes.size(), 3u);
  EXPECT_EQ(scene.shapes[0].shape.type_name(), "box");
  EXPECT_EQ(scene.shapes[0].where, "dir/scene.json: /shapes/0");
  ASSERT_TRUE(scene.shapes[0].youngs_modulus.has_value());
  EXPECT_EQ(scene.shapes[0].youngs_modulus->interpolation(), framesim::material::Interpolation::LOG);
  EXPECT_EQ(scene.shapes[0].poisson_ratio->axis(), 2);
  EXPECT_TRUE(scene.shapes[0].density->is_constant());
  EXPECT_EQ(scene.shapes[1].shape.type_name(), "sphere");
  EXPECT_EQ(scene.shapes[1].material, 1);
  EXPECT_FALSE(scene.shapes[1].youngs_modulus.has_value());
  EXPECT_EQ(scene.shapes[2].shape.type_name(), "cylinder");

  EXPECT_EQ(scene.placement.count, 3);
  EXPECT_EQ(scene.placement.method, framesim::placement::PlacementMethod::FARTHEST_POINT);
  EXPECT_EQ(scene.placement.metric, framesim::distance::Metric::EUCLIDEAN);
  EXPECT_EQ(scene.placement.distance_method, framesim::distance::Method::FAST_MARCHING);
  EXPECT_EQ(scene.placement.lloyd_iterations, 5);
  EXPECT_EQ(scene.placement.seed, 42u);
  ASSERT_EQ(scene.user_frames.size(), 2u);
  EXPECT_EQ(scene.user_frames[0].name, "root");
  EXPECT_EQ(scene.user_frames[0].kind, framesim::placement::FrameSource::Kind::REGION);
  EXPECT_EQ(scene.user_frames[0].box.max(), Eigen::Vector3d(0.1, 0.5, 0.5));
  EXPECT_EQ(scene.user_frames[0].where, "dir/scene.json: /frames/user/0");
  EXPECT_EQ(scene.placement.where, "dir/scene.json: /frames");
  EXPECT_EQ(scene.user_frames[1].name, "user_1");
  EXPECT_EQ(scene.user_frames[1].kind, framesim::placement::FrameSource::Kind::POINT);
  EXPECT_EQ(scene.user_frames[1].point, Eigen::Vector3d(0.95, 0.25, 0.25));

  EXPECT_EQ(scene.shape_functions.kind, framesim::shape_functions::ShapeFunctionKind::HAT);
  EXPECT_EQ(scene.shape_functions.influences, 6);
  EXPECT_EQ(scene.shape_functions.metric, framesim::distance::Metric::COMPLIANCE);
  EXPECT_EQ(scene.shape_functions.distance_method, framesim::distance::Method::DIJKSTRA);
  EXPECT_EQ(scene.shape_functions.shepard_power, 3.0);
  EXPECT_EQ(scene.shape_functions.hat_radius, 0.4);
  EXPECT_TRUE(scene.shape_functions.hessians);

  // The rasterized image: fields at centres, the sphere and the cylinder override the body.
  const auto image = framesim::material::rasterize_shapes(scene.grid, scene.materials, scene.shapes);
  EXPECT_EQ(image.inside_count(), scene.grid.voxel_count());
  const auto at = [&](int i, int jj, int k) { return static_cast<std::size_t>(scene.grid.index({i, jj, k})); };
  EXPECT_EQ(image.label[at(2, 2, 2)], 1); // sphere centre voxel
  EXPECT_EQ(image.youngs_modulus[at(2, 2, 2)], 1e7);
  EXPECT_EQ(image.label[at(0, 0, 0)], 0);
  EXPECT_EQ(image.youngs_modulus[at(0, 0, 0)], 1e4); // log field at its start centre
  EXPECT_NEAR(image.youngs_modulus[at(9, 0, 4)], 1e6, 1e-6);
  EXPECT_NEAR(image.poisson_ratio[at(0, 0, 4)], 0.1 + 0.2 * 0.45 / 0.5, 1e-12);
  EXPECT_EQ(image.density[at(0, 0, 0)], 1200.0);
  EXPECT_EQ(image.label[at(7, 2, 2)], 1); // on the cylinder axis
  EXPECT_EQ(image.youngs_modulus[at(7, 2, 2)], 2e7);
  EXPECT_EQ(image.label_names, (std::vector<std::string>{"soft", "stiff"}));
}

TEST(SceneFile, LoadResolvesRelativePaths) {
  const auto dir = framesim::testing::fresh_temp_dir();
  const auto path = framesim::testing::write_file(dir / "sub" / "s.json", minimal_scene().dump(2));
  const auto scene = fs::load_scene(path);
  EXPECT_EQ(scene.file, path);
  EXPECT_EQ(scene.directory, dir / "sub");
  EXPECT_EQ(scene.name, "s");
  EXPECT_EQ(scene.resolve("assets/ct.nrrd"), dir / "sub" / "assets" / "ct.nrrd");
  EXPECT_EQ(scene.resolve("../up.obj"), dir / "up.obj");
  EXPECT_EQ(scene.resolve("/abs/file.obj"), std::filesystem::path("/abs/file.obj"));
}

TEST(SceneEnumNames, RoundTrip) {
  using namespace framesim;
  for (auto m : {distance::Metric::EUCLIDEAN, distance::Metric::COMPLIANCE}) {
    distance::Metric parsed{};
    ASSERT_TRUE(distance::parse_metric(distance::to_string(m), parsed));
    EXPECT_EQ(parsed, m);
  }
  for (auto m : {distance::Method::DIJKSTRA, distance::Method::FAST_MARCHING}) {
    distance::Method parsed{};
    ASSERT_TRUE(distance::parse_method(distance::to_string(m), parsed));
    EXPECT_EQ(parsed, m);
  }
  for (auto k : {shape_functions::ShapeFunctionKind::VORONOI, shape_functions::ShapeFunctionKind::SHEPARD,
                 shape_functions::ShapeFunctionKind::HAT, shape_functions::ShapeFunctionKind::HARMONIC,
                 shape_functions::ShapeFunctionKind::IMAGE}) {
    shape_functions::ShapeFunctionKind parsed{};
    ASSERT_TRUE(shape_functions::parse_shape_function_kind(shape_functions::to_string(k), parsed));
    EXPECT_EQ(parsed, k);
  }
  distance::Metric metric{};
  EXPECT_FALSE(distance::parse_metric("geodesic", metric));
  distance::Method method{};
  EXPECT_FALSE(distance::parse_method("bfs", method));
  shape_functions::ShapeFunctionKind kind{};
  EXPECT_FALSE(shape_functions::parse_shape_function_kind("biharmonic", kind));
}
