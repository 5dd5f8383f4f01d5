// Hertz's contact law for a rigid sphere pressed into an elastic block: F = 4/3 E* √R δ^{3/2}, E* = E / (1 − ν²).
// The reference FEM with the same contact model follows it within 20% over 0.2–1 mm of indentation (the discrete
// contact patch is a few voxel corners wide and the block is finite); the frame model's deviation is reported.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "simulation/contact_test_scenes.hpp"

namespace framesim::simulation {
namespace {

constexpr double E = testing::PRESS_E, NU = testing::PRESS_NU, RADIUS = testing::PRESS_RADIUS, GAP = testing::PRESS_GAP,
                 DEPTH = 1e-3;

/// (indentation δ, reaction force F) at every load step.
std::vector<std::pair<double, double>> press(const std::string& model, int steps) {
  const scenefile::Scene scene = scenefile::parse_scene(testing::pressed_block(0.005, 40, model, DEPTH, steps).dump(), "hertz.json");
  const model::Precomputation pre = pipeline::precompute(scene, model == "frames");
  Simulation sim(scene, pre);
  std::vector<std::pair<double, double>> curve;
  for (int s = 0; s < steps; ++s) {
    const StepReport r = sim.step();
    EXPECT_TRUE(r.ok()) << model << " step " << r.step << ": " << r.solve.summary();
    EXPECT_GT(r.min_contact_distance, 0.0);
    if (!r.ok())
      break;
    curve.emplace_back((DEPTH + GAP) * r.time - GAP, sim.contact_forces().on_obstacle[0].z());
  }
  return curve;
}

double hertz(double depth) {
  return 4.0 / 3.0 * E / (1 - NU * NU) * std::sqrt(RADIUS) * std::pow(std::max(depth, 0.0), 1.5);
}

TEST(ContactHertz, TheReferenceFemFollowsHertzAndTheFrameModelIsReported) {
  const int steps = 10;
  const auto fem = press("fem", steps);
  const auto frames = press("frames", steps);
  ASSERT_EQ(fem.size(), static_cast<std::size_t>(steps));
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(steps));
  std::printf("depth [mm]  Hertz [N]  FEM [N] (ratio)  40 quadratic frames [N] (ratio)\n");
  for (int s = 0; s < steps; ++s) {
    const double depth = fem[static_cast<std::size_t>(s)].first;
    const double h = hertz(depth);
    const double f = fem[static_cast<std::size_t>(s)].second, g = frames[static_cast<std::size_t>(s)].second;
    std::printf("%9.2f  %9.4f  %7.4f (%.3f)  %7.4f (%.3f)\n", depth * 1e3, h, f, f / h, g, g / h);
    if (s > 0) { // monotonic growth with depth, both models
      EXPECT_GT(f, fem[static_cast<std::size_t>(s - 1)].second);
      EXPECT_GT(g, frames[static_cast<std::size_t>(s - 1)].second);
    }
    if (depth >= 2e-4) {
      EXPECT_NEAR(f / h, 1.0, 0.2) << "FEM at depth " << depth;
    }
  }
}

} // namespace
} // namespace framesim::simulation
