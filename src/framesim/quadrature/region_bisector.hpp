#pragma once
/// Splitting a region of voxels in two by Lloyd relaxation of two seeds restricted to the region (elastons).
#include <cstdint>
#include <span>
#include <vector>

#include "framesim/distance/propagator.hpp"
#include "framesim/geometry/voxel_grid.hpp"

namespace framesim::quadrature {

/// The two halves of a bisected region, each non-empty, voxels in the order of the input.
struct Bisection {
  std::vector<std::int64_t> first;
  std::vector<std::int64_t> second;
  int lloyd_iterations = 0; ///< seed moves performed
};

/// Bisects voxel regions of one grid (ElastonSampler's split, prior-art-sofa-flexible.md §5). Reuses one
/// distance workspace, so each split costs in proportion to the region's size. Not thread-safe.
class RegionBisector {
public:
  /// @param geodesic  true: Voronoi halves by geodesic distance inside the region (26-neighbour Dijkstra; voxels
  ///                  the region does not connect to a seed fall back to Euclidean); false: Euclidean distance
  explicit RegionBisector(const geometry::VoxelGrid& grid, bool geodesic = true);
  RegionBisector(const RegionBisector&) = delete;
  RegionBisector& operator=(const RegionBisector&) = delete;

  /// Splits `voxels` (>= 2 distinct voxels) in two. Seeds: the voxel nearest the region's centroid and the voxel
  /// farthest from it; then up to `lloyd_iterations` times: assign every voxel to its nearer seed (restricted
  /// Voronoi), move each seed to the voxel of its half nearest the half's centroid, stop when neither moves.
  /// Ties go to the lower voxel index; deterministic.
  Bisection split(std::span<const std::int64_t> voxels, int lloyd_iterations);

private:
  // Assigns each voxel of `voxels` to seed 0 or 1 (into m_side, parallel to voxels).
  void assign(std::span<const std::int64_t> voxels, std::int64_t seed0, std::int64_t seed1);

  geometry::VoxelGrid m_grid;
  bool m_geodesic;
  std::vector<double> m_slowness; // 1 on the region being split, 0 elsewhere (restored after each split)
  distance::Propagator m_propagator;
  std::vector<std::uint8_t> m_side;
};

} // namespace framesim::quadrature
