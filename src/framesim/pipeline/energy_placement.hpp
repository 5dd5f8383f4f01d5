#pragma once
/// Frame placement driven by strain energy: a pilot solve, then Lloyd centroids weighted by its energy density.
#include <string>
#include <vector>

#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::pipeline {

/// Per voxel (#voxels of the material grid): the strain-energy density of `simulation`'s current state, J/m³
/// (the energy of the sample holding the voxel over the sample's volume; 0 outside). Frame models only.
std::vector<double> voxel_energy_density(const simulation::Simulation& simulation);

/// The Lloyd density of the energy placement: ρ = clamp(√(e/ē), 1e-2, 1e2) on inside voxels (ē the volume mean of
/// e), 0 outside; all ones inside when e vanishes everywhere.
std::vector<double> placement_density(const material::MaterialImage& material, const std::vector<double>& energy);

/// Solves every step of `simulation`'s (static) analysis with a progress bar titled `what`; throws InputError
/// naming the scene file, `what` and the step when one fails.
void solve_pilot(simulation::Simulation& simulation, const std::string& what);

} // namespace framesim::pipeline
