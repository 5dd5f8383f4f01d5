#pragma once
/// The REGION partition: inside voxels grouped by material label and influence set.
#include <cstdint>
#include <vector>

#include "framesim/material/material_image.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::quadrature {

/// A partition of the inside voxels into regions.
struct RegionPartition {
  std::vector<std::int32_t> voxel_region;         ///< #voxels region index, -1 outside
  std::vector<std::vector<std::int64_t>> regions; ///< #regions voxel lists, each in increasing index order
};

/// Groups the inside voxels whose material label and influence set (the sorted frame indices of their used
/// slots) are equal (Cluster_SimilarIndices in prior-art-sofa-flexible.md §5, plus the label), and which are all
/// in the same rigid region or all in none (ShapeFunctions::rigid_owner: a rigid region is a sample of its own,
/// even where a neighbour sees its frame alone). With
/// `split_disconnected`, each group is further split into its 26-connected components, so no region joins
/// disjoint pieces of the object. Regions are numbered by their lowest voxel index: deterministic.
/// Precondition: material and sf share the grid.
RegionPartition partition_regions(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                                  bool split_disconnected);

} // namespace framesim::quadrature
