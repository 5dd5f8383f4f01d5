#pragma once
/// Moment-matching cubature: a sample expanded into a few sub-points that reproduce its volume moments.
#include <vector>

#include <Eigen/Core>

#include "framesim/quadrature/sample.hpp"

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

} // namespace framesim::quadrature
