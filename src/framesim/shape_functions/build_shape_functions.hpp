#pragma once
/// The shape-function stage: frames + material image → per-voxel sparse weights and their derivatives.
#include <span>

#include "framesim/distance/propagator.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/shape_functions/shape_function_options.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// Shape functions of `frames` on the inside voxels of `material` (docs/derivations/shape-functions.md).
///
/// VORONOI: material-aware distance-ratio weights in options.metric (voronoi_weights()), derivatives by
/// fit_weight_derivatives(). HARMONIC: ∇·(E∇w_i) = 0 with Dirichlet sources (harmonic_weights(), or
/// harmonic_region_transition_weights() under the region transition), derivatives fitted likewise. SHEPARD / HAT:
/// analytic kernels of the Euclidean distance to each frame's source region (kernel_influences()), derivatives exact.
/// IMAGE: the user's weights read from options.image (image_weights()), one volume per frame in the order of `frames`,
/// derivatives fitted as for VORONOI.
/// All kinds keep the options.influences largest weights. With options.rigid_regions (the default), the seed voxels of
/// region-sourced frames are rigid: they get RIGID_SLOWNESS_FACTOR times the smallest slowness before any distance (so
/// VORONOI weights are linear in the compliance measured from the region's faces), the fits skip them, and there w = 1,
/// ∇w = 0 for their frame; ShapeFunctions::rigid_owner then records which voxel belongs to which region (VORONOI,
/// HARMONIC and IMAGE).
/// @param voronoi  if not null, receives the Voronoi cells of the frames in options.metric (label = frame index)
/// Throws InputError for invalid options (influences < 1, non-positive Shepard power, negative hat radius) and
/// when part of the object is reached by no frame; for IMAGE, as image_weights() does.
ShapeFunctions build_shape_functions(const material::MaterialImage& material, std::span<const placement::Frame> frames,
                                     const ShapeFunctionOptions& options, distance::DistanceField* voronoi = nullptr);

} // namespace framesim::shape_functions
