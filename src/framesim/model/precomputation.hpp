#pragma once
/// The Foundation stages composed for one scene: material image → frame placement → shape functions.
#include <string>
#include <vector>

#include "framesim/distance/propagator.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::model {

/// Wall-clock time of one stage.
struct StageTiming {
  std::string stage; ///< "material", "frame placement", "shape functions"
  double seconds = 0.0;
};

/// Everything the precomputation produced, each stage's output a plain value.
struct Precomputation {
  material::MaterialImage material;                ///< the rasterised material image
  placement::FramePlacement placement;             ///< frames (user first) and the placement metric's Voronoi cells
  shape_functions::ShapeFunctions shape_functions; ///< per-voxel top-k weights and derivatives
  distance::DistanceField voronoi;                 ///< Voronoi cells in the shape-function metric (label = frame index)
  std::vector<StageTiming> timings;                ///< in pipeline order
};

/// The frame sources of `scene` on `material`: the user frames (those the boundary conditions add included), then,
/// with /frames/rigid_components, one rigid frame per stiff component (placement::stiff_components). A component
/// that reaches into a user's region frame (a clamp, a grip) joins that region instead (its voxels are added to the
/// region's, FrameSource::voxels). Throws InputError when a user frame takes a component's name.
[[nodiscard]] std::vector<placement::FrameSource> frame_sources(const scenefile::Scene& scene,
                                                                const material::MaterialImage& material);

/// The fixed stages, with the scene's frame count and no adaptive placement (pipeline::precompute() is the entry
/// that callers use; it adds the adaptive placements on top of this). Runs material::rasterize_shapes,
/// placement::place_frames (user frames resolved with resolve_frame_source) and shape_functions::build_shape_functions
/// on `scene`, logging each stage. Throws InputError on bad input. With `frames` false only the material image is built
/// (what the reference FEM needs; placement and shape functions stay empty).
[[nodiscard]] Precomputation precompute_stages(const scenefile::Scene& scene, bool frames = true);

} // namespace framesim::model
