#pragma once
/// Shape functions the user supplies: one weight per frame and voxel, read from volume images.
#include <cstdint>
#include <span>

#include "framesim/io/scalar_image.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/shape_functions/shape_function_options.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// Relative tolerance of the grid match between a weights volume and the object's grid (spacing and origin).
inline constexpr double WEIGHT_GRID_TOLERANCE = 1e-9;

/// Reads a scalar volume by its extension: .nrrd / .nhdr (io::read_scalar_nrrd) or .mhd / .mha
/// (io::read_metaimage); lengths in metres. @throws InputError naming `where` and the file.
io::ScalarImage read_weight_volume(const WeightVolume& volume);

/// Fills the weights of `out` (allocated for `material.grid` and `frames`, derivatives not needed) from the
/// volumes of `options` (docs/derivations/shape-functions.md, "User weights"):
/// - frame i's weight is volume i (or component i of the one NRRD under options.channels), for i in the order of
///   `frames` (user frames first, then automatic ones);
/// - every volume is on the object's grid: same dims, spacing and origin within WEIGHT_GRID_TOLERANCE relative;
/// - on every inside voxel each weight is finite and >= 0 and Σ_i w_i = 1 within options.partition_tolerance,
///   before truncation; each frame has a positive weight somewhere inside; outside voxels are not read;
/// - the out.influences largest positive weights are kept per voxel (ties to the lower frame index) and, with
///   options.normalize, divided by their sum;
/// - a voxel of a rigid region (`rigid_owners`, from rigid_region_owners(), or empty) must give its frame a weight
///   of at least 1 − partition_tolerance, and then has that frame alone with weight 1.
/// The derivatives are not touched: fit_weight_derivatives() gives them, as for the other voxel-sampled weights.
/// @throws InputError naming the key (WeightVolume::where or options.where), the file and, for a bad value, the
///         voxel (ijk and centre in metres): a count of volumes other than frames.size(), an unreadable file or
///         unknown extension, a grid mismatch, a negative or non-finite weight, a sum outside 1 ± tolerance, a
///         frame whose weight is zero on every inside voxel, a rigid voxel whose frame's weight is below
///         1 − tolerance.
void image_weights(const material::MaterialImage& material, std::span<const placement::Frame> frames,
                   const ImageWeightOptions& options, std::span<const std::int32_t> rigid_owners, ShapeFunctions& out);

} // namespace framesim::shape_functions
