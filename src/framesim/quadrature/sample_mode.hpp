#pragma once
/// How the integration samples are formed from the voxels (docs/derivations/quadrature.md).
#include <string_view>

namespace framesim::quadrature {

enum class SampleMode {
  VOXEL,   ///< one sample per inside voxel (the reference quadrature)
  REGION,  ///< one sample per connected set of voxels sharing the influence set and the material label
  ELASTON, ///< REGION samples bisected by Lloyd where the weights are least linear, up to a target count
};

/// "voxel" / "region" / "elaston", the names used in scene files.
std::string_view to_string(SampleMode mode);
/// The mode named `name`; returns false (leaving `out` unchanged) for an unknown name.
bool parse_sample_mode(std::string_view name, SampleMode& out);

} // namespace framesim::quadrature
