#pragma once
/// The precomputation of a scene: the one entry every caller uses (framesim run, validate, weights, the viewer,
/// the Python module), so that each of them places the same frames for the same scene.
#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"

namespace framesim::pipeline {

/// The precomputation of `scene` as the scene asks for it:
/// - the reference FEM (/model/kind = "fem"): the material image only;
/// - "frames": {"placement": "error_insertion"}: frames inserted in rounds where a residual indicator of pilot
///   solves is largest (precompute_with_insertion(), frame_insertion.hpp);
/// - "frames": {"density": "strain_energy"}: the usual placement, a pilot static solve of the whole analysis on
///   it, and the placement again with Lloyd centroids weighted by placement_density() of the pilot's energy, so
///   frames move to where the strain energy is (energy_placement.hpp). The same number of frames; user frames stay;
/// - otherwise model::precompute_stages(scene): material image → frame placement → shape functions.
/// With `frames` false only the material image is built, whatever the scene asks for.
/// Throws InputError on bad input, for adaptive placement with a dynamic analysis (no static state to weigh by),
/// and when a pilot solve fails (naming its step).
[[nodiscard]] model::Precomputation precompute(const scenefile::Scene& scene, bool frames = true);

} // namespace framesim::pipeline
