// Hertz's contact law for a rigid sphere pressed into an elastic block: F = 4/3 E* √R δ^{3/2}, E* = E / (1 − ν²).
// The reference FEM with the same contact model follows it: within 20% over 0.2–1 mm of indentation (measured
// 0.82–0.97 of Hertz: the discrete contact patch is a few voxel corners wide and the block is finite), and its force
// grows as δ^{3/2} (least-squares slope of ln F against ln δ over 0.2–1 mm: measured 1.59; tolerance 0.2 about 3/2).
// The frame model (40 quadratic frames on the same voxels) is a reduction of the same continuum, so it is stiffer
// than the FEM at every depth (measured 1.6–4.3× the FEM's force). A frame's support, a few centimetres, is far
// wider than the contact patch (radius √(R δ) = 4.5–10 mm): the surface under the sphere moves with the frames'
// smooth field, the patch cannot widen with δ as Hertz's does, and the block answers like a spring, F ≈ F₀ + k δ
// (slope measured 0.95, 0.91–1.05 between load steps; tolerance 0.15 about 1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "simulation/contact_test_scenes.hpp"

namespace framesim::simulation {
namespace {

constexpr double E = testing::PRESS_E, NU = testing::PRESS_NU, RADIUS = testing::PRESS_RADIUS, GAP = testing::PRESS_GAP,
                 DEPTH = 1e-3;

/// (indentation δ, reaction force F) at every load step.
std::vector<std::pair<double, double>> press(const std::string& model, int steps) {
  const scenefile::Scene scene =
      scenefile::parse_scene(testing::pressed_block(0.005, 40, model, DEPTH, steps).dump(), "hertz.json");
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

/// Least-squares slope of ln F against ln δ over the points with δ ≥ `from`: 3/2 for Hertz.
double log_slope(const std::vector<std::pair<double, double>>& curve, double from) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [depth, force] : curve) {
    if (depth < from)
      continue;
    const double x = std::log(depth), y = std::log(force);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(ContactHertz, TheReferenceFemFollowsHertzAndTheFrameModelIsAStifferSpring) {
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
      EXPECT_GT(g, f) << "the reduced model is stiffer than the FEM at depth " << depth;
    }
  }
  const double fem_slope = log_slope(fem, 2e-4), frame_slope = log_slope(frames, 2e-4);
  std::printf("log-log slope of F(depth) over 0.2-1 mm: Hertz 1.5, FEM %.3f, frames %.3f\n", fem_slope, frame_slope);
  EXPECT_NEAR(fem_slope, 1.5, 0.2);
  EXPECT_NEAR(frame_slope, 1.0, 0.15);
}

} // namespace
} // namespace framesim::simulation
