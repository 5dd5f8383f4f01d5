#pragma once
/// Harmonic weights where region-sourced frames (clamps, grips) reach only a thin layer beyond their region.
#include <cstdint>
#include <span>

#include "framesim/distance/propagator.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// The scheme of region_transition_weights() with harmonic weights for the free frames.
///
/// A region source is a Dirichlet boundary of large capacity next to point sources of one voxel each: in the plain
/// harmonic weights the region frame keeps most of the weight far beyond its faces and pins that material to its
/// rigid motion, as the plain Voronoi weights do. Here w̃_i are the harmonic weights of the free (point-sourced)
/// frames alone, with the regions as ordinary material (no Dirichlet node, their own E: a region is no shortcut
/// between free frames), ψ_R = region_transition_weight() of the Euclidean geodesic distance from region R; then
/// w_R = 1 on R, w_i = 1 on a free frame's seeds, elsewhere w_R = ψ_R (nearest region), w_i = (1 − ψ_R) w̃_i; the
/// k largest are kept and normalised.
/// @param rigid_owners #voxels, from rigid_region_owners()
/// @param transition   δ, metres (> 0)
/// @return false, leaving `out` untouched, when the scheme does not apply: no region frame, no free frame, or an
///         inside voxel outside every region that no free frame reaches.
bool harmonic_region_transition_weights(const material::MaterialImage& material,
                                        std::span<const placement::Frame> frames,
                                        std::span<const std::int32_t> rigid_owners, double transition,
                                        distance::Method method, ShapeFunctions& out);

} // namespace framesim::shape_functions
