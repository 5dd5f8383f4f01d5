#pragma once
/// Farthest-point insertion of automatic frames.
#include <cstdint>
#include <span>
#include <vector>

#include "framesim/distance/propagator.hpp"
#include "framesim/placement/frame.hpp"

namespace framesim::placement {

/// The inside voxel farthest from the current seeds of `propagator` (largest distance; unreached voxels, e.g.
/// on a component no frame reaches yet, count as infinitely far; ties: lowest index).
/// @param inside_voxels  the inside voxel indices in increasing order (non-empty)
std::int64_t farthest_voxel(const distance::Propagator& propagator, std::span<const std::int64_t> inside_voxels);

/// Appends `count` automatic frames to `frames`, each at the farthest inside voxel from all frames so far
/// (Faure et al. 2011 §5; Gonzalez's farthest-point clustering), updating `propagator` with extend() after each
/// insertion so the cost is that of the voxels whose nearest frame changes. New frames are named "auto_<n>"
/// with n counting the automatic frames already in `frames`.
/// @param propagator     on entry holds the distance field of `frames` (labels = frame indices); on exit of all
/// @param inside_voxels  the inside voxel indices in increasing order
/// Precondition: count <= the number of inside voxels not occupied by a frame.
void insert_farthest_points(distance::Propagator& propagator, std::span<const std::int64_t> inside_voxels, int count,
                            std::vector<Frame>& frames);

} // namespace framesim::placement
