#pragma once
/// Parts of a fine model: groups of its elements that the corotated relaxed stiffness rotates as one
/// (docs/derivations/relaxed-stiffness.md, "Corotation"). Each part keeps its own stiffness on its own nodes and
/// the mean displacement gradient over its elements, from which its rotation comes.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::energy {

/// One part: the elements of one group, on the nodes they touch.
struct FinePart {
  std::vector<std::int32_t> nodes; ///< the fine nodes its elements touch, increasing
  /// 3n × 3n (n = nodes.size()): the stiffness of its elements, local DOF 3i + c for component c of nodes[i],
  /// lower triangle. The parts' matrices sum to the fine model's K.
  Eigen::SparseMatrix<double> K;
  /// 9 × 3n: the volume mean of the displacement gradient over its elements, row 3r + c = ∂u_r/∂x_c (the
  /// row-major vec of core/tensor_layout.hpp), columns as K's.
  Eigen::MatrixXd gradient;
  double volume = 0.0; ///< m³
};

/// One element as fine_parts() reads it: its nodes (global), its stiffness (3k × 3k, symmetric, DOF 3a + c) and
/// ∫_e ∂N_a/∂x_c dV (k × 3, m²).
struct PartElement {
  std::span<const std::int32_t> nodes;
  Eigen::MatrixXd K;
  Eigen::MatrixX3d integrated_gradients;
  double volume = 0.0;
};

/// The parts of a fine model of `node_count` nodes: element e (0 <= e < element_part.size()) belongs to part
/// element_part[e] (-1: none, such as an element a region frame holds); `element(e, out)` fills an element's data
/// (called once per element of a part, one part at a time, so that only one part's entries are held).
/// `node_part` receives, per node, the part of the first element in order that touches it (-1: none).
std::vector<FinePart> fine_parts(std::size_t node_count, std::span<const std::int32_t> element_part,
                                 const std::function<void(std::size_t, PartElement&)>& element,
                                 std::vector<std::int32_t>& node_part);

/// The grouping of the voxels that the corotated relaxed stiffness uses: each inside voxel goes to its nearest
/// frame (Euclidean cells, compact whatever the material; a rigid region's voxels to its frame); with more frames than
/// `max_parts`, frames are first gathered into `max_parts` groups around seeds spread by farthest-point sampling of
/// their rest positions, each frame in the group of its nearest seed. Each group is then split into up to `split`
/// parts (fewer where max_parts would be passed) around farthest-point seeds of its voxel centres, each voxel in
/// the part of its nearest seed: a part's rotation stands for its voxels', so smaller parts follow a bending field
/// more closely (the error of one rotation per part is second order in the part's size). Returns the part of every
/// voxel of the grid (-1 outside) and the part count.
struct VoxelParts {
  std::vector<std::int32_t> part_of_voxel;
  std::int32_t count = 0;
};
VoxelParts voxel_parts(const shape_functions::ShapeFunctions& shape_functions,
                       std::span<const Eigen::Vector3d> frame_rest_positions, std::span<const std::uint8_t> inside,
                       std::int32_t max_parts, std::int32_t split = 1);

} // namespace framesim::energy
