#pragma once
/// Scenes shared by the contact tests (tests/scene/contact_scene_test.cpp, contact_hertz_slow_test.cpp).
#include <string>

#include <nlohmann/json.hpp>

namespace framesim::testing {

inline constexpr double PRESS_E = 1e5, PRESS_NU = 0.3;        ///< the gel block, Pa and dimensionless
inline constexpr double PRESS_RADIUS = 0.1, PRESS_GAP = 1e-4; ///< the indenter and its start gap, metres

/// A 0.1 × 0.1 × 0.05 m gel block (E = 100 kPa) clamped at its bottom and a rigid sphere of radius 0.1 m starting
/// 0.1 mm above its top, pressed down by `depth` + 0.1 mm over `steps` static load steps.
inline nlohmann::json pressed_block(double voxel, int frames, const std::string& model, double depth, int steps) {
  const double top = 0.05;
  nlohmann::json doc = {
      {"grid", {{"voxel_size", voxel}, {"bounds", {{"min", {-0.05, -0.05, 0}}, {"max", {0.05, 0.05, top}}}}}},
      {"materials", {{{"name", "gel"}, {"E", PRESS_E}, {"nu", PRESS_NU}, {"rho", 1000}}}},
      {"shapes", {{{"type", "box"}, {"min", {-0.05, -0.05, 0}}, {"max", {0.05, 0.05, top}}, {"material", "gel"}}}},
      {"frames", {{"count", frames}}},
      {"model", {{"kind", model}, {"frame_type", "quadratic"}}},
      {"boundary_conditions",
       {{{"type", "clamp"}, {"region", {{"min", {-0.05, -0.05, 0}}, {"max", {0.05, 0.05, voxel}}}}}}},
      {"contact",
       {{"dhat", 5e-5},
        {"obstacles",
         {{{"type", "sphere"},
           {"name", "indenter"},
           {"centre", {0, 0, top + PRESS_RADIUS + PRESS_GAP}},
           {"radius", PRESS_RADIUS},
           {"motion", {{"translation", {0, 0, -(depth + PRESS_GAP)}}, {"ramp", 1.0}}}}}}}},
      {"analysis", {{"type", "static"}, {"steps", steps}, {"time_step", 1.0 / steps}}},
  };
  return doc;
}

} // namespace framesim::testing
