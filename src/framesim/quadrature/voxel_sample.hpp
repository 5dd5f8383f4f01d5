#pragma once
/// The sample of one voxel (VOXEL mode).
#include <cstdint>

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

} // namespace framesim::quadrature
