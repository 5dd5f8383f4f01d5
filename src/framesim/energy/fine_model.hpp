#pragma once
/// The fine model that the relaxed stiffness (relaxed_stiffness.hpp) condenses onto the frames: its nodes and
/// stiffness, the lumped volumes that define the projection, the frames' basis at its nodes, the nodes that rigid
/// regions hold, and the interpolation of material points. Two are built: the voxels' own hexahedra with
/// incompatible modes (voxel_fine_model, here) and the reference FEM's 20-node hexahedra (model/fem_fine_model.hpp).
#include <cstdint>
#include <functional>
#include <iterator>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/fine_parts.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/point_influences.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::energy {

/// One node's share of a material point's displacement.
struct NodeWeight {
  std::int32_t node = -1;
  double weight = 0.0;
};

/// An element whose nodes one region frame holds, left out of FineModel::K. Its nodes follow that frame's motion,
/// affine on the region (its quadratic coefficients are held at rest), so its energy is exactly ½ V ε:C:ε with ε
/// the symmetric part of the change of the frame's linear coefficients, which the relaxed stiffness adds in those
/// terms. Through K_e the rigid part of that motion would not cost exactly nothing: K_e times a translation is
/// ε_mach·|K_e|, which grips 10⁶ times stiffer than their neighbours turned into lateral motion of 10⁻⁵ of the
/// displacement on a pulled bar.
struct RigidElement {
  std::int32_t frame = -1; ///< the region frame
  double volume = 0.0;     ///< m³
  double E = 0.0;          ///< Young's modulus, Pa (with any stiffening of the region)
  double nu = 0.0;         ///< Poisson ratio
};

/// The region frame that holds every one of an element's `nodes` (their region_of entries), or -1: the test for a
/// RigidElement.
template <class Nodes>
std::int32_t holding_frame(const std::vector<std::int32_t>& region_of, const Nodes& nodes) {
  const std::int32_t holder = region_of[static_cast<std::size_t>(*std::begin(nodes))];
  for (const auto n : nodes)
    if (region_of[static_cast<std::size_t>(n)] != holder)
      return -1;
  return holder;
}

/// A fine model of N nodes with 3 displacement DOFs each (DOF 3·node + component).
struct FineModel {
  std::string element;                      ///< its elements, for messages: "hex8" or "hex20"
  std::vector<Eigen::Vector3d> nodes;       ///< N rest positions, metres
  Eigen::SparseMatrix<double> K;            ///< 3N × 3N linear elastic stiffness, lower triangle, N/m
  Eigen::VectorXd D;                        ///< 3N lumped nodal volumes, m³, all > 0: the projection's inner product
  Eigen::SparseMatrix<double> Phi;          ///< 3N × dof_count: the frames' displacement basis at the nodes
  std::vector<std::int32_t> region_of;      ///< N: the frame whose rigid region holds the node, or -1
  std::vector<RigidElement> rigid_elements; ///< the elements held by one region frame, not in K
  /// The elements of K in groups (fine_parts.hpp), when the builder was given a voxel grouping; empty otherwise.
  std::vector<FinePart> parts;
  /// N: the part whose rotation a node's fluctuation takes (FinePart order; -1: none, or no parts).
  std::vector<std::int32_t> node_part;
  /// Fills `out` with the nodes and weights that carry the material point at rest position `p` (Σ weights = 1;
  /// a point up to about a voxel outside the object takes the nearest inside element's, clamped to it), or
  /// returns false when no inside element is within reach.
  std::function<bool(const Eigen::Vector3d& p, std::vector<NodeWeight>& out)> locate;
};

/// The influences of a fine node at rest position `p`, and through `region` the frame whose rigid region holds it
/// (-1 for none). A node that an inside voxel of a rigid region touches (closed boxes, within round-off) takes
/// that region frame's w = 1, so that it moves with its region; any other node the mean of the shape functions of
/// the inside voxels touching it, weighted by their E. Across a jump in E the stiff side sets the node, so a stiff
/// voxel whose weights are uniform (an inclusion moving rigidly) is not strained through its nodes; in 1D, with
/// weights of slopes ∝ 1/E on either side of an interface (the compliance interpolation), this mean is their value
/// at the interface. Precondition (checked): an inside voxel touches p.
kinematics::PointInfluences node_influences(const material::MaterialImage& material,
                                            const shape_functions::ShapeFunctions& shape_functions,
                                            const Eigen::Vector3d& p, std::int32_t& region);

/// Φ: rows 3·node + component, the frames' displacement basis of frames of `type` at `frame_rest_positions` for
/// nodes of influences `nodes` (kinematics::LinearMap point blocks).
Eigen::SparseMatrix<double> frame_basis(kinematics::FrameType type,
                                        std::span<const Eigen::Vector3d> frame_rest_positions,
                                        const std::vector<kinematics::PointInfluences>& nodes);

/// The voxels' own fine model ("hex8"): an 8-node hexahedron with incompatible modes per inside voxel
/// (voxel_hexahedron.hpp), material per voxel, nodes at the voxel corners, volumes lumped in eighths, points
/// interpolated trilinearly in their voxel. `rigid_stiffening` stiffens the voxels of rigid regions as
/// RelaxationOptions::rigid_stiffening says. With `part_of_voxel` (one entry per grid voxel, voxel_parts()) the
/// elements of K are also grouped into FineModel::parts.
FineModel voxel_fine_model(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                           const material::MaterialImage& material,
                           const shape_functions::ShapeFunctions& shape_functions, double rigid_stiffening,
                           std::span<const std::int32_t> part_of_voxel = {});

} // namespace framesim::energy
