#pragma once
/// The Foundation stages composed for one scene: material image → frame placement → shape functions.
#include <string>
#include <vector>

#include "framesim/distance/propagator.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/sampling/frame_placement.hpp"
#include "framesim/scene/scene.hpp"
#include "framesim/shape/shape_functions.hpp"

namespace framesim::scene {

/// Wall-clock time of one stage.
struct StageTiming {
  std::string stage; ///< "material", "frame placement", "shape functions"
  double seconds = 0.0;
};

/// Everything the precomputation produced, each stage's output a plain value.
struct Precomputation {
  material::MaterialImage material;      ///< the rasterised material image
  sampling::FramePlacement placement;    ///< frames (user first) and the placement metric's Voronoi cells
  shape::ShapeFunctions shape_functions; ///< per-voxel top-k weights and derivatives
  distance::DistanceField voronoi;       ///< Voronoi cells in the shape-function metric (label = frame index)
  std::vector<StageTiming> timings;      ///< in pipeline order
};

/// Runs material::rasterize_shapes, sampling::place_frames (user frames resolved with resolve_frame_source) and
/// shape::build_shape_functions on `scene`, logging each stage. Throws InputError on bad input.
/// With `frames` false only the material image is built (what the reference FEM needs; placement and shape
/// functions stay empty).
Precomputation precompute(const Scene& scene, bool frames = true);

} // namespace framesim::scene
