#pragma once
/// Which voxel samples take the moment cubature: those whose frame is dense relative to the voxels.
#include <cstdint>
#include <span>
#include <vector>

#include "framesim/quadrature/sample.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::quadrature {

/// Voxels a frame's cell needs for one point per voxel sample to be enough (docs/design/004-locking-study.md,
/// 2026-12-16: with ~125 voxels per frame one point is 1.6% from the FEM on the cantilever against 3.8% with the
/// cubature; with ~32 it is 1.2% too soft, the cubature 0.6% too stiff).
inline constexpr std::int64_t ONE_POINT_MIN_CELL_VOXELS = 64;

/// Per sample: 1 when it should take the moment cubature. A sample's frame is its largest influence; a frame's
/// cell is the set of inside voxels whose largest influence it is (from `sf`). Samples of more than one voxel
/// always take the cubature (one point per region is unstable with quadratic frames); a voxel sample takes it
/// when its frame's cell has fewer than `min_cell_voxels` voxels (frames dense relative to the voxels, where one
/// point per voxel under-integrates and the model turns soft).
std::vector<std::uint8_t> cubature_samples(std::span<const Sample> samples, const shape_functions::ShapeFunctions& sf,
                                           std::int64_t min_cell_voxels = ONE_POINT_MIN_CELL_VOXELS);

} // namespace framesim::quadrature
