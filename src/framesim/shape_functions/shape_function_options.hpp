#pragma once
/// Options of the shape-function stage.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "framesim/core/parse_name.hpp"
#include "framesim/distance/metric.hpp"

namespace framesim::shape_functions {

enum class ShapeFunctionKind {
  VORONOI,  ///< distance-ratio Voronoi interpolation (Faure et al. 2011, §4.2); material-aware under COMPLIANCE
  SHEPARD,  ///< inverse Euclidean distance power, w_i ∝ 1/|x - c_i|^power
  HAT,      ///< compact (1 - (d/R)²)³ on Euclidean distance
  HARMONIC, ///< ∇·(E∇w_i) = 0 with w_i = 1 on frame i's sources, 0 on the others' (harmonic_weights.hpp)
  IMAGE,    ///< read from volume images, one weight per frame and voxel (image_weights.hpp)
};

/// Whether the weights are sampled per voxel (fitted derivatives, trilinear evaluation) rather than analytic kernels.
inline bool voxel_sampled(ShapeFunctionKind kind) {
  return kind == ShapeFunctionKind::VORONOI || kind == ShapeFunctionKind::HARMONIC || kind == ShapeFunctionKind::IMAGE;
}

/// One weights file of IMAGE shape functions.
struct WeightVolume {
  std::filesystem::path path; ///< .nrrd / .nhdr or .mhd / .mha
  std::string where;          ///< where it was named, for messages ("scene.json: /shape_functions/weights/2")
};

/// IMAGE shape functions: the user's weights (image_weights.hpp).
struct ImageWeightOptions {
  /// One scalar volume per frame, in frame order; or, with `channels`, one NRRD whose first axis holds frame c's
  /// weight in component c.
  std::vector<WeightVolume> volumes;
  bool channels = false;
  std::string where;                 ///< where the list was given ("scene.json: /shape_functions/weights")
  double partition_tolerance = 1e-6; ///< |Σ_i w_i − 1| allowed on an inside voxel, before the top-k truncation
  bool normalize = true;             ///< divide the kept top-k weights by their sum
};

struct ShapeFunctionOptions {
  ShapeFunctionKind kind = ShapeFunctionKind::VORONOI;
  int influences = 4;                                     ///< k, number of largest weights kept per point (>= 1)
  distance::Metric metric = distance::Metric::COMPLIANCE; ///< metric of the Voronoi weights
  distance::Method distance_method = distance::Method::DIJKSTRA;
  double shepard_power = 2.0; ///< SHEPARD exponent (> 0)
  double hat_radius = 0.0;    ///< HAT support radius R, metres; 0 = automatic
  bool hessians = false;      ///< also fit ∇²w per voxel (needed by elastons)
  /// Region-sourced frames (placement::Frame::source == REGION, e.g. a clamped face) move their seed voxels as a
  /// rigid body: zero compliance inside the region before the VORONOI distances, so the weights are measured
  /// from the region's boundary faces; fits skip region voxels and give them ∇w = 0 (rigid_regions.hpp). Off:
  /// the region's voxels keep their material's compliance (half a voxel beyond each face counts).
  bool rigid_regions = true;
  /// VORONOI with rigid regions and at least one point-sourced frame: region frames reach only this many voxel
  /// sizes beyond their region (region_transition.hpp); the free frames span the material up to the region's
  /// faces. 0: the plain Voronoi weights, where a region frame competes with the point frames as one seed.
  double region_transition = 2.0;
  ImageWeightOptions image; ///< IMAGE only
};

inline std::string_view to_string(ShapeFunctionKind kind) {
  switch (kind) {
  case ShapeFunctionKind::VORONOI:
    return "voronoi";
  case ShapeFunctionKind::SHEPARD:
    return "shepard";
  case ShapeFunctionKind::HAT:
    return "hat";
  case ShapeFunctionKind::HARMONIC:
    return "harmonic";
  case ShapeFunctionKind::IMAGE:
    return "image";
  }
  return "unknown";
}
inline bool parse_shape_function_kind(std::string_view name, ShapeFunctionKind& out) {
  static constexpr ShapeFunctionKind ALL_SHAPE_FUNCTION_KIND[] = {
      ShapeFunctionKind::VORONOI, ShapeFunctionKind::SHEPARD, ShapeFunctionKind::HAT, ShapeFunctionKind::HARMONIC,
      ShapeFunctionKind::IMAGE};
  return parse_name<ShapeFunctionKind>(name, ALL_SHAPE_FUNCTION_KIND, out);
}

} // namespace framesim::shape_functions
