#pragma once
/// Frames (control nodes) and where they come from.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace framesim::placement {

/// Where a user frame is sourced: at a point (the inside voxel containing it) or on a region
/// (all inside voxels whose centre lies in an axis-aligned box, e.g. a clamped face; they all start at distance 0).
struct FrameSource {
  enum class Kind { POINT, REGION };
  Kind kind = Kind::POINT;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); ///< metres (POINT)
  Eigen::AlignedBox3d box;                         ///< metres (REGION)
  std::string name;                                ///< user-visible name ("root", "tip"); may be empty
  std::string where;                               ///< location for error messages, e.g. "scene.json: /frames/user/0"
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
  FrameSource::Kind source = FrameSource::Kind::POINT;
};

} // namespace framesim::placement
