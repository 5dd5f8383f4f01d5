// /loads and /boundary_conditions of a scene: every type with its keys and units, the frames that region
// conditions add or reuse, and every kind of bad input.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/pipeline/precompute.hpp"

#include "simulation/mechanics_test_util.hpp"

namespace fs = framesim::scenefile;
using framesim::testing::LEFT_END;
using framesim::testing::minimal_scene;
using framesim::testing::region;
using framesim::testing::RIGHT_END;
using framesim::testing::scene_error;
using framesim::testing::with;
using nlohmann::json;

namespace {
fs::Scene parse(const json& j) {
  return framesim::testing::parse_scene_json(j);
}
} // namespace

// ---------------------------------------------------------------------------------------------------------------
// loads

TEST(MechanicsLoads, EveryTypeWithItsKeysAndUnits) {
  const json loads = json::array({
      {{"type", "gravity"}, {"acceleration", {0, 0, -9.81}}},
      {{"type", "force"},
       {"name", "push"},
       {"region", RIGHT_END},
       {"force", {1, 2, 3}},
       {"distribute", "mass"},
       {"ramp", 0.5}},
      {{"type", "traction"}, {"region", RIGHT_END}, {"face", "-y"}, {"traction", {0, 100, 0}}},
      {{"type", "point_force"}, {"point", {1, 0.25, 0.25}}, {"force", {0, -1, 0}}},
      {{"type", "spring"}, {"point", {1, 0.5, 0.5}}, {"target", {1.1, 0.5, 0.5}}, {"stiffness", 250}},
  });
  const auto s = parse(with("loads", loads)).simulation;
  ASSERT_EQ(s.loads.size(), 5u);

  const auto& gravity = s.loads[0];
  EXPECT_EQ(gravity.kind, fs::LoadSpec::Kind::GRAVITY);
  EXPECT_EQ(gravity.name, "load_0");
  EXPECT_EQ(gravity.vector, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_EQ(gravity.ramp.duration, 0.0);
  EXPECT_EQ(gravity.where, "scene.json: /loads/0");

  const auto& force = s.loads[1];
  EXPECT_EQ(force.kind, fs::LoadSpec::Kind::REGION_FORCE);
  EXPECT_EQ(force.name, "push");
  EXPECT_EQ(force.box.min(), Eigen::Vector3d(0.9, 0, 0));
  EXPECT_EQ(force.box.max(), Eigen::Vector3d(1, 0.5, 0.5));
  EXPECT_EQ(force.vector, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(force.distribution, fs::LoadSpec::Distribution::MASS);
  EXPECT_EQ(force.ramp.duration, 0.5);
  EXPECT_EQ(force.ramp.factor(0.25), 0.5);

  const auto& traction = s.loads[2];
  EXPECT_EQ(traction.kind, fs::LoadSpec::Kind::TRACTION);
  EXPECT_EQ(traction.face_axis, 1);
  EXPECT_EQ(traction.face_sign, -1);
  EXPECT_EQ(traction.vector, Eigen::Vector3d(0, 100, 0));

  const auto& point = s.loads[3];
  EXPECT_EQ(point.kind, fs::LoadSpec::Kind::POINT_FORCE);
  EXPECT_EQ(point.point, Eigen::Vector3d(1, 0.25, 0.25));
  EXPECT_EQ(point.vector, Eigen::Vector3d(0, -1, 0));

  const auto& spring = s.loads[4];
  EXPECT_EQ(spring.kind, fs::LoadSpec::Kind::SPRING);
  EXPECT_EQ(spring.point, Eigen::Vector3d(1, 0.5, 0.5));
  EXPECT_EQ(spring.target, Eigen::Vector3d(1.1, 0.5, 0.5));
  EXPECT_EQ(spring.stiffness, 250.0);
}

TEST(MechanicsLoads, DefaultDistributionAndEveryFace) {
  const json force = {{"type", "force"}, {"region", RIGHT_END}, {"force", {1, 0, 0}}};
  EXPECT_EQ(parse(with("loads", {force})).simulation.loads[0].distribution, fs::LoadSpec::Distribution::VOLUME);
  const char* faces[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int f = 0; f < 6; ++f) {
    const json traction = {{"type", "traction"}, {"region", RIGHT_END}, {"face", faces[f]}, {"traction", {0, 0, 1}}};
    const fs::LoadSpec load = parse(with("loads", {traction})).simulation.loads[0]; // a copy: the scene is a temporary
    EXPECT_EQ(load.face_axis, f / 2) << faces[f];
    EXPECT_EQ(load.face_sign, f % 2 == 0 ? 1 : -1) << faces[f];
  }
}

TEST(MechanicsLoads, Errors) {
  const json gravity = {{"type", "gravity"}, {"acceleration", {0, 0, -9.81}}};
  // Keys depend on the type: "force" is unknown for gravity.
  json bad = gravity;
  bad["force"] = {0, 0, 1};
  EXPECT_HAS(scene_error(with("loads", {bad})),
             "scene.json: unknown key /loads/0/force (allowed keys: type, name, ramp, acceleration)");
  bad = gravity;
  bad["acceleraton"] = {0, 0, 1};
  EXPECT_HAS(scene_error(with("loads", {bad})), "unknown key /loads/0/acceleraton; did you mean 'acceleration'?");
  bad = gravity;
  bad["type"] = "gravty";
  EXPECT_HAS(scene_error(with("loads", {bad})),
             "/loads/0/type = \"gravty\": unknown value; allowed: \"gravity\", \"force\", \"traction\", "
             "\"point_force\", \"spring\"; did you mean 'gravity'?");
  EXPECT_HAS(scene_error(with("loads", {{{"acceleration", {0, 0, 1}}}})), "/loads/0: missing required key 'type'");
  EXPECT_HAS(scene_error(with("loads", {{{"type", "gravity"}}})), "/loads/0: missing required key 'acceleration'");
  EXPECT_HAS(scene_error(with("loads", json{{"type", "gravity"}})), "/loads = {");
  EXPECT_HAS(scene_error(with("loads", {3})), "/loads/0 = 3: expected an object");
  // Wrong types, out of range, non-finite.
  bad = gravity;
  bad["acceleration"] = {0, 0};
  EXPECT_HAS(scene_error(with("loads", {bad})), "/loads/0/acceleration = [0,0]: expected an array of 3 numbers");
  // JSON has no inf or NaN; a literal too large for a double is the only way to write one.
  std::string text = with("loads", {gravity}).dump();
  text.replace(text.find("-9.81"), 5, "-1e999");
  EXPECT_HAS(scene_error(text), "scene.json: malformed JSON: number overflow parsing '-1e999'");
  bad = gravity;
  bad["ramp"] = -1;
  EXPECT_HAS(scene_error(with("loads", {bad})), "/loads/0/ramp = -1: ramp must be >= 0 s");
  const json spring = {{"type", "spring"}, {"point", {0, 0, 0}}, {"target", {1, 0, 0}}, {"stiffness", -5}};
  EXPECT_HAS(scene_error(with("loads", {spring})), "/loads/0/stiffness = -5: spring stiffness must be >= 0 N/m");
  const json traction = {{"type", "traction"}, {"region", RIGHT_END}, {"face", "x"}, {"traction", {0, 0, 1}}};
  EXPECT_HAS(scene_error(with("loads", {traction})), "/loads/0/face = \"x\": unknown value; allowed: \"+x\"");
  const json force = {{"type", "force"}, {"region", region({1, 0, 0}, {0.9, 1, 1})}, {"force", {1, 0, 0}}};
  EXPECT_HAS(scene_error(with("loads", {force})), "/loads/0/region/max = [0.9,1.0,1.0]: region max must be >= min");
  json distribute = force;
  distribute["region"] = RIGHT_END;
  distribute["distribute"] = "area";
  EXPECT_HAS(scene_error(with("loads", {distribute})), "/loads/0/distribute = \"area\": unknown value");
  // Duplicate names, explicit or defaulted.
  json a = gravity;
  a["name"] = "g";
  EXPECT_HAS(scene_error(with("loads", {a, a})), "/loads/1/name = \"g\": duplicate name \"g\" (also /loads/0)");
  a["name"] = "load_1";
  EXPECT_HAS(scene_error(with("loads", {a, gravity})), "/loads/1 = {");
  EXPECT_HAS(scene_error(with("loads", {a, gravity})), "duplicate name \"load_1\" (also /loads/0)");
  a["name"] = "";
  EXPECT_HAS(scene_error(with("loads", {a})), "/loads/0/name = \"\": name must not be empty");
}

// ---------------------------------------------------------------------------------------------------------------
// boundary conditions

TEST(MechanicsBoundaryConditions, ClampAddsAFrameOnItsRegion) {
  const auto scene = parse(with("boundary_conditions", {{{"type", "clamp"}, {"name", "root"}, {"region", LEFT_END}}}));
  ASSERT_EQ(scene.simulation.boundary_conditions.size(), 1u);
  const auto& bc = scene.simulation.boundary_conditions[0];
  EXPECT_EQ(bc.kind, fs::BoundaryConditionSpec::Kind::REGION);
  EXPECT_EQ(bc.name, "root");
  EXPECT_EQ(bc.method, fs::ConstraintMethod::FRAME);
  EXPECT_EQ(bc.frame, "root_frame");
  EXPECT_EQ(bc.translation, Eigen::Vector3d::Zero());
  EXPECT_EQ(bc.angle, 0.0);
  EXPECT_EQ(bc.where, "scene.json: /boundary_conditions/0");
  const Eigen::Vector3d p(0.05, 0.2, 0.3);
  EXPECT_EQ(bc.position(p, 1.0), p);

  ASSERT_EQ(scene.user_frames.size(), 1u);
  const auto& frame = scene.user_frames[0];
  EXPECT_EQ(frame.name, "root_frame");
  EXPECT_EQ(frame.kind, framesim::placement::FrameSource::Kind::REGION);
  EXPECT_EQ(frame.box.min(), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(frame.box.max(), Eigen::Vector3d(0.1, 0.5, 0.5));
  EXPECT_EQ(frame.where, "scene.json: /boundary_conditions/0");
}

TEST(MechanicsBoundaryConditions, ReusesAUserFrameOnTheSameRegion) {
  json j = minimal_scene();
  // 0.1 written as 0.30000000000000004 − 0.2: equal to 1e-12, not bit for bit.
  j["frames"]["user"] = {{{"name", "left"}, {"region", region({0, 0, 0}, {0.30000000000000004 - 0.2, 0.5, 0.5})}},
                         {{"name", "tip"}, {"point", {1, 0.25, 0.25}}}};
  j["boundary_conditions"] = {{{"type", "clamp"}, {"region", LEFT_END}},
                              {{"type", "clamp"}, {"region", RIGHT_END}, {"method", "penalty"}, {"penalty", 1e6}}};
  const auto scene = parse(j);
  ASSERT_EQ(scene.user_frames.size(), 2u) << "no frame added: the left end reuses 'left', the right end is a penalty";
  const auto& bcs = scene.simulation.boundary_conditions;
  EXPECT_EQ(bcs[0].name, "bc_0");
  EXPECT_EQ(bcs[0].frame, "left");
  EXPECT_EQ(bcs[1].method, fs::ConstraintMethod::PENALTY);
  EXPECT_EQ(bcs[1].penalty, 1e6);
  EXPECT_TRUE(bcs[1].frame.empty());

  // A box that differs but selects the same voxel centres (drawn past the object's side and end: x = 0.05 m is
  // still the only centre in it) holds the same voxels: it reuses 'left'.
  j["boundary_conditions"] = {{{"type", "clamp"}, {"region", region({-1, -1, 0}, {0.1 + 1e-9, 0.5, 2})}}};
  const auto wider = parse(j);
  ASSERT_EQ(wider.user_frames.size(), 2u);
  EXPECT_EQ(wider.simulation.boundary_conditions[0].frame, "left");

  // A region of other voxels gets its own frame.
  j["boundary_conditions"] = {{{"type", "clamp"}, {"region", region({0.2, 0, 0}, {0.3, 0.5, 0.5})}}};
  const auto other = parse(j);
  ASSERT_EQ(other.user_frames.size(), 3u);
  EXPECT_EQ(other.user_frames[2].name, "bc_0_frame");
  EXPECT_EQ(other.simulation.boundary_conditions[0].frame, "bc_0_frame");
}

// Two region frames on shared voxels would each hold them rigidly: an error naming both and a voxel, when the frames
// are placed.
TEST(MechanicsBoundaryConditions, OverlappingRegionFramesAreAnError) {
  json j = minimal_scene();
  j["frames"]["user"] = {{{"name", "left"}, {"region", region({0, 0, 0}, {0.2, 0.5, 0.5})}}};
  j["boundary_conditions"] = {{{"type", "clamp"}, {"name", "root"}, {"region", region({0.1, 0, 0}, {0.3, 0.5, 0.5})}}};
  const auto scene = parse(j);
  try {
    (void)framesim::pipeline::precompute(scene);
    FAIL() << "overlapping regions accepted";
  } catch (const framesim::InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("/boundary_conditions/0"), std::string::npos) << message;
    EXPECT_NE(message.find("'root_frame' overlaps that of frame 'left'"), std::string::npos) << message;
  }
}

TEST(MechanicsBoundaryConditions, MotionWithTranslationRotationAndRamp) {
  const json motion = {{"type", "motion"},
                       {"name", "twist"},
                       {"region", RIGHT_END},
                       {"translation", {0.1, 0, 0}},
                       {"rotation", {{"axis", {2, 0, 0}}, {"origin", {1, 0.25, 0.25}}, {"angle", 90}}},
                       {"ramp", 2}};
  const auto scene = parse(with("boundary_conditions", {motion}));
  const auto& bc = scene.simulation.boundary_conditions[0];
  EXPECT_EQ(bc.frame, "twist_frame");
  EXPECT_EQ(bc.translation, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(bc.axis, Eigen::Vector3d(1, 0, 0)) << "the axis is normalised";
  EXPECT_EQ(bc.origin, Eigen::Vector3d(1, 0.25, 0.25));
  EXPECT_DOUBLE_EQ(bc.angle, std::numbers::pi / 2) << "degrees in the file, radians in the spec";
  EXPECT_EQ(bc.ramp.duration, 2.0);
  // At full ramp (t >= 2 s) the point (1, 0.25, 0.5) turns a quarter about x through the origin, then moves.
  const Eigen::Vector3d moved = bc.position(Eigen::Vector3d(1, 0.25, 0.5), 2.0);
  EXPECT_NEAR((moved - Eigen::Vector3d(1.1, 0.0, 0.25)).norm(), 0.0, 1e-15);
  // Half way through the ramp: half the angle.
  EXPECT_NEAR(std::acos(bc.rotation(1.0)(1, 1)), std::numbers::pi / 4, 1e-15);

  // The rotation origin defaults to the centre of the region.
  json no_origin = motion;
  no_origin["rotation"].erase("origin");
  const fs::BoundaryConditionSpec centred = // a copy: the scene is a temporary
      parse(with("boundary_conditions", {no_origin})).simulation.boundary_conditions[0];
  EXPECT_EQ(centred.origin, Eigen::Vector3d(0.95, 0.25, 0.25));
}

TEST(MechanicsBoundaryConditions, FixedFramesNameUserFramesAndAutomaticFrames) {
  json j = minimal_scene();
  j["frames"]["user"] = {{{"name", "tip"}, {"point", {1, 0.25, 0.25}}}, {{"name", "mid"}, {"point", {0.5, 0.2, 0.2}}}};
  j["boundary_conditions"] = {{{"type", "fixed_frames"}, {"name", "hold"}, {"frames", {"tip", "auto_0", "auto_12"}}},
                              {{"type", "clamp"}, {"name", "left"}, {"region", LEFT_END}},
                              {{"type", "fixed_frames"}, {"frames", {"mid"}}}};
  const auto scene = parse(j);
  const auto& bcs = scene.simulation.boundary_conditions;
  EXPECT_EQ(bcs[0].kind, fs::BoundaryConditionSpec::Kind::FIXED_FRAMES);
  EXPECT_EQ(bcs[0].name, "hold");
  EXPECT_EQ(bcs[0].frames, (std::vector<std::string>{"tip", "auto_0", "auto_12"}));
  EXPECT_EQ(bcs[0].where, "scene.json: /boundary_conditions/0");
  EXPECT_EQ(bcs[1].frame, "left_frame");
  EXPECT_EQ(bcs[2].name, "bc_2");
  EXPECT_EQ(bcs[2].frames, std::vector<std::string>{"mid"});
  EXPECT_EQ(scene.user_frames.size(), 3u);
}

TEST(MechanicsBoundaryConditions, Errors) {
  const json clamp = {{"type", "clamp"}, {"region", LEFT_END}};
  json j = minimal_scene();
  j["frames"]["user"] = {{{"name", "root"}, {"point", {0, 0.25, 0.25}}}, {{"name", "tip"}, {"point", {1, 0.2, 0.2}}}};

  // Unknown frame name, with the user frames and a suggestion.
  j["boundary_conditions"] = {{{"type", "fixed_frames"}, {"frames", json::array({"root", "tipp"})}}};
  EXPECT_HAS(scene_error(j), "scene.json: /boundary_conditions/0/frames/1 = \"tipp\": unknown frame (user frames: "
                             "'root', 'tip'; automatic frames are named auto_0, auto_1, ...); did you mean 'tip'?");
  j["boundary_conditions"] = {{{"type", "fixed_frames"}, {"frames", {"auto_x"}}}};
  EXPECT_HAS(scene_error(j), "/boundary_conditions/0/frames/0 = \"auto_x\": unknown frame");
  j["boundary_conditions"] = {{{"type", "fixed_frames"}, {"frames", {"auto_01"}}}};
  EXPECT_HAS(scene_error(j), "/boundary_conditions/0/frames/0 = \"auto_01\": unknown frame");
  j["boundary_conditions"] = {{{"type", "fixed_frames"}, {"frames", json::array()}}};
  EXPECT_HAS(scene_error(j), "/boundary_conditions/0/frames = []: the frames list is empty");
  j["boundary_conditions"] = {{{"type", "fixed_frames"}, {"frames", {1}}}};
  EXPECT_HAS(scene_error(j), "/boundary_conditions/0/frames/0 = 1: expected a string");
  EXPECT_HAS(scene_error(with("boundary_conditions", {{{"type", "fixed_frames"}, {"frames", {"a"}}}})),
             "unknown frame (user frames: none;");

  // A frame held twice: two clamps of one region, a fixed frame that a clamp also holds, a name listed twice.
  j["boundary_conditions"] = {clamp, clamp};
  EXPECT_HAS(scene_error(j), "/boundary_conditions/1/region = {");
  EXPECT_HAS(scene_error(j), "frame \"bc_0_frame\" is already held by /boundary_conditions/0/region");
  j["boundary_conditions"] = {clamp, {{"type", "fixed_frames"}, {"frames", {"bc_0_frame"}}}};
  EXPECT_HAS(scene_error(j), "/boundary_conditions/1/frames/0 = \"bc_0_frame\": frame \"bc_0_frame\" is already held");
  j["boundary_conditions"] = {{{"type", "fixed_frames"}, {"frames", json::array({"root", "root"})}}};
  EXPECT_HAS(scene_error(j), "/boundary_conditions/0/frames/1 = \"root\": frame \"root\" is already held by "
                             "/boundary_conditions/0/frames/0");
  // Penalty clamps hold no frame, so two on one region are fine.
  const json penalty = {{"type", "clamp"}, {"region", LEFT_END}, {"method", "penalty"}};
  j["boundary_conditions"] = {penalty, penalty};
  EXPECT_EQ(parse(j).simulation.boundary_conditions.size(), 2u);

  // The frame a condition would add is named like a user frame on another region.
  json clash = minimal_scene();
  clash["frames"]["user"] = {{{"name", "bc_0_frame"}, {"region", RIGHT_END}}};
  clash["boundary_conditions"] = {clamp};
  EXPECT_HAS(scene_error(clash), "/boundary_conditions/0/region: this condition needs a frame on its region and "
                                 "would name it \"bc_0_frame\", but a user frame of that name has another region "
                                 "(scene.json: /frames/user/0)");

  // Duplicate names.
  json named = clamp;
  named["name"] = "c";
  json named2 = named;
  named2["region"] = RIGHT_END;
  EXPECT_HAS(scene_error(with("boundary_conditions", {named, named2})),
             "/boundary_conditions/1/name = \"c\": duplicate name \"c\" (also /boundary_conditions/0)");

  // Keys by type.
  json bad = clamp;
  bad["translation"] = {1, 0, 0};
  EXPECT_HAS(scene_error(with("boundary_conditions", {bad})),
             "unknown key /boundary_conditions/0/translation (allowed keys: type, name, region, method, penalty)");
  bad = clamp;
  bad["regoin"] = LEFT_END;
  EXPECT_HAS(scene_error(with("boundary_conditions", {bad})),
             "unknown key /boundary_conditions/0/regoin; did you mean 'region'?");
  EXPECT_HAS(scene_error(with("boundary_conditions", {{{"type", "fixed_frames"}, {"frames", {"a"}}, {"region", 1}}})),
             "unknown key /boundary_conditions/0/region (allowed keys: type, name, frames)");
  EXPECT_HAS(scene_error(with("boundary_conditions", {{{"type", "fix"}}})),
             "/boundary_conditions/0/type = \"fix\": unknown value; allowed: \"fixed_frames\", \"clamp\", \"motion\"");
  EXPECT_HAS(scene_error(with("boundary_conditions", {{{"type", "clamp"}}})),
             "/boundary_conditions/0: missing required key 'region'");

  // Methods and penalties.
  bad = clamp;
  bad["method"] = "lagrange";
  EXPECT_HAS(scene_error(with("boundary_conditions", {bad})),
             "/boundary_conditions/0/method = \"lagrange\": unknown value; allowed: \"frame\", \"penalty\"");
  bad = clamp;
  bad["penalty"] = 10;
  EXPECT_HAS(scene_error(with("boundary_conditions", {bad})),
             "/boundary_conditions/0/penalty: applies only with \"method\": \"penalty\"");
  bad["method"] = "penalty";
  bad["penalty"] = -1;
  EXPECT_HAS(scene_error(with("boundary_conditions", {bad})),
             "/boundary_conditions/0/penalty = -1: penalty must be >= 0");

  // Rotations.
  json motion = {{"type", "motion"}, {"region", RIGHT_END}, {"rotation", {{"axis", {0, 0, 0}}, {"angle", 10}}}};
  EXPECT_HAS(scene_error(with("boundary_conditions", {motion})),
             "/boundary_conditions/0/rotation/axis = [0,0,0]: rotation axis must be a non-zero vector");
  motion["rotation"] = {{"axis", {0, 0, 1}}};
  EXPECT_HAS(scene_error(with("boundary_conditions", {motion})),
             "/boundary_conditions/0/rotation: missing required key 'angle'");
  motion["rotation"] = {{"axis", {0, 0, 1}}, {"angle", 10}, {"centre", {0, 0, 0}}};
  EXPECT_HAS(scene_error(with("boundary_conditions", {motion})), "unknown key /boundary_conditions/0/rotation/centre");
  // An angle whose conversion overflows (found by the scene fuzzer as an internal error on a non-finite rotation).
  motion["rotation"] = {{"axis", {0, 0, 1}}, {"angle", 1e308}};
  EXPECT_HAS(scene_error(with("boundary_conditions", {motion})),
             "/boundary_conditions/0/rotation/angle = 1e+308: an angle in degrees must be within ±1e6");
  motion["rotation"] = {{"axis", {0, 0, 1}}, {"angle", 10}};
  motion["ramp"] = -0.1;
  EXPECT_HAS(scene_error(with("boundary_conditions", {motion})),
             "/boundary_conditions/0/ramp = -0.1: ramp must be >= 0");
}
