#pragma once
/// Truncated influences: the frames that hardly move a sample dropped from its list, the partition of unity kept.
#include <cstddef>

#include "framesim/quadrature/sample_options.hpp"
#include "framesim/quadrature/samples.hpp"

namespace framesim::quadrature {

/// What truncate_influences() did.
struct TruncationReport {
  std::size_t influences_before = 0; ///< Σ over the samples of their influence counts
  std::size_t influences_after = 0;
  std::size_t samples_changed = 0;
  double largest_dropped_reach = 0.0; ///< the largest reach m_i of a dropped influence
};

/// Drops the influences `truncation` (InfluenceTruncation, sample_options.hpp) selects from every sample. The influence
/// of largest weight always stays, and so does the one of largest reach. What the dropped ones carried is spread over
/// the kept ones in proportion to their weights: with c_k = w_k / Σ_kept w, w_k += c_k Σ_dropped w, and the same for ∇w
/// and ∇²w, so Σw = 1, Σ∇w = 0 and Σ∇²w = 0 still hold (constant and linear fields, rigid motions included, stay exact)
/// and the list stays sorted by decreasing weight. The integration constraint of the smoothed gradients holds only up
/// to the dropped frames' share. Rigid samples (one frame, w = 1) are left as they are. Throws InputError when
/// threshold is outside [0, 1) or max_influences is negative.
TruncationReport truncate_influences(const InfluenceTruncation& truncation, Samples& samples);

/// The reach m_i of `influence` over `sample` (see InfluenceTruncation).
double influence_reach(const Sample& sample, const shape_functions::Influence& influence);

} // namespace framesim::quadrature
