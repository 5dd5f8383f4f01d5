#pragma once
/// Frame placement: user frames fixed, automatic frames by farthest-point insertion then Lloyd relaxation.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"

namespace framesim::placement {

/// How automatic frames are placed.
enum class PlacementMethod {
  FARTHEST_POINT_LLOYD, ///< farthest-point insertion, then Lloyd relaxation (default)
  FARTHEST_POINT,       ///< farthest-point insertion only
};

struct PlacementOptions {
  int count = 0; ///< number of automatic frames (besides user frames)
  PlacementMethod method = PlacementMethod::FARTHEST_POINT_LLOYD;
  distance::Metric metric = distance::Metric::COMPLIANCE; ///< metric of the Voronoi cells
  distance::Method distance_method = distance::Method::DIJKSTRA;
  int lloyd_iterations = 20; ///< cap on Lloyd iterations
  std::uint64_t seed = 0;    ///< random seed (first frame when there are no user frames)
  std::string where;         ///< location for error messages, e.g. "scene.json: /frames"
  /// #voxels Lloyd weights (> 0 inside), or empty for the unweighted centroids: Lloyd moves each automatic frame
  /// to its cell's density-weighted centroid, so frames gather where the density is high (energy placement,
  /// scene/energy_placement.hpp).
  std::vector<double> density = {};
  /// Voxels of the first automatic frames (at most `count`, each inside, distinct and free of user frames), or
  /// empty: the remaining count − #initial_voxels frames are added by farthest-point insertion around them, then
  /// Lloyd relaxes all automatic frames as usual (error-driven insertion, scene/frame_insertion.hpp, passes the
  /// frames it has so far and lloyd_iterations = 0 to keep them where it put them).
  std::vector<std::int64_t> initial_voxels = {};
};

struct FramePlacement {
  std::vector<Frame> frames;       ///< user frames first (in input order), then automatic frames
  int lloyd_iterations = 0;        ///< Lloyd iterations performed
  bool converged = false;          ///< true when the last Lloyd iteration moved no frame
  distance::DistanceField voronoi; ///< final Voronoi cells of `frames` in the placement metric (label = frame index)
};

/// Seeds of a multi-source propagation from `frames`: every seed voxel of frame i at distance 0 with label i,
/// so the propagation's labels are frame indices (Voronoi cells).
std::vector<distance::Seed> frame_seeds(std::span<const Frame> frames);

/// Resolves user frame sources to voxels: a POINT takes the inside voxel containing it (or, if that voxel is
/// outside the object, the nearest inside voxel within one voxel diagonal); a REGION takes every inside voxel
/// whose centre lies in the box and marks the frame Frame::source = REGION (a rigid region for the shape
/// functions). Throws InputError (naming source.where) when a source finds no inside voxel.
Frame resolve_frame_source(const material::MaterialImage& material, const FrameSource& source);

/// Places `options.count` automatic frames around the fixed user frames (Faure et al. 2011, §5 "Lloyd
/// relaxation"): farthest-point insertion in options.metric, then Lloyd iterations that move each automatic
/// frame to the inside voxel of its cell closest to the cell's centroid, until nothing moves or the cap.
/// Deterministic for a given options.seed. Throws InputError (naming options.where, or the user frame's
/// `where`) if count < 0, if there are no frames at all, if a user source finds no inside voxel, or if the
/// object has fewer free inside voxels than automatic frames (frames never share a voxel), or if an initial voxel
/// is outside the object, repeated, taken by a user frame, or there are more of them than `count`.
FramePlacement place_frames(const material::MaterialImage& material, std::span<const FrameSource> user_frames,
                            const PlacementOptions& options);

} // namespace framesim::placement
