#include "framesim/pipeline/energy_placement.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim::pipeline {

std::vector<double> voxel_energy_density(const simulation::Simulation& simulation) {
  FRAMESIM_CHECK(simulation.model().voxel_shape_functions() != nullptr,
                 "voxel_energy_density of a model without voxel shape functions");
  const quadrature::Samples& samples = simulation.model().samples();
  const std::vector<double> energy = simulation.sample_energies(simulation.q());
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

void solve_pilot(simulation::Simulation& simulation, const std::string& what) {
  const scenefile::Scene& scene = simulation.scene();
  Progress progress(what, static_cast<std::size_t>(scene.simulation.analysis.steps));
  for (int step = 0; step < scene.simulation.analysis.steps; ++step) {
    if (!simulation.step().ok())
      throw InputError(fmt::format("{}: {} failed at step {}", scene.file.string(), what, step + 1));
    progress.advance();
  }
  progress.finish();
}

} // namespace framesim::pipeline
