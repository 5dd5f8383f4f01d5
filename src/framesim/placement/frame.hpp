#pragma once
/// Frames (control nodes) and where they come from.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace framesim::placement {

/// How a frame may move within the model's frame type (kinematics::FrameType; docs/derivations/rigid-frames.md):
/// MODEL: every DOF of the type; AFFINE: a quadratic model's frame kept affine (its quadratic coefficients stay 0,
/// 12 DOFs); RIGID: a rigid motion, a translation and a rotation (6 DOFs), the frame matrix [t | R | 0].
enum class FrameMotion { MODEL, AFFINE, RIGID };

/// "model", "affine" or "rigid".
constexpr const char* frame_motion_name(FrameMotion motion) {
  switch (motion) {
  case FrameMotion::MODEL:
    return "model";
  case FrameMotion::AFFINE:
    return "affine";
  case FrameMotion::RIGID:
    return "rigid";
  }
  return "model";
}

/// Where a user frame is sourced: at a point (the inside voxel containing it), on a region (all inside voxels whose
/// centre lies in an axis-aligned box, e.g. a clamped face; they all start at distance 0) or on a given set of
/// voxels (a stiff component, placement/stiff_components.hpp).
struct FrameSource {
  enum class Kind { POINT, REGION, VOXELS };
  Kind kind = Kind::POINT;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); ///< metres (POINT)
  Eigen::AlignedBox3d box;                         ///< metres (REGION; for VOXELS the voxels' bounding box)
  /// Inside voxels (VOXELS), or voxels added to the box's (REGION: stiff material joined to it).
  std::vector<std::int64_t> voxels;
  FrameMotion motion = FrameMotion::MODEL;
  std::string name;  ///< user-visible name ("root", "tip"); may be empty
  std::string where; ///< location for error messages, e.g. "scene.json: /frames/user/0"
};

/// One frame of the model at rest.
struct Frame {
  Eigen::Vector3d rest_position =
      Eigen::Vector3d::Zero();           ///< c_i, metres (a region's voxel centroid, or a voxel centre)
  std::vector<std::int64_t> seed_voxels; ///< voxels where the frame's distance is 0 (>= 1 voxel)
  bool user = false;                     ///< user frames never move during placement
  std::string name;                      ///< user name, or "auto_<n>"
  /// How the frame is sourced. REGION frames move their seed voxels rigidly: the shape-function stage gives
  /// those voxels zero compliance (shape_functions::ShapeFunctionOptions::rigid_regions). Automatic frames are POINT.
  /// VOXELS sources become REGION frames: their voxels move rigidly with the frame too.
  FrameSource::Kind source = FrameSource::Kind::POINT;
  FrameMotion motion = FrameMotion::MODEL;
};

} // namespace framesim::placement
