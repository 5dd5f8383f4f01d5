// Command-line overrides (`framesim run --set key=value`): apply_override on documents, and load_scene with
// overrides (errors name the file, line numbers stay those of the file).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/scenefile/scene_overrides.hpp"
#include "scenefile/scene_test_util.hpp"
#include "support/paths.hpp"

namespace fs = framesim::scenefile;
using framesim::testing::minimal_scene;
using nlohmann::json;

namespace {

/// The InputError message of apply_override(document, assignment); fails the test if none.
std::string override_error(json document, const std::string& assignment) {
  try {
    fs::apply_override(document, assignment);
  } catch (const framesim::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "apply_override accepted " << assignment << ", giving " << document.dump();
  return {};
}

json applied(json document, const std::string& assignment) {
  fs::apply_override(document, assignment);
  return document;
}

/// The InputError message of load_scene(path, overrides); fails the test if none.
std::string load_error(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  try {
    (void)fs::load_scene(path, overrides);
  } catch (const framesim::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "load_scene accepted " << path;
  return {};
}

} // namespace

TEST(SceneOverrides, ReplacesNestedValuesWithParsedJson) {
  const json doc = {{"frames", {{"count", 8}}}, {"analysis", {{"type", "static"}}}};
  EXPECT_EQ(applied(doc, "frames.count=4")["frames"]["count"], 4);
  EXPECT_EQ(applied(doc, "frames.count=4.5")["frames"]["count"], 4.5);
  EXPECT_EQ(applied(doc, "analysis.type=\"dynamic\"")["analysis"]["type"], "dynamic");
  EXPECT_EQ(applied(doc, "elasticity.project_psd=false")["elasticity"]["project_psd"], false);
  EXPECT_EQ(applied(doc, "loads=[]")["loads"], json::array());
  EXPECT_EQ(applied(doc, "frames={\"count\":2}")["frames"], (json{{"count", 2}}));
  EXPECT_EQ(applied(doc, "x=null")["x"], nullptr);
  // The other members are kept.
  const json changed = applied(doc, "frames.seed=3");
  EXPECT_EQ(changed["frames"]["count"], 8);
  EXPECT_EQ(changed["frames"]["seed"], 3);
  EXPECT_EQ(changed["analysis"], doc["analysis"]);
}

TEST(SceneOverrides, NotJsonIsAString) {
  const json doc = json::object();
  EXPECT_EQ(applied(doc, "elasticity.law=linear")["elasticity"]["law"], "linear");
  EXPECT_EQ(applied(doc, "name=my scene")["name"], "my scene");
  EXPECT_EQ(applied(doc, "name=")["name"], "") << "an empty value is the empty string";
  EXPECT_EQ(applied(doc, "name=\"3\"")["name"], "3") << "quoted: a string even when it looks like a number";
  EXPECT_EQ(applied(doc, "name=3")["name"], 3);
  EXPECT_EQ(applied(doc, "expr=a=b")["expr"], "a=b") << "the key ends at the first '='";
  EXPECT_EQ(applied(doc, "v=[1, 2")["v"], "[1, 2") << "malformed JSON is taken as text";
  EXPECT_EQ(applied(doc, "v=1e999")["v"], "1e999") << "not a finite number: text, which the scene reader rejects";
}

TEST(SceneOverrides, CreatesMissingObjectKeys) {
  const json doc = {{"grid", {{"voxel_size", 0.1}}}};
  const json out = applied(doc, "analysis.damping.mass=0.5");
  EXPECT_EQ(out["analysis"], (json{{"damping", {{"mass", 0.5}}}}));
  EXPECT_EQ(out["grid"]["voxel_size"], 0.1);
  // A null value counts as missing, and so does a null document.
  EXPECT_EQ(applied(json{{"a", nullptr}}, "a.b=1"), (json{{"a", {{"b", 1}}}}));
  EXPECT_EQ(applied(json(), "a=1"), (json{{"a", 1}}));
  // Digits select a member of an object (they only index arrays).
  EXPECT_EQ(applied(json::object(), "a.0=1"), (json{{"a", {{"0", 1}}}}));
}

TEST(SceneOverrides, IntegerComponentsIndexArrays) {
  const json doc = json::parse(R"({"loads": [{"type": "gravity", "acceleration": [0, 0, -9.81]},
                                              {"type": "point_force", "force": [1, 0, 0]}]})");
  EXPECT_EQ(applied(doc, "loads.1.force.0=5")["loads"][1]["force"], (json{5, 0, 0}));
  EXPECT_EQ(applied(doc, "loads.0.acceleration=[0,-1,0]")["loads"][0]["acceleration"], (json{0, -1, 0}));
  EXPECT_EQ(applied(doc, "loads.0.ramp=2")["loads"][0]["ramp"], 2);
  EXPECT_EQ(applied(doc, "loads.1={\"type\":\"gravity\"}")["loads"][1], (json{{"type", "gravity"}}));
}

TEST(SceneOverrides, Errors) {
  const json doc = json::parse(R"({"frames": {"count": 8}, "loads": [{"type": "gravity"}], "empty": []})");
  EXPECT_HAS(override_error(doc, "frames.count"), "override 'frames.count': expected key=value");
  EXPECT_HAS(override_error(doc, "=3"), "override '=3': the key before '=' is empty");
  EXPECT_HAS(override_error(doc, "frames..count=3"), "override 'frames..count=3': empty component in the key");
  EXPECT_HAS(override_error(doc, "frames.=3"), "empty component in the key 'frames.'");
  EXPECT_HAS(override_error(doc, ".frames=3"), "empty component");
  EXPECT_HAS(override_error(doc, "loads.1.type=force"),
             "override 'loads.1.type=force': index 1 is out of range: /loads is an array of 1 element");
  EXPECT_HAS(override_error(doc, "empty.0=1"), "index 0 is out of range: /empty is an array of 0 elements");
  EXPECT_HAS(override_error(doc, "loads.first.type=force"),
             "override 'loads.first.type=force': 'first' is not an index, and /loads is an array of 1 element");
  EXPECT_HAS(override_error(doc, "loads.-1=3"), "'-1' is not an index");
  EXPECT_HAS(override_error(doc, "frames.count.value=3"),
             "override 'frames.count.value=3': /frames/count is a number (8), so it has no member 'value'");
  EXPECT_HAS(override_error(doc, "loads.0.type.x=1"),
             "/loads/0/type is a string (\"gravity\"), so it has no member 'x'");
}

TEST(SceneOverrides, PointersInErrorsEscapeTildeAndSlash) {
  // RFC 6901: '~' is written ~0 and '/' ~1 inside a reference token.
  const json doc = json::parse(R"({"a/b": {"c~d": 5}})");
  EXPECT_HAS(override_error(doc, "a/b.c~d.e=1"), "/a~1b/c~0d is a number (5), so it has no member 'e'");
}

TEST(SceneOverrides, LoadSceneAppliesThemInOrderBeforeParsing) {
  const auto dir = framesim::testing::fresh_temp_dir();
  json j = minimal_scene();
  j["analysis"] = {{"type", "static"}, {"steps", 2}};
  const auto path = framesim::testing::write_file(dir / "s.json", j.dump(2));

  const std::vector<std::string> overrides{"analysis.steps=5", "frames.count=3", "analysis.steps=7",
                                           "elasticity.law=linear", "boundary_conditions=[]"};
  const auto scene = fs::load_scene(path, overrides);
  EXPECT_EQ(scene.simulation.analysis.steps, 7) << "the last override of a key wins";
  EXPECT_EQ(scene.placement.count, 3);
  EXPECT_EQ(scene.simulation.elasticity.law, framesim::constitutive::LawKind::LINEAR);
  EXPECT_EQ(scene.raw["frames"]["count"], 3) << "Scene::raw is the document as overridden";
  EXPECT_EQ(scene.file, path);

  // No overrides: the same as load_scene(path).
  EXPECT_EQ(fs::load_scene(path, std::vector<std::string>{}).simulation.analysis.steps, 2);
}

TEST(SceneOverrides, LoadSceneErrorsNameTheFile) {
  const auto dir = framesim::testing::fresh_temp_dir();
  const auto path = framesim::testing::write_file(dir / "s.json", minimal_scene().dump(2));
  const std::string file = path.string();

  // A malformed override.
  EXPECT_HAS(load_error(path, {"frames.count=2", "frames.count.x=1"}),
             file + ": override 'frames.count.x=1': /frames/count is a number (2)");
  // A bad value from an override: the file and pointer, and the overrides that were applied.
  EXPECT_HAS(load_error(path, {"frames.count=-1"}),
             file + ": /frames/count = -1: must be an integer in [0, 100000] (with --set frames.count=-1)");
  EXPECT_HAS(load_error(path, {"analysis.stesp=3", "name=x"}),
             file + ": unknown key /analysis/stesp; did you mean 'steps'?");
  EXPECT_HAS(load_error(path, {"analysis.stesp=3", "name=x"}), "(with --set analysis.stesp=3, name=x)");
  // Malformed JSON is reported by line and column of the file, before any override.
  const auto broken =
      framesim::testing::write_file(dir / "broken.json", "{\n  \"grid\": {\n    \"voxel_size\": 0.1,,\n");
  EXPECT_HAS(load_error(broken, {"frames.count=2"}), broken.string() + ":3:23: malformed JSON");
  // A missing file.
  EXPECT_HAS(load_error(dir / "missing.json", {"frames.count=2"}), "cannot open scene file");
}
