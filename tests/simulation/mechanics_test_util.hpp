#pragma once
/// Shared helpers of the mechanics-section tests: a scene with one section replaced, and regions.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenefile/scene_test_util.hpp"

namespace framesim::testing {

inline scenefile::Scene parse_scene_json(const nlohmann::json& j) {
  return scenefile::parse_scene(j.dump(2), "scene.json");
}

/// minimal_scene() with `section` set to `value`.
inline nlohmann::json with(const std::string& section, nlohmann::json value) {
  nlohmann::json j = minimal_scene();
  j[section] = std::move(value);
  return j;
}

/// {"min": min, "max": max}.
inline nlohmann::json region(std::vector<double> min, std::vector<double> max) {
  return {{"min", min}, {"max", max}};
}

/// The two end layers of minimal_scene()'s 1 × 0.5 × 0.5 m block.
inline const nlohmann::json LEFT_END = region({0, 0, 0}, {0.1, 0.5, 0.5});
inline const nlohmann::json RIGHT_END = region({0.9, 0, 0}, {1, 0.5, 0.5});

} // namespace framesim::testing
