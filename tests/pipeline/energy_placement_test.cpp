// Strain-energy frame placement (scene/energy_placement.hpp): "frames": {"density": "strain_energy"}.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "support/paths.hpp"

namespace framesim::pipeline {
namespace {

scenefile::Scene cantilever(const std::vector<std::string>& overrides) {
  return scenefile::load_scene(testing::source_dir() / "examples" / "cantilever.json", overrides);
}

TEST(EnergyPlacement, DensityIsTheSquareRootOfTheEnergyRatioClamped) {
  const scenefile::Scene scene = cantilever({});
  const model::Precomputation pre = pipeline::precompute(scene, /*frames=*/false);
  std::vector<double> energy(pre.material.inside.size(), 0.0);
  std::size_t first = 0, second = 0, count = 0;
  for (std::size_t v = 0; v < energy.size(); ++v)
    if (pre.material.inside[v]) {
      energy[v] = count == 0 ? 0.0 : 1.0; // one unstrained voxel, the rest equal
      (count == 0 ? first : second) = v;
      ++count;
    }
  const std::vector<double> rho = placement_density(pre.material, energy);
  const double mean = static_cast<double>(count - 1) / static_cast<double>(count);
  EXPECT_EQ(rho[first], 1e-2); // clamped below
  EXPECT_NEAR(rho[second], std::sqrt(1.0 / mean), 1e-12);
  // No energy anywhere: uniform.
  for (const double r : placement_density(pre.material, std::vector<double>(energy.size(), 0.0)))
    EXPECT_TRUE(r == 1.0 || r == 0.0);
}

TEST(EnergyPlacement, PilotEnergyMovesTheFramesAndKeepsTheirNumber) {
  const scenefile::Scene uniform = cantilever({"frames.count=10"});
  const scenefile::Scene energetic = cantilever({"frames.count=10", "frames.density=strain_energy"});
  ASSERT_TRUE(energetic.strain_energy_placement);
  const model::Precomputation a = precompute(uniform);
  const model::Precomputation b = precompute(energetic);
  ASSERT_EQ(a.placement.frames.size(), b.placement.frames.size());
  int moved = 0;
  double mean_x_a = 0.0, mean_x_b = 0.0;
  for (std::size_t i = 0; i < a.placement.frames.size(); ++i) {
    moved += a.placement.frames[i].rest_position != b.placement.frames[i].rest_position;
    mean_x_a += a.placement.frames[i].rest_position.x();
    mean_x_b += b.placement.frames[i].rest_position.x();
  }
  EXPECT_GT(moved, 0);
  // A tip-loaded cantilever's strain energy sits at the clamp (moment ∝ L − x): frames move towards it.
  EXPECT_LT(mean_x_b, mean_x_a);
  // The energy density of a solved model is finite, non-negative and zero outside.
  const simulation::Simulation simulation(energetic, b);
  for (const double e : voxel_energy_density(simulation))
    ASSERT_TRUE(std::isfinite(e) && e >= 0.0);
}

TEST(EnergyPlacement, DynamicAnalysisOrBadValueIsAnInputError) {
  try {
    (void)precompute(cantilever({"frames.density=strain_energy", "analysis.type=dynamic"}));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs a static analysis"), std::string::npos) << e.what();
  }
  try {
    (void)cantilever({"frames.density=energy"});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/frames/density"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace framesim::pipeline
