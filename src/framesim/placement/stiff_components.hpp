#pragma once
/// Rigid frames found in the material: every connected component of material much stiffer than the softest one
/// becomes one rigid frame sourced on the whole component (docs/derivations/rigid-frames.md, "Mixed models").
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"

namespace framesim::placement {

/// /frames/rigid_components.
struct StiffComponentOptions {
  bool enabled = false;
  /// A voxel is stiff when E >= stiffness_ratio · E_min, E_min the smallest Young's modulus inside the object.
  double stiffness_ratio = 100.0;
  std::int64_t min_voxels = 1; ///< smaller stiff components stay with the deformable frames
  std::string where;           ///< location for messages, e.g. "scene.json: /frames/rigid_components"
};

/// The 6-connected components of the stiff inside voxels with at least options.min_voxels voxels, each as a VOXELS
/// frame source that moves rigidly (FrameMotion::RIGID), named "rigid_<k>" in the order of their smallest voxel
/// index. Voxels with `taken[v]` non-zero (those of other region frames, such as a clamped face) are left out, so a
/// stiff component cut by a clamp keeps its free part. `taken` is empty or has one entry per voxel.
std::vector<FrameSource> stiff_components(const material::MaterialImage& material, const StiffComponentOptions& options,
                                          std::span<const std::uint8_t> taken);

} // namespace framesim::placement
