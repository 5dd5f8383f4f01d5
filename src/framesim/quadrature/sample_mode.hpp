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
inline std::string_view to_string(SampleMode mode) {
  switch (mode) {
  case SampleMode::VOXEL:
    return "voxel";
  case SampleMode::REGION:
    return "region";
  case SampleMode::ELASTON:
    return "elaston";
  }
  return "unknown";
}

} // namespace framesim::quadrature
