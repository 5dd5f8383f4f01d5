#pragma once
/// Least-squares polynomial fit of the frames' voxel weights over an integration region.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::quadrature {

/// The fitted influences of a region at its centroid, and how linear the weights are over it.
struct RegionFit {
  std::vector<shape_functions::Influence>
      influences;            ///< frames of the region by decreasing weight: w, ∇w (1/m), ∇²w (1/m²)
  double linear_error = 0.0; ///< Σ_frames Σ_voxels r²·V_voxel of the affine fit, m³
  int order = 0;             ///< 2 quadratic, 1 affine, 0 no direction spanned (see fit_region)
};

/// Fits, for every frame listed by any voxel of `voxels`, a polynomial to its voxel-centre weights over the
/// region (a frame a voxel does not list has weight 0 there) and evaluates it at `centroid`
/// (the role of SOFA's PolynomialFitFactors, prior-art-sofa-flexible.md §5).
///
/// Affine fit w ≈ c + g·(p − p_s): c is the mean weight, g the least-squares slope in the directions the voxel
/// centres span; in the others (a one-voxel-thick plate or line, a single voxel) g takes the region mean of the
/// voxels' stored ∇w. Its residual gives `linear_error` whatever the order returned. With max_order = 2, a full
/// quadratic is fitted instead when the region determines it (normalised Gram matrix well conditioned) and the
/// result keeps Σw = 1 and w >= 0; ∇²w is then its Hessian, otherwise the region mean of the stored ∇²w (zero
/// when sf has none). Because the region's frames are the same for every fit, Σw = 1 and Σ∇w = 0 hold by
/// linearity; they are then enforced to round-off (w /= Σw, ∇w −= wΣ∇w, ∇²w −= wΣ∇²w).
/// @param sf        shape functions on the grid of the voxels (all voxels have the same volume)
/// @param voxels    #region voxel indices, non-empty, each influenced by at least one frame
/// @param centroid  the mean of the voxel centres, metres
/// @param max_order 1 or 2
RegionFit fit_region(const shape_functions::ShapeFunctions& sf, std::span<const std::int64_t> voxels,
                     const Eigen::Vector3d& centroid, int max_order);

} // namespace framesim::quadrature
