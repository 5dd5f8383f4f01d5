#pragma once
/// The frames' elastic stiffness with the fine-scale fluctuation of the voxel material condensed out: numerical
/// homogenisation of the voxels onto the frames (docs/derivations/relaxed-stiffness.md).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/fine_model.hpp"
#include "framesim/energy/relaxed_field.hpp"
#include "framesim/energy/stiffness_part.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::energy {

struct RelaxationOptions {
  /// Stiffening of the voxels of a rigid region (ShapeFunctions::rigid_owner), as
  /// ElasticEnergyOptions::rigid_stiffening: E_r = max(E, factor · min(E, E_stiff)). 1 (off) by default: the held
  /// nodes already move a region with its frame, and a stiffened region only worsens the conditioning (on the 1D
  /// bar, grips 1e8 times stiffer than the soft segment put round-off of 1e-4 into its lateral displacement).
  double rigid_stiffening = 1.0;
  /// dof_count flags (or empty: none), 1 for the DOFs of fixed or prescribed frames (whole frames): they take no
  /// orthogonality constraint, since they cannot move to meet one.
  std::vector<std::uint8_t> fixed_dofs;
  std::string where = "elasticity.relaxation"; ///< location for error messages
};

/// The largest problem the automatic choice (/elasticity/relaxation "auto") relaxes: inside voxels (the fine
/// factorisation, whose factor grows faster than the voxel count: 88 M entries and 37 s on this 2-core machine,
/// loaded, for the 38,000 voxels of examples/steak.json) and frame DOFs (the dense stiffness: 3,000²
/// doubles, 72 MB, and its dense factorisation per run).
inline constexpr std::int64_t MAX_AUTO_RELAXATION_VOXELS = 100'000;
inline constexpr std::int64_t MAX_AUTO_RELAXATION_DOFS = 3'000;
/// The corotated relaxed stiffness (the corotational law) holds the dense fine field while it builds its parts
/// (relaxed_parts_bytes()): the automatic choice takes it up to this many bytes, and splits the object into at
/// most as many parts as keep their dense matrices within MAX_COROTATED_PART_BYTES.
inline constexpr std::int64_t MAX_AUTO_COROTATED_BYTES = 4'000'000'000;
inline constexpr std::int64_t MAX_COROTATED_PART_BYTES = 1'000'000'000;

/// One part of the corotated relaxed stiffness (docs/derivations/relaxed-stiffness.md, "Corotation"): the energy
/// of a group of fine elements as a quadratic form of the frames' DOFs (X_pᵀ K^(p) X_p), and the mean deformation
/// gradient of the frames' field over them; its DOFs are increasing.
using RelaxedPart = StiffnessPart;

/// What relaxed_stiffness() built.
struct RelaxedStiffness {
  Eigen::SparseMatrix<double> matrix; ///< K_c, dof_count² (frames · dof_count(type)), symmetric PSD, dense pattern
  std::string element;                ///< the fine model's elements (FineModel::element)
  std::size_t nodes = 0;              ///< the fine model's nodes
  std::size_t fine_dofs = 0;          ///< 3 · nodes
  std::size_t factor_entries = 0;     ///< entries of the fine stiffness's Cholesky factor
  /// Constraint directions dropped because the frames' basis is linearly dependent on the nodes (the Gram matrix
  /// Φᵀ D Φ has a null space): 0 for a well-posed model.
  std::size_t dependent_directions = 0;
  /// DOFs the matrix leaves without a stiffness of their own, which the model must hold at rest: the quadratic
  /// coefficients of a region frame (its region moves affinely, as the fine field on its held nodes does, and a
  /// coefficient that its nodes cannot see, such as a one-voxel layer's curvature across it, would otherwise swing
  /// the field far from the region by its lever arm). dof_count flags.
  std::vector<std::uint8_t> held_dofs;
  std::shared_ptr<const RelaxedField> field; ///< the fine field: consistent loads, fine displacements
  /// With a fine model that has parts (FineModel::parts): K_c split by part, Σ_p K_p = K_c. One entry per fine
  /// part, one per region frame with rigid elements (their ½ V ε:C:ε, on that frame's DOFs, rotating with its
  /// linear coefficients), and last the remainder K_c − Σ (the stiffness that holds directions moving no node,
  /// and round-off), rotating with the mean over the whole object. Empty without parts.
  std::vector<RelaxedPart> parts;
};

/// The bytes that the parts of relaxed_stiffness() hold at most while they are built: the kept fine solves
/// K_FF⁻¹ H and K_FF⁻¹ C'ᵀ (fine DOFs × frame DOFs each, whose combination is the fluctuation of every frame DOF),
/// and the parts' matrices.
std::int64_t relaxed_parts_bytes(std::int64_t fine_dofs, std::int64_t frame_dofs, std::int64_t parts);

/// The linear elastic stiffness of the frames, E(q) = ½ (q − q₀)ᵀ K_c (q − q₀), whose energy is that of the fine
/// displacement field the frames stand for: u = Φq + v with the least elastic energy, where the fluctuation v is
/// zero on the held nodes and D-orthogonal to the frames' basis elsewhere (the frames' field is the fine field's
/// L2 projection).
///
/// The fine model: the object's voxels as 8-node hexahedra with incompatible modes (voxel_hexahedron.hpp; material
/// per voxel; rigid-region voxels stiffened as the samples' energy does), stiffness K and lumped nodal volumes D on
/// the voxel corners. Φ: the frames' displacement basis at the nodes (each node's shape functions the mean of its
/// adjacent inside voxels', weighted by their E). Held nodes: the corners of rigid-region voxels, so a region
/// frame moves its region exactly (x = Φq there); without any, six DOFs that fix the rigid motions. The
/// orthogonality applies to the frames that own no region and are not prescribed (options.fixed_dofs): a region
/// frame's affine part is set by its held nodes and its quadratic part is held at rest (held_dofs); a prescribed frame
/// cannot move to meet a constraint. With F the free fine DOFs, H = (K Φ)_F, C' the independent constraints:
///
///     K_c = Φᵀ K Φ − Hᵀ K_FF⁻¹ H + Wᵀ S'⁻¹ W,   W = C' K_FF⁻¹ H,   S' = C' K_FF⁻¹ C'ᵀ.
///
/// The exact fine solution (rigid on the regions) always lies in this space, so with the loads of `field` the
/// frames' static answer is the L2 projection of the fine one: on a heterogeneous 1D bar between grips, exact
/// whatever frames are added. K_c has the rigid motions in its null space and is never stiffer than the frames'
/// own hexahedral energy ½ (Φq)ᵀ K (Φq). Derivation: docs/derivations/relaxed-stiffness.md.
///
/// Cost: one Cholesky factorisation of the fine stiffness of the free nodes (CHOLMOD through Eigen's
/// CholmodSupernodalLLT, for its dense right-hand sides) and about 2 · #DOFs solves; K_c is dense. Throws
/// InputError naming options.where for a non-positive or non-finite rigid_stiffening.
RelaxedStiffness relaxed_stiffness(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                   const material::MaterialImage& material,
                                   const shape_functions::ShapeFunctions& shape_functions,
                                   const RelaxationOptions& options = {});

/// The same condensation of any fine model (fine_model.hpp; `model` is consumed): the voxels' hexahedra with
/// incompatible modes, as above (voxel_fine_model), or the reference FEM's 20-node hexahedra
/// (model::fem_fine_model). Its nodes of region_of >= 0 are the held nodes.
RelaxedStiffness relaxed_stiffness(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                   FineModel model, const RelaxationOptions& options = {});

} // namespace framesim::energy
