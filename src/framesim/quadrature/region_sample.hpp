#pragma once
/// The sample integrating one voxel (VOXEL mode) or a set of voxels of one material (REGION and ELASTON modes).
#include <cstdint>
#include <span>

#include "framesim/material/material_image.hpp"
#include "framesim/quadrature/sample.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::quadrature {

/// The sample of inside voxel `voxel`: position = its centre, volume = the voxel volume, the cuboid's exact
/// moments (first 0, second diag(h²)·V/12), the voxel's material and its stored influences (w, ∇w, and ∇²w when
/// sf.has_hessians), fit_error 0, fit_order 0.
/// Precondition: material and sf share the grid and `voxel` is inside.
Sample voxel_sample(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                    std::int64_t voxel);

/// The sample of the voxel set `voxels`: position = the voxel centroid p_s, volume = Σ V_voxel, exact moments
/// about p_s (Σ of the cuboids' moments, parallel axis included), volume-averaged E, ν, ρ with the exact
/// E-weighted moments, and the influences of fit_region() at p_s (with its linear-fit error and order).
/// The centroid of a non-convex region may lie outside it: the fit is a polynomial, so it is evaluated there all
/// the same, and `voxel` names the region's voxel nearest to p_s.
/// Preconditions (checked): `voxels` non-empty, all inside and of one material label (a sample never averages
/// across a material interface); material and sf share the grid.
/// @param fit_order 1 or 2 (SampleOptions::fit_order)
Sample region_sample(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                     std::span<const std::int64_t> voxels, int fit_order);

} // namespace framesim::quadrature
