#include "framesim/pipeline/precompute.hpp"

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/frame_insertion.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::pipeline {

model::Precomputation precompute(const scenefile::Scene& scene, bool frames) {
  if (!frames || scene.simulation.model.is_mesh())
    return model::precompute_stages(scene, /*frames=*/false);
  if (scene.insertion.enabled)
    return precompute_with_insertion(scene);
  if (!scene.strain_energy_placement)
    return model::precompute_stages(scene);
  if (scene.simulation.analysis.kind != scenefile::AnalysisSpec::Kind::STATIC)
    throw InputError(fmt::format("{}: /frames/density = \"strain_energy\" needs a static analysis (the pilot solve "
                                 "whose strain energy places the frames)",
                                 scene.file.string()));
  model::Precomputation pilot = model::precompute_stages(scene);
  simulation::Simulation simulation(scene, pilot);
  solve_pilot(simulation, "strain-energy placement: pilot solve");
  scenefile::Scene weighted = scene;
  weighted.placement.density = placement_density(pilot.material, voxel_energy_density(simulation));
  logger().info("strain-energy placement: placing the frames again with Lloyd weighted by the pilot's energy");
  return model::precompute_stages(weighted);
}

} // namespace framesim::pipeline
