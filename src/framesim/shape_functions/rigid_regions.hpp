#pragma once
/// Region-sourced frames as rigid bodies: their seed voxels get zero compliance and constant weights.
#include <cstdint>
#include <span>
#include <vector>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/placement/frame.hpp"

namespace framesim::shape_functions {

/// Slowness of a rigid voxel, relative to the smallest inside slowness. Not 0, which marks an outside voxel; small
/// enough that the compliance inside a region (its width times this factor) is far below round-off of the rest.
inline constexpr double RIGID_SLOWNESS_FACTOR = 1e-12;

/// Per-voxel rigid-region owner: i where voxel v is a seed voxel of frame i and frame i is region-sourced
/// (placement::Frame::source == REGION), -1 elsewhere.
/// @return #voxels of `grid`; all -1 when no frame is region-sourced.
/// Precondition: seed voxels are grid indices, and no voxel seeds two frames.
std::vector<std::int32_t> rigid_region_owners(const geometry::VoxelGrid& grid,
                                              std::span<const placement::Frame> frames);

/// Makes the rigid regions of `owners` (from rigid_region_owners()) stiff in a distance metric: every voxel with
/// an owner gets slowness RIGID_SLOWNESS_FACTOR · (smallest positive slowness). A propagation from a region then
/// starts, in effect, on the region's boundary faces: an edge from a region voxel to a neighbour costs half the
/// neighbour's voxel, the exact compliance from the face to the neighbour's centre.
/// @param slowness  #voxels slowness (distance::Slowness::values), modified in place; outside voxels (0) stay 0
void make_regions_rigid(std::span<const std::int32_t> owners, std::span<double> slowness);

} // namespace framesim::shape_functions
