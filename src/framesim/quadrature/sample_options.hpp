#pragma once
/// Options of the integration-point stage.
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/quadrature/gradient_mode.hpp"
#include "framesim/quadrature/sample_mode.hpp"

namespace framesim::quadrature {

/// Which influences of a sample are dropped (docs/derivations/quadrature.md "Truncated influences"). An
/// influence's reach over the sample is the largest its weight polynomial can get there, estimated by
///   m_i = |w_i| + r |∇w_i| + ½ r² ‖∇²w_i‖_F,   r = √(tr(second moment) / V)
/// (the sample's radius of gyration about p_s: h/2 for one voxel of edge h). The frames that the smoothed
/// gradients bring in from the sample's faces have w = 0 at p_s but a gradient, so their reach is r |∇w|.
struct InfluenceTruncation {
  /// Drop the influences whose reach is below this (dimensionless, 0 ≤ threshold < 1; 0 keeps all).
  double threshold = 0.0;
  /// Keep at most this many influences per sample, those of largest reach (0: no cap).
  int max_influences = 0;

  [[nodiscard]] bool active() const { return threshold > 0.0 || max_influences > 0; }
};

struct SampleOptions {
  SampleMode mode = SampleMode::VOXEL;
  /// ELASTON: total number of samples wanted (>= 0). Regions are bisected until there are this many, or until
  /// no region can be split (single voxel, or weights linear within linear_tolerance). A target at or below
  /// the REGION count (0 included) gives the REGION partition unchanged: regions are never merged.
  int target_count = 0;
  int lloyd_iterations = 10; ///< ELASTON: cap on the Lloyd iterations of each bisection (>= 0)
  /// REGION / ELASTON: order of the polynomial fitted to each frame's weights over a region (1 or 2). Order 2
  /// also gives ∇²w; either order falls back to a lower one per direction where the region does not determine it.
  int fit_order = 2;
  /// REGION / ELASTON: split voxels of one influence set and label into 26-connected components, so a fit never
  /// spans two disjoint pieces of the object (e.g. the two prongs of a fork between the same two frames).
  bool split_disconnected = true;
  /// ELASTON: bisect by geodesic distance inside the region (Dijkstra, 26-neighbour); false = Euclidean.
  bool geodesic_split = true;
  /// ELASTON: a region whose linear-fit error per unit volume (mean of Σ_frames residual², dimensionless) is at
  /// most this counts as exactly linear and is not split (round-off of an exact fit is ~1e-30).
  double linear_tolerance = 1e-20;
  /// Where each sample's ∇w comes from: SMOOTHED (the boundary integral over the sample's faces,
  /// smoothed_gradients.hpp; passes the linear patch test) or FITTED (the least-squares fits). w and ∇²w are the fitted
  /// ones either way.
  GradientMode gradients = GradientMode::SMOOTHED;
  /// SMOOTHED: a face on the object's boundary takes the voxel's weight extrapolated with its fitted gradient,
  /// w + ∇w·(½h n) (true), or the voxel's weight itself (false).
  bool boundary_extrapolation = true;
  /// Influences dropped from each sample after its gradients are final (influence_truncation.hpp); none by default.
  InfluenceTruncation truncation;
  std::string where = "samples"; ///< location for error messages, e.g. "scene.json: /samples"
};

/// Throws InputError naming `where` when the threshold is outside [0, 1) or max_influences is negative.
inline void validate(const InfluenceTruncation& truncation, const std::string& where) {
  if (!(truncation.threshold >= 0.0 && truncation.threshold < 1.0))
    throw InputError(fmt::format("{}: influence_threshold = {}: must be in [0, 1) (0 keeps every influence)", where,
                                 truncation.threshold));
  if (truncation.max_influences < 0)
    throw InputError(
        fmt::format("{}: max_influences = {}: must be >= 0 (0: no cap)", where, truncation.max_influences));
}

/// Throws InputError naming options.where when an option is out of range (negative target_count or
/// lloyd_iterations, fit_order not 1 or 2, negative or non-finite linear_tolerance, a truncation threshold outside
/// [0, 1) or a negative max_influences).
inline void validate(const SampleOptions& options) {
  if (options.target_count < 0)
    throw InputError(fmt::format("{}: target_count = {}: must be >= 0 (0 = one sample per region)", options.where,
                                 options.target_count));
  if (options.lloyd_iterations < 0)
    throw InputError(fmt::format("{}: lloyd_iterations = {}: must be >= 0", options.where, options.lloyd_iterations));
  if (options.fit_order != 1 && options.fit_order != 2)
    throw InputError(
        fmt::format("{}: fit_order = {}: must be 1 (w, ∇w) or 2 (w, ∇w, ∇²w)", options.where, options.fit_order));
  validate(options.truncation, options.where);
  if (!(options.linear_tolerance >= 0.0) || !std::isfinite(options.linear_tolerance))
    throw InputError(fmt::format("{}: linear_tolerance = {}: must be a finite number >= 0", options.where,
                                 options.linear_tolerance));
}

} // namespace framesim::quadrature
