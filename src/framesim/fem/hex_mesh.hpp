#pragma once
/// The hexahedral mesh of a material image: 20-node elements on its inside voxels (docs/design/007-reference-fem.md).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/fem/hex20_element.hpp"
#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/material/material_image.hpp"

namespace framesim::fem {

/// A mesh of axis-aligned 20-node bricks (hex20_element.hpp) covering the inside voxels of `grid`, each voxel split
/// into s×s×s elements (s = `subdivision`). Neighbouring elements share their nodes, so the mesh is conforming.
///
/// Elements are numbered voxel by voxel in increasing voxel index; voxel v owns the s³ consecutive elements
/// voxel_first_element[v] + (a + s·(b + s·c)), (a, b, c) ∈ [0, s)³ being the sub-element's offset along x, y, z.
/// Nodes are numbered in order of first appearance in that element order (element by element, local node 0..19),
/// which is deterministic.
struct HexMesh {
  geometry::VoxelGrid grid;                                    ///< the material image's grid
  int subdivision = 1;                                         ///< s, elements per voxel edge, 1..4
  Eigen::Vector3d element_size = Eigen::Vector3d::Ones();      ///< edge lengths of every element, grid.spacing / s, m
  std::vector<Eigen::Vector3d> nodes;                          ///< #nodes rest positions, metres
  std::vector<std::array<std::int32_t, HEX20_NODES>> elements; ///< #elements node indices in C3D20 order
  std::vector<Eigen::Vector3d> element_origin;                 ///< #elements minimum corner, metres
  std::vector<std::int64_t> element_voxel;                     ///< #elements linear index of the owning voxel
  std::vector<std::int32_t> voxel_first_element;               ///< #voxels first element of each voxel, -1 outside

  [[nodiscard]] std::int32_t node_count() const { return static_cast<std::int32_t>(nodes.size()); }
  [[nodiscard]] std::int32_t element_count() const { return static_cast<std::int32_t>(elements.size()); }
  /// Elements per voxel, s³.
  [[nodiscard]] int elements_per_voxel() const { return subdivision * subdivision * subdivision; }
  /// Rest position x(ξ) = element_origin + (ξ + 1)/2 ∘ element_size of natural coordinates `xi` in element `e`.
  [[nodiscard]] Eigen::Vector3d position(std::int32_t e, const Eigen::Vector3d& xi) const {
    return element_origin[static_cast<std::size_t>(e)] + (0.5 * (xi.array() + 1.0) * element_size.array()).matrix();
  }
};

/// A point given by its element and its natural coordinates there.
struct ElementPoint {
  std::int32_t element = -1;                    ///< element index
  Eigen::Vector3d xi = Eigen::Vector3d::Zero(); ///< natural coordinates ξ ∈ [-1,1]³
};

/// The mesh of the inside voxels of `material`, each voxel split into `subdivision`³ equal elements.
///
/// Nodes are deduplicated through integer lattice coordinates at half the element size (a corner has all lattice
/// coordinates even, a mid-edge node exactly one odd), so elements sharing a face, an edge or a corner share its
/// nodes. Throws InputError when `subdivision` is outside 1..4 ("model.subdivision") or when the image has no
/// inside voxel.
HexMesh build_hex_mesh(const material::MaterialImage& material, int subdivision);

/// The nodes, sorted and unique, of all elements whose voxel centre lies in the closed box `box` (metres): the
/// nodes to clamp or prescribe so that the region's voxels move as the frames' regions do.
std::vector<std::int32_t> nodes_of_voxels_in(const HexMesh& mesh, const Eigen::AlignedBox3d& box);

/// The element and natural coordinates of point `p` (metres).
///
/// In an inside voxel: the element containing p (on a face shared by two elements either one; the FEM field is
/// continuous there, so both give the same position). Outside the inside voxels but
/// within one voxel spacing, per axis, of an inside voxel centre (the frames' NEAR_SURFACE points,
/// shape_function_evaluator.hpp): the element of those voxels nearest to p, with ξ clamped to [-1,1]³ (p is
/// projected onto it). Farther: std::nullopt.
std::optional<ElementPoint> locate(const HexMesh& mesh, const Eigen::Vector3d& p);

} // namespace framesim::fem
