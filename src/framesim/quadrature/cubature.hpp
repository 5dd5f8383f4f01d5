#pragma once
/// Moment-matching cubature: a sample expanded into a few sub-points that reproduce its volume moments, and which
/// voxel samples take it (those whose frame is dense relative to the voxels).
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "framesim/quadrature/sample.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::quadrature {

/// One point of a sample's cubature: position, weight (volume), material and Taylor-shifted influences.
struct CubaturePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(); ///< p_j = p_s + δ_j, metres
  double volume = 0.0;                                ///< V_j, m³ (> 0)
  double youngs_modulus = 0.0;                        ///< E_j, pascals
  double poisson_ratio = 0.0;                         ///< ν_j = the sample's ν
  /// The sample's influences shifted to p_j: w + ∇w·δ + ½δᵀ∇²wδ, ∇w + ∇²wδ, ∇²w (same frames, same order).
  std::vector<shape_functions::Influence> influences;
};

/// The cubature of a sample from its exact volume moments (docs/derivations/quadrature.md;
/// docs/derivations/quadrature.md "Cubature").
///
/// With c = first/V (the centroid offset from p_s; zero for samples built by build_samples) and the central second
/// moment M = second − V c cᵀ = Σ_k λ_k e_k e_kᵀ, the points are c ± a_k e_k with a_k = sqrt(3 λ_k / V) and
/// weight V/6 each; the pair of a direction with λ_k <= `degenerate_tolerance`·max λ merges into one centre point
/// (weight V/3 per merged direction). Then Σ V_j = V, Σ V_j δ_j = first and Σ V_j δ_j δ_jᵀ = second exactly, so
/// any quadratic polynomial of p is integrated exactly over the sample; for a box voxel the points are the six
/// face centres. Influences are the Taylor shift of the sample's fitted polynomial weights (Σw = 1, Σ∇w = 0 and
/// Σ∇²w = 0 are preserved). Young's modulus: E_j = E + g·(δ_j − c), with g fitted so that Σ V_j E_j and
/// Σ V_j E_j δ_j match the sample's E-weighted moments (E constant when the sample's E is); when that would
/// make any E_j <= 0 (a sharp E jump inside a sample), every point takes the sample's mean E.
/// Precondition (checked): volume > 0.
std::vector<CubaturePoint> moment_cubature(const Sample& sample, double degenerate_tolerance = 1e-10);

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
