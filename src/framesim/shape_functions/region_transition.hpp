#pragma once
/// Voronoi or harmonic weights where region-sourced frames (clamps, grips) reach only a thin layer beyond their
/// region: one scheme, with the free frames' weights w̃_i of either kind.
#include <cstdint>
#include <span>

#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// The region frames' weight ψ(b) at geodesic distance b (metres) from their region: 1 − b/δ, clamped to [0, 1].
double region_transition_weight(double distance, double transition);

/// Voronoi weights in which region frames are boundary conditions rather than competitors of the free frames.
///
/// Why (docs/design/004-locking-study.md, 2026-12-16): in the plain Voronoi weights a region frame's seed is its
/// whole region, so its distance field is measured from the region's faces while a point frame's grows from one
/// voxel. Next to a clamped face the region frame therefore owns the corners of the section far into the beam
/// (≈ 0.45 m on the 0.4 m cantilever with frames on the axis), where the bending strain is largest, and pins the
/// material there to its rigid motion: the model comes out 9–15% too stiff whatever the number of frames.
///
/// Here, with ψ_R from region_transition_weight() on the Euclidean geodesic distance from region R (every voxel
/// of R at distance 0, so the distance is measured from its faces) and w̃_i the Voronoi weights of the free
/// (point-sourced) frames alone:
///   - voxels of region R: w_R = 1 (rigid, as before);
///   - seed voxels of a free frame: w_i = 1 (the weights still interpolate);
///   - elsewhere: w_R = ψ_R for the nearest region, w_i = (1 − ψ_R) w̃_i; the k largest are kept and normalised.
/// The free frames thus span the material right up to the region's faces and the transition to the rigid motion
/// takes `transition` metres, like a layer of finite elements.
///
/// @param slowness     the weights' metric WITHOUT rigid regions: a region is no shortcut between free frames
/// @param transition   δ, metres (> 0)
/// @param rigid_owners #voxels, from rigid_region_owners()
/// @param out          storage from allocate_shape_functions() for all frames, filled in place (frames, weights)
/// @return false, leaving `out` untouched, when the scheme does not apply: no region frame, no free frame, or an
///         inside voxel outside every region that no free frame reaches (the caller then uses voronoi_weights()).
bool region_transition_weights(const material::MaterialImage& material, std::span<const double> slowness,
                               std::span<const placement::Frame> frames, std::span<const std::int32_t> rigid_owners,
                               double transition, distance::Method method, ShapeFunctions& out);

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
