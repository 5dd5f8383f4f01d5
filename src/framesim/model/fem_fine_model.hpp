#pragma once
/// The reference FEM's 20-node hexahedra as the relaxed stiffness's fine model (energy/fine_model.hpp), so that in
/// statics the relaxed frames reproduce that FEM's solution.
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "framesim/energy/fine_model.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::model {

/// The largest object (inside voxels) for which /elasticity/fine_element "auto" takes the 20-node hexahedra: about
/// 4 nodes per voxel, so 300,000 fine DOFs here, as many as the 8-node model's 100,000 voxels
/// (energy::MAX_AUTO_RELAXATION_VOXELS). Larger objects take the 8-node model.
inline constexpr std::int64_t MAX_AUTO_HEX20_VOXELS = 25'000;

/// The fine model "hex20": the mesh of fem::build_hex_mesh(material, subdivision) (each inside voxel split into
/// subdivision³ 20-node serendipity bricks, material per voxel), its linear elastic stiffness integrated with 3×3×3
/// Gauss points (exact for these undistorted bricks), nodal volumes lumped by the HRZ rule (each element's volume
/// shared in proportion to the diagonal of its consistent mass: positive, unlike the serendipity row sums), the
/// frames' basis at the nodes (energy::node_influences), and points interpolated by their element's shape
/// functions (fem::locate). With `part_of_voxel` (one entry per grid voxel, energy::voxel_parts()) the elements of
/// K are also grouped into FineModel::parts, each element in its voxel's part. Throws InputError as build_hex_mesh
/// does for a subdivision outside 1..4.
energy::FineModel fem_fine_model(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                 const material::MaterialImage& material,
                                 const shape_functions::ShapeFunctions& shape_functions, int subdivision = 1,
                                 std::span<const std::int32_t> part_of_voxel = {});

} // namespace framesim::model
