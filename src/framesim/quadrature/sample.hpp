#pragma once
/// One integration point (sample) of the elastic energy.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "framesim/quadrature/moments.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::quadrature {

/// An integration sample s standing for a set of voxels (Faure et al. 2011, §5 "elastons";
/// docs/derivations/quadrature.md).
///
/// The energy stage integrates a density f over the sample as ∫f dV ≈ V f(p_s) + ∇f·first + ½ ∇²f : second,
/// with the moments about p_s. Material: every sample lies inside one material label (asserted); within a label
/// E, ν, ρ may still vary (graded fields), so they are volume averages, and `youngs_modulus_moments` carries
/// what integrating a linear-in-E energy exactly needs: ∫E dV = youngs_modulus·volume, ∫E(p − p_s) dV and
/// ∫E(p − p_s)(p − p_s)ᵀ dV (exact for voxel-wise constant E; ν is taken constant over the sample).
struct Sample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(); ///< p_s, metres: the voxel centroid (may lie outside a
                                                      ///< non-convex region; the fitted w is a polynomial there)
  double volume = 0.0;                                ///< V_s, m³
  Moments moments;                                    ///< volume moments about p_s (m⁴, m⁵); exact
  double youngs_modulus = 0.0;                        ///< volume-averaged E, pascals
  double poisson_ratio = 0.0;                         ///< volume-averaged ν, dimensionless
  double density = 0.0;                               ///< volume-averaged ρ, kg/m³
  Moments youngs_modulus_moments;                     ///< E-weighted moments about p_s (Pa·m⁴, Pa·m⁵); exact
  std::int32_t label = -1;                            ///< material label of all the sample's voxels
  /// Frames influencing the sample, by decreasing weight: w, ∇w (1/m) and ∇²w (1/m², zero when not available)
  /// at p_s. Σw = 1, Σ∇w = 0, Σ∇²w = 0. With SampleOptions::gradients = SMOOTHED, ∇w is the smoothed gradient
  /// (smoothed_gradients.hpp) and the list also holds the frames seen only on the sample's faces (w = 0 at p_s).
  std::vector<shape_functions::Influence> influences;
  std::int64_t voxel = -1;      ///< the sample's voxel nearest to p_s (lowest index on ties)
  std::int64_t voxel_count = 0; ///< number of voxels integrated
  /// Linear-fit error Σ_frames Σ_voxels r²·V_voxel (m³), r = w − (best affine fit of w over the sample); 0 for a
  /// single voxel. Zero when the weights are affine over the sample.
  double fit_error = 0.0;
  /// Polynomial order that gave the influences: 2 (quadratic fit: w, ∇w, ∇²w), 1 (affine fit; ∇²w the voxel
  /// mean), 0 (a single voxel or a region spanning no direction: the voxel values).
  int fit_order = 0;
  /// The rigid region frame owning every voxel of the sample (ShapeFunctions::rigid_owner), -1 when none does.
  /// Such a sample has w = 1 for that frame and ∇w = 0 (smoothed or fitted), so F = A_r there: the energy stage
  /// stiffens it (energy::ElasticEnergyOptions::rigid_stiffening) to make the region rigid in the energy too.
  std::int32_t rigid_frame = -1;
};

} // namespace framesim::quadrature
