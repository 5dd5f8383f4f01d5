#pragma once
/// Shared helpers of the scene tests: a minimal valid scene and error capture.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/scene.hpp"

namespace framesim::testing {

/// The smallest valid scene: one material, one box, a bounded grid, one automatic frame.
inline nlohmann::json minimal_scene() {
  return nlohmann::json::parse(R"({
    "grid": { "voxel_size": 0.1, "bounds": { "min": [0, 0, 0], "max": [1, 0.5, 0.5] } },
    "materials": [ { "name": "soft", "E": 1e4, "nu": 0.3 }, { "name": "stiff", "E": 1e6, "nu": 0.3 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0], "max": [1, 0.5, 0.5], "material": "soft" } ],
    "frames": { "count": 1 }
  })");
}

/// The InputError message parse_scene gives for `text` (read as "scene.json"); fails the test if none.
inline std::string scene_error(const std::string& text) {
  try {
    (void)scenefile::parse_scene(text, "scene.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "parse_scene accepted:\n" << text;
  return {};
}

inline std::string scene_error(const nlohmann::json& document) {
  return scene_error(document.dump(2));
}

} // namespace framesim::testing

/// Expects `message` to contain `part`, printing the message otherwise.
#define EXPECT_HAS(message, part) EXPECT_NE(std::string(message).find(part), std::string::npos) << (message)
