#pragma once
/// Frame placement driven by strain energy: a pilot solve, then Lloyd centroids weighted by its energy density.
#include <string>
#include <vector>

#include "framesim/scene/precompute.hpp"
#include "framesim/scene/scene.hpp"
#include "framesim/scene/simulation.hpp"

namespace framesim::scene {

/// Per voxel (#voxels of the material grid): the strain-energy density of `simulation`'s current state, J/m³
/// (the energy of the sample holding the voxel over the sample's volume; 0 outside). Frame models only.
std::vector<double> voxel_energy_density(const Simulation& simulation);

/// The Lloyd density of the energy placement: ρ = clamp(√(e/ē), 1e-2, 1e2) on inside voxels (ē the volume mean of
/// e), 0 outside; all ones inside when e vanishes everywhere.
std::vector<double> placement_density(const material::MaterialImage& material, const std::vector<double>& energy);

/// Solves every step of `simulation`'s (static) analysis with a progress bar titled `what`; throws InputError
/// naming the scene file, `what` and the step when one fails.
void solve_pilot(Simulation& simulation, const std::string& what);

/// The precomputation `framesim run` and `framesim validate` use: precompute(scene) unless the scene asks for
/// "frames": {"density": "strain_energy"}; then (the Validation issue's "placement driven by strain energy")
///   1. precompute(scene): the usual placement;
///   2. a pilot static solve of the whole analysis on it;
///   3. the placement again, with Lloyd centroids weighted by placement_density() of the pilot's energy, so frames
///      move to where the strain energy is, e.g. out of a soft region that holds little of it.
/// The same number of frames; user frames stay. Throws InputError for a dynamic analysis (no static state to
/// weigh by) and when the pilot solve fails (naming its step). "placement": "error_insertion" goes to
/// precompute_with_insertion() (frame_insertion.hpp).
Precomputation precompute_for_run(const Scene& scene);

} // namespace framesim::scene
