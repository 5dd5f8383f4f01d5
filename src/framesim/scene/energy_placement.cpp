#include "framesim/scene/energy_placement.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/scene/frame_insertion.hpp"

namespace framesim::scene {

std::vector<double> voxel_energy_density(const Simulation& simulation) {
  FRAMESIM_CHECK(!simulation.is_fem(), "voxel_energy_density of the FEM");
  const quadrature::Samples& samples = simulation.samples();
  const std::vector<double> energy = simulation.elastic().sample_energies(simulation.q());
  std::vector<double> out(samples.voxel_sample.size(), 0.0);
  for (std::size_t v = 0; v < out.size(); ++v) {
    const std::int32_t s = samples.voxel_sample[v];
    if (s < 0)
      continue;
    const double volume = samples.samples[static_cast<std::size_t>(s)].volume;
    if (volume > 0.0)
      out[v] = std::max(0.0, energy[static_cast<std::size_t>(s)] / volume);
  }
  return out;
}

std::vector<double> placement_density(const material::MaterialImage& material, const std::vector<double>& energy) {
  FRAMESIM_CHECK(static_cast<std::int64_t>(energy.size()) == material.grid.voxel_count(), "{} energies for {} voxels",
                 energy.size(), material.grid.voxel_count());
  double sum = 0.0;
  std::int64_t count = 0;
  for (std::size_t v = 0; v < energy.size(); ++v)
    if (material.inside[v]) {
      sum += energy[v];
      ++count;
    }
  const double mean = count > 0 ? sum / static_cast<double>(count) : 0.0;
  std::vector<double> rho(energy.size(), 0.0);
  for (std::size_t v = 0; v < energy.size(); ++v)
    if (material.inside[v])
      rho[v] = mean > 0.0 ? std::clamp(std::sqrt(energy[v] / mean), 1e-2, 1e2) : 1.0;
  return rho;
}

void solve_pilot(Simulation& simulation, const std::string& what) {
  const Scene& scene = simulation.scene();
  Progress progress(what, static_cast<std::size_t>(scene.simulation.analysis.steps));
  for (int step = 0; step < scene.simulation.analysis.steps; ++step) {
    if (!simulation.step().ok())
      throw InputError(fmt::format("{}: {} failed at step {}", scene.file.string(), what, step + 1));
    progress.advance();
  }
  progress.finish();
}

Precomputation precompute_for_run(const Scene& scene) {
  const bool fem = scene.simulation.model.kind == ModelSpec::Kind::FEM;
  if (!fem && scene.insertion.enabled)
    return precompute_with_insertion(scene);
  if (fem || !scene.strain_energy_placement)
    return precompute(scene, /*frames=*/!fem);
  if (scene.simulation.analysis.kind != AnalysisSpec::Kind::STATIC)
    throw InputError(fmt::format("{}: /frames/density = \"strain_energy\" needs a static analysis (the pilot solve "
                                 "whose strain energy places the frames)",
                                 scene.file.string()));
  Precomputation pilot = precompute(scene);
  Simulation simulation(scene, pilot);
  solve_pilot(simulation, "strain-energy placement: pilot solve");
  Scene weighted = scene;
  weighted.placement.density = placement_density(pilot.material, voxel_energy_density(simulation));
  logger().info("strain-energy placement: placing the frames again with Lloyd weighted by the pilot's energy");
  return precompute(weighted);
}

} // namespace framesim::scene
