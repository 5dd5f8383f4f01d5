#pragma once
/// Material-aware Voronoi (distance-ratio) weights on the voxels (Faure et al. 2011, §4.2).
#include <span>

#include "framesim/distance/propagator.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// Smallest raw weight kept; smaller ones are dropped (they would only add useless influences).
inline constexpr double MIN_VORONOI_WEIGHT = 1e-9;

/// The raw distance-ratio weight of one frame at one point.
/// @param d  distance from the frame, d_i(x) >= 0 (metres of the metric)
/// @param b  distance from x to the border of the frame's cell, b_i(x) >= 0
/// @param in_cell  whether x lies in the frame's Voronoi cell
/// @return ½(1 + b/(d + b)) inside (1 at the frame, ½ on the border); max(0, ½(1 − b/(d − b))) outside
///         (½ on the border, 0 once the distance beyond the border equals the frame-to-border distance).
double voronoi_weight(double d, double b, bool in_cell);

/// Computes the top-k raw Voronoi weights of every inside voxel, normalised to sum to 1 (gradients untouched).
///
/// 1. A multi-source propagation of all frames gives D(x) and the Voronoi cells (returned in `voronoi`).
/// 2. For each frame i (in parallel): d_i by a propagation from its seed voxels, b_i by a second propagation
///    seeded on the cell border at sub-voxel precision (the bisector estimate ½(d_i(y) − D(y)) on the far side of
///    each border face, ½(D(y) + d_i(y)) − D(x) on the near side), both limited to twice the cell's radius.
/// 3. w_i = voronoi_weight(d_i, b_i); the k largest per voxel are kept, then normalised.
///
/// @param slowness  per-voxel slowness of the chosen metric (distance::slowness(...).values), with rigid regions
///                  already applied (make_regions_rigid()) when wanted
/// @param out       storage from allocate_shape_functions(), filled in place (frames, weights)
/// @param voronoi   receives D(x) and the cell labels
/// Throws InputError when an inside voxel is reached by no frame (a part of the object without a frame).
void voronoi_weights(const material::MaterialImage& material, std::span<const double> slowness,
                     std::span<const placement::Frame> frames, distance::Method method, ShapeFunctions& out,
                     distance::DistanceField& voronoi);

} // namespace framesim::shape_functions
