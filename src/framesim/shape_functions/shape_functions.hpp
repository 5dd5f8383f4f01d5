#pragma once
/// Per-voxel shape functions: for each voxel, the k frames of largest weight with w, ∇w (and ∇²w).
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/shape_functions/shape_function_options.hpp"

namespace framesim::shape_functions {

/// One frame's influence on a point: its weight and the weight's spatial derivatives.
struct Influence {
  std::int32_t frame = -1;                            ///< frame index
  double weight = 0.0;                                ///< w_i(p), dimensionless, in [0, 1]
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero(); ///< ∇w_i(p), 1/m
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();  ///< ∇²w_i(p), 1/m², symmetric (zero unless requested)
};

/// Shape functions sampled at the voxel centres of `grid`.
///
/// Slot s of voxel v lives at `v * influences + s`. Slots are sorted by decreasing weight; unused slots have
/// frame -1 and weight 0. For every inside voxel: Σ_s w = 1, Σ_s ∇w = 0 (and Σ_s ∇²w = 0 when fitted),
/// w >= 0, and at most `influences` frames. Outside voxels have no influences.
struct ShapeFunctions {
  geometry::VoxelGrid grid;
  ShapeFunctionKind kind = ShapeFunctionKind::VORONOI;
  int influences = 0;                             ///< k, slots per voxel
  bool has_hessians = false;                      ///< whether `hessians` is filled
  std::vector<Eigen::Vector3d> frame_positions;   ///< #frames rest positions c_i, metres
  std::vector<Eigen::AlignedBox3d> frame_regions; ///< #frames bounding boxes of each frame's seed voxel centres
  double shepard_power = 2.0;                     ///< SHEPARD exponent
  double hat_radius = 0.0;                        ///< HAT support radius actually used, metres
  std::vector<std::int32_t> frames;               ///< #voxels·k frame index per slot, -1 when unused
  std::vector<double> weights;                    ///< #voxels·k weight per slot
  std::vector<Eigen::Vector3d> gradients;         ///< #voxels·k weight gradient per slot, 1/m
  std::vector<Eigen::Matrix3d> hessians;          ///< #voxels·k weight Hessian per slot, 1/m² (has_hessians only)
  /// #voxels rigid-region owner (rigid_regions.hpp): frame i where the voxel is a seed voxel of region-sourced
  /// frame i and ShapeFunctionOptions::rigid_regions is on (weight 1 for i, ∇w = 0 there), -1 elsewhere; empty
  /// when rigid regions are off or no frame is region-sourced.
  std::vector<std::int32_t> rigid_owner;

  [[nodiscard]] std::size_t slot(std::int64_t voxel, int s) const {
    return static_cast<std::size_t>(voxel) * static_cast<std::size_t>(influences) + static_cast<std::size_t>(s);
  }
  /// Number of used slots of `voxel`.
  [[nodiscard]] int count(std::int64_t voxel) const {
    int n = 0;
    while (n < influences && frames[slot(voxel, n)] >= 0)
      ++n;
    return n;
  }
  /// Weight of frame `frame` at `voxel`, 0 when it does not influence the voxel.
  [[nodiscard]] double weight_of(std::int64_t voxel, std::int32_t frame) const {
    for (int s = 0; s < influences; ++s)
      if (frames[slot(voxel, s)] == frame)
        return weights[slot(voxel, s)];
    return 0.0;
  }
  /// Slot of `frame` at `voxel`, or -1.
  [[nodiscard]] int find(std::int64_t voxel, std::int32_t frame) const {
    for (int s = 0; s < influences; ++s)
      if (frames[slot(voxel, s)] == frame)
        return s;
    return -1;
  }
  /// The influences of `voxel` as a list (used slots only).
  [[nodiscard]] std::vector<Influence> at(std::int64_t voxel) const;
  /// The rigid region frame owning `voxel`, or -1 (also when rigid_owner is empty).
  [[nodiscard]] std::int32_t rigid_owner_of(std::int64_t voxel) const {
    return rigid_owner.empty() ? -1 : rigid_owner[static_cast<std::size_t>(voxel)];
  }
  [[nodiscard]] std::int32_t frame_count() const { return static_cast<std::int32_t>(frame_positions.size()); }
};

/// Allocates empty per-voxel storage for `frame_count` frames and k = `influences` slots. With `derivatives`
/// false the gradients (and Hessians) are left empty for allocate_derivatives() to add once the weights are
/// known: the weights' own computation then does not hold them (at k = 4 they are 2/3 of the storage).
ShapeFunctions allocate_shape_functions(const geometry::VoxelGrid& grid, ShapeFunctionKind kind, int influences,
                                        bool hessians, std::vector<Eigen::Vector3d> frame_positions,
                                        bool derivatives = true);

/// Allocates zeroed gradients, and Hessians when `sf.has_hessians`, for every slot of `sf`.
void allocate_derivatives(ShapeFunctions& sf);

} // namespace framesim::shape_functions
