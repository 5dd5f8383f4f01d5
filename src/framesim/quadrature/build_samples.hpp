#pragma once
/// The integration-point stage: shape functions + material image → samples (docs/derivations/quadrature.md).
#include "framesim/material/material_image.hpp"
#include "framesim/quadrature/sample_options.hpp"
#include "framesim/quadrature/samples.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::quadrature {

/// Integration samples of the inside voxels of `material` for the shape functions `sf`.
///
/// VOXEL: one sample per inside voxel, in increasing voxel order (voxel_sample()).
/// REGION: one sample per region of partition_regions() (same label and influence set; connected when
/// options.split_disconnected), integrated by region_sample(): centroid, exact moments, averaged material,
/// fitted w, ∇w, ∇²w.
/// ELASTON (Faure et al. 2011, §5): the REGION samples, then, while there are fewer than options.target_count,
/// the region of largest linear-fit error is bisected by RegionBisector and both halves are refitted; regions of
/// one voxel or with weights affine within options.linear_tolerance are never split. Deterministic.
/// Then, with options.gradients = SMOOTHED (the default), every sample's ∇w is replaced by its smoothed gradient
/// (smoothed_gradients(): the integral of w n over the sample's boundary faces / V_s, which passes the linear patch
/// test); and Sample::rigid_frame marks the samples lying in one rigid region (mark_rigid_samples()).
/// Every sample has one material label; Σ V_s = the inside volume and the moments add up to the voxels' exact
/// moments in every mode.
/// Throws InputError (naming options.where) for invalid options; preconditions (checked): material and sf share
/// the grid, and every inside voxel has at least one influence.
Samples build_samples(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                      const SampleOptions& options);

} // namespace framesim::quadrature
