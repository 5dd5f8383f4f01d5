// One test per kind of bad scene input: each asserts the message names the file, the pointer and the value.
#include <filesystem>

#include <gtest/gtest.h>

#include "scenefile/scene_test_util.hpp"
#include "support/paths.hpp"

using framesim::testing::minimal_scene;
using framesim::testing::scene_error;

TEST(SceneErrors, MalformedJsonGivesLineAndColumn) {
  const std::string text = "{\n  \"grid\": {\n    \"voxel_size\": 0.1,,\n  }\n}\n";
  const std::string what = scene_error(text);
  EXPECT_HAS(what, "scene.json:3:23: malformed JSON");
  EXPECT_HAS(what, "unexpected ','");
}

TEST(SceneErrors, TruncatedJson) {
  const std::string what = scene_error(std::string("{\n  \"grid\": [1, 2"));
  EXPECT_HAS(what, "scene.json:2:");
  EXPECT_HAS(what, "malformed JSON");
}

TEST(SceneErrors, UnknownKeySuggestsClosest) {
  auto j = minimal_scene();
  j["frames"] = {{"cout", 3}};
  const std::string what = scene_error(j);
  EXPECT_HAS(what, "scene.json: unknown key /frames/cout; did you mean 'count'?");
}

TEST(SceneErrors, UnknownTopLevelAndNestedKeys) {
  auto j = minimal_scene();
  j["shape_function"] = nlohmann::json::object();
  EXPECT_HAS(scene_error(j), "unknown key /shape_function; did you mean 'shape_functions'?");

  j = minimal_scene();
  j["shapes"][0] = {{"type", "sphere"}, {"center", {0.5, 0.25, 0.25}}, {"radius", 0.2}, {"material", "soft"}};
  EXPECT_HAS(scene_error(j), "unknown key /shapes/0/center; did you mean 'centre'?");

  j = minimal_scene();
  j["grid"]["bounds"]["maximum"] = {1, 1, 1};
  EXPECT_HAS(scene_error(j), "unknown key /grid/bounds/maximum");

  j = minimal_scene();
  j["materials"][1]["poisson"] = 0.3;
  EXPECT_HAS(scene_error(j), "unknown key /materials/1/poisson");
}

TEST(SceneErrors, WrongTypeNamesPointerExpectedTypeAndValue) {
  auto j = minimal_scene();
  j["grid"]["voxel_size"] = "abc";
  const std::string what = scene_error(j);
  EXPECT_HAS(what, "scene.json: /grid/voxel_size = \"abc\"");
  EXPECT_HAS(what, "expected a number or an array of 3 numbers, got a string");

  j = minimal_scene();
  j["frames"]["count"] = 2.5;
  EXPECT_HAS(scene_error(j), "/frames/count = 2.5: expected an integer, got a number");

  j = minimal_scene();
  j["shapes"][0]["min"] = {0, 0};
  EXPECT_HAS(scene_error(j), "/shapes/0/min = [0,0]: expected an array of 3 numbers");

  j = minimal_scene();
  j["shape_functions"] = {{"hessians", "yes"}};
  EXPECT_HAS(scene_error(j), "/shape_functions/hessians = \"yes\": expected a boolean");

  j = minimal_scene();
  j["materials"] = {{"name", "soft"}};
  EXPECT_HAS(scene_error(j), "/materials = {\"name\":\"soft\"}: expected an array, got an object");
}

TEST(SceneErrors, OutOfRangeValues) {
  auto j = minimal_scene();
  j["materials"][1]["E"] = -5;
  EXPECT_HAS(scene_error(j), "scene.json: /materials/1/E = -5: Young's modulus must be > 0 and at most 1e20 Pa");
  // Beyond 1e20 Pa (a typo: its products overflow in the stiffness), found by the scene fuzzer as an internal error.
  j = minimal_scene();
  j["materials"][0]["E"] = 1e308;
  EXPECT_HAS(scene_error(j), "/materials/0/E = 1e+308: Young's modulus must be > 0 and at most 1e20 Pa");
  j = minimal_scene();
  j["materials"][0]["rho"] = 1e300;
  EXPECT_HAS(scene_error(j), "/materials/0/rho = 1e+300: density must be > 0 and at most 1e10 kg/m^3");

  j = minimal_scene();
  j["materials"][0]["nu"] = 0.5;
  EXPECT_HAS(scene_error(j), "/materials/0/nu = 0.5: Poisson's ratio must be in [0, 0.5)");

  j = minimal_scene();
  j["materials"][0]["rho"] = 0;
  EXPECT_HAS(scene_error(j), "/materials/0/rho = 0: density must be > 0");

  j = minimal_scene();
  j["shape_functions"] = {{"influences", 17}};
  EXPECT_HAS(scene_error(j), "/shape_functions/influences = 17: must be an integer in [1, 16]");

  j = minimal_scene();
  j["frames"]["count"] = -1;
  EXPECT_HAS(scene_error(j), "/frames/count = -1: must be an integer in [0, 100000]");

  j = minimal_scene();
  j["grid"]["voxel_size"] = {0.1, 0, 0.1};
  EXPECT_HAS(scene_error(j), "/grid/voxel_size = [0.1,0,0.1]: voxel_size must be > 0 m");

  j = minimal_scene();
  j["shapes"][0] = {{"type", "sphere"}, {"centre", {0.5, 0.25, 0.25}}, {"radius", -1}, {"material", "soft"}};
  EXPECT_HAS(scene_error(j), "/shapes/0/radius = -1: sphere radius must be > 0 m");

  j = minimal_scene();
  j["shapes"][0]["max"] = {1, 0, 0.5};
  EXPECT_HAS(scene_error(j), "/shapes/0/max = [1,0,0.5]: box max must exceed min");

  j = minimal_scene();
  j["shapes"][0]["E"] = 0;
  EXPECT_HAS(scene_error(j), "/shapes/0/E = 0: Young's modulus must be > 0 and at most 1e20 Pa");

  j = minimal_scene();
  j["shape_functions"] = {{"shepard_power", 0}};
  EXPECT_HAS(scene_error(j), "/shape_functions/shepard_power = 0: shepard_power must be > 0");
  j["shape_functions"] = {{"region_transition", -1}};
  EXPECT_HAS(scene_error(j), "/shape_functions/region_transition = -1: region_transition must be in 0 ... 1000 voxels");

  j = minimal_scene();
  j["frames"]["seed"] = -3;
  EXPECT_HAS(scene_error(j), "/frames/seed = -3: must be a non-negative integer");
}

TEST(SceneErrors, BadFieldObjects) {
  auto j = minimal_scene();
  j["shapes"][0]["E"] = {{"axis", "w"}, {"start", 0}, {"end", 1}, {"start_value", 1}, {"end_value", 2}};
  EXPECT_HAS(scene_error(j), "/shapes/0/E/axis = \"w\": unknown value; allowed: \"x\", \"y\", \"z\"");

  j = minimal_scene();
  j["shapes"][0]["E"] = {{"axis", "x"},      {"start", 0},     {"end", 1},
                         {"start_value", 0}, {"end_value", 2}, {"interpolation", "log"}};
  EXPECT_HAS(scene_error(j), "/shapes/0/E/start_value = 0: log interpolation needs start_value > 0");

  j = minimal_scene();
  j["shapes"][0]["E"] = {{"axis", "x"}, {"start", 0.5}, {"end", 0.5}, {"start_value", 1}, {"end_value", 2}};
  EXPECT_HAS(scene_error(j), "/shapes/0/E/end = 0.5: field end must differ from start");

  j = minimal_scene();
  j["shapes"][0]["nu"] = {{"axis", "x"}, {"start", 0}, {"end", 1}, {"start_value", 0.1}};
  EXPECT_HAS(scene_error(j), "/shapes/0/nu: missing required key 'end_value'");

  j = minimal_scene();
  j["shapes"][0]["rho"] = {{"axis", "x"},      {"start", 0},     {"end", 1},
                           {"start_value", 1}, {"end_value", 2}, {"interp", "log"}};
  EXPECT_HAS(scene_error(j), "unknown key /shapes/0/rho/interp");
}

TEST(SceneErrors, UnknownChoiceSuggestsClosest) {
  auto j = minimal_scene();
  j["shape_functions"] = {{"type", "voronio"}};
  const std::string what = scene_error(j);
  EXPECT_HAS(what, "/shape_functions/type = \"voronio\": unknown value; allowed: \"voronoi\", \"shepard\", \"hat\"");
  EXPECT_HAS(what, "did you mean 'voronoi'?");

  j = minimal_scene();
  j["frames"]["metric"] = "complience";
  EXPECT_HAS(scene_error(j), "did you mean 'compliance'?");

  j = minimal_scene();
  j["shapes"][0]["type"] = "cube";
  EXPECT_HAS(scene_error(j), "/shapes/0/type = \"cube\": unknown value");
}

TEST(SceneErrors, MissingRequiredKeys) {
  auto j = minimal_scene();
  j["materials"][0].erase("E");
  EXPECT_HAS(scene_error(j), "scene.json: /materials/0: missing required key 'E'");

  j = minimal_scene();
  j.erase("grid");
  EXPECT_HAS(scene_error(j), "scene.json: /: missing required key 'grid'");

  j = minimal_scene();
  j["grid"].erase("voxel_size");
  EXPECT_HAS(scene_error(j), "/grid: missing required key 'voxel_size'");

  j = minimal_scene();
  j["shapes"][0].erase("material");
  EXPECT_HAS(scene_error(j), "/shapes/0: missing required key 'material'");

  j = minimal_scene();
  j["frames"]["user"] = {{{"name", "root"}}};
  EXPECT_HAS(scene_error(j), "/frames/user/0: a user frame needs a \"point\"");
}

TEST(SceneErrors, UnknownMaterialSuggestsClosest) {
  auto j = minimal_scene();
  j["shapes"][0]["material"] = "stif";
  const std::string what = scene_error(j);
  EXPECT_HAS(what, "scene.json: /shapes/0/material = \"stif\": unknown material (materials: 'soft', 'stiff')");
  EXPECT_HAS(what, "did you mean 'stiff'?");
}

TEST(SceneErrors, DuplicateMaterialNames) {
  auto j = minimal_scene();
  j["materials"][1]["name"] = "soft";
  EXPECT_HAS(scene_error(j), "/materials/1/name = \"soft\": duplicate material name (also /materials/0/name)");
}

TEST(SceneErrors, DuplicateUserFrameNames) {
  auto j = minimal_scene();
  j["frames"]["user"] = {{{"name", "a"}, {"point", {0.1, 0.1, 0.1}}}, {{"name", "a"}, {"point", {0.9, 0.1, 0.1}}}};
  EXPECT_HAS(scene_error(j), "/frames/user/1/name = \"a\": duplicate frame name (also /frames/user/0/name)");
}

TEST(SceneErrors, MissingFile) {
  const auto path = framesim::testing::fresh_temp_dir() / "nowhere.json";
  try {
    (void)framesim::scenefile::load_scene(path);
    FAIL() << "load_scene accepted a missing file";
  } catch (const framesim::InputError& e) {
    EXPECT_HAS(e.what(), "cannot open scene file '" + path.string() + "': No such file");
  }
}

TEST(SceneErrors, DirectoryIsNotAFile) {
  const auto dir = framesim::testing::fresh_temp_dir();
  try {
    (void)framesim::scenefile::load_scene(dir);
    FAIL() << "load_scene accepted a directory";
  } catch (const framesim::InputError& e) {
    EXPECT_HAS(e.what(), "cannot open scene file");
    EXPECT_HAS(e.what(), "Is a directory");
    EXPECT_HAS(e.what(), dir.string());
  }
}

TEST(SceneErrors, EmptyShapesAndMaterials) {
  auto j = minimal_scene();
  j["shapes"] = nlohmann::json::array();
  EXPECT_HAS(scene_error(j), "scene.json: /shapes: the shapes list is empty");

  j = minimal_scene();
  j["materials"] = nlohmann::json::array();
  EXPECT_HAS(scene_error(j), "scene.json: /materials: the materials list is empty");
}

TEST(SceneErrors, NoFrames) {
  auto j = minimal_scene();
  j["frames"] = {{"count", 0}};
  EXPECT_HAS(scene_error(j), "scene.json: /frames: no frames");
}

TEST(SceneErrors, GridTooLarge) {
  auto j = minimal_scene();
  j["grid"] = {{"voxel_size", 0.001}, {"bounds", {{"min", {0, 0, 0}}, {"max", {1, 1, 1}}}}};
  const std::string what = scene_error(j);
  EXPECT_HAS(what, "scene.json: /grid: the grid has 1000x1000x1000 = 1000000000 voxels");
  EXPECT_HAS(what, "limit of 134217728 (512^3)");
}

TEST(SceneErrors, GridBoundsAndDimsTogether) {
  auto j = minimal_scene();
  j["grid"]["dims"] = {10, 5, 5};
  EXPECT_HAS(scene_error(j), "/grid: give either \"bounds\" or \"dims\"");

  j = minimal_scene();
  j["grid"] = {{"voxel_size", 0.1}, {"dims", {10, 0, 5}}};
  EXPECT_HAS(scene_error(j), "/grid/dims/1 = 0: must be an integer in [1, 1000000000]");
}

TEST(SceneErrors, UserFrameWithPointAndRegion) {
  auto j = minimal_scene();
  j["frames"]["user"] = {{{"point", {0.1, 0.1, 0.1}}, {"region", {{"min", {0, 0, 0}}, {"max", {1, 1, 1}}}}}};
  EXPECT_HAS(scene_error(j), "/frames/user/0: a user frame has either a \"point\" or a \"region\", not both");
}

TEST(SceneErrors, FileNameAppearsWithRealPath) {
  const auto dir = framesim::testing::fresh_temp_dir();
  auto j = minimal_scene();
  j["materials"][0]["E"] = "hard";
  const auto path = framesim::testing::write_file(dir / "bad.json", j.dump(2));
  try {
    (void)framesim::scenefile::load_scene(path);
    FAIL() << "load_scene accepted a bad scene";
  } catch (const framesim::InputError& e) {
    EXPECT_HAS(e.what(), path.string() + ": /materials/0/E = \"hard\": expected a number, got a string");
  }
}

TEST(SceneErrors, DuplicateKeys) {
  const std::string text = R"({
    "grid": { "voxel_size": 0.1, "bounds": { "min": [0, 0, 0], "max": [1, 0.5, 0.5] } },
    "materials": [ { "name": "soft", "E": 1e4, "nu": 0.3 }, { "name": "b", "E": 1e6, "nu": 0.3, "E": 5 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0], "max": [1, 0.5, 0.5], "material": "soft" } ]
  })";
  EXPECT_HAS(scene_error(text), "scene.json: duplicate key /materials/1/E");

  const std::string nested =
      R"({"frames": {"user": [{"point": [0, 0, 0]}, {"point": [1, 1, 1], "name": "a", "name": "b"}]}})";
  EXPECT_HAS(scene_error(nested), "scene.json: duplicate key /frames/user/1/name");
}
