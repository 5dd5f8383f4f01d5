#pragma once
/// The propagation seeds of a set of frames.
#include <span>
#include <vector>

#include "framesim/distance/propagator.hpp"
#include "framesim/placement/frame.hpp"

namespace framesim::placement {

/// Seeds of a multi-source propagation from `frames`: every seed voxel of frame i at distance 0 with label i,
/// so the propagation's labels are frame indices (Voronoi cells).
std::vector<distance::Seed> frame_seeds(std::span<const Frame> frames);

} // namespace framesim::placement
