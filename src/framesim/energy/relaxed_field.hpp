#pragma once
/// The fine field of the relaxed stiffness (relaxed_stiffness.hpp): the voxel-scale displacement that the frames'
/// DOFs stand for, its consistent loads, and its values at material points.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framesim/kinematics/frame_type.hpp"

namespace framesim::energy {

/// The fine field of the relaxed model: the least-energy displacement of the fine model (voxel hexahedra) whose
/// L2 projection onto the frames' space is the frames' field, u_fine = X Δq + (a load's own zero-projection part).
/// It gives the consistent generalised forces of fine loads, g = Xᵀ f (with these instead of Φᵀ f the frames'
/// static answer is the L2 projection of the fine solution under the actual load), and the fine displacement of
/// a state, whose values at material points are the model's displacement there. Built by relaxed_stiffness(); it
/// keeps the fine factorisation.
class RelaxedField {
public:
  struct Data;
  explicit RelaxedField(std::unique_ptr<Data> data);
  ~RelaxedField();
  RelaxedField(const RelaxedField&) = delete;
  RelaxedField& operator=(const RelaxedField&) = delete;

  /// 3 · the fine model's nodes (the voxel corners of the object).
  [[nodiscard]] Eigen::Index fine_dofs() const;
  /// The frames' DOF count.
  [[nodiscard]] Eigen::Index dof_count() const;
  /// The fine nodal forces of point forces `forces` (newtons) at material points `points` (rest positions,
  /// metres; each on or in an inside voxel, whose corners take it trilinearly). fine_dofs() entries.
  [[nodiscard]] Eigen::VectorXd spread(std::span<const Eigen::Vector3d> points,
                                       std::span<const Eigen::Vector3d> forces) const;
  /// Xᵀ f for fine nodal forces f (fine_dofs() entries), one fine solve. dof_count() entries.
  [[nodiscard]] Eigen::VectorXd generalised_force(const Eigen::VectorXd& fine_force) const;
  /// Xᵀ spread(points, forces).
  [[nodiscard]] Eigen::VectorXd generalised_force(std::span<const Eigen::Vector3d> points,
                                                  std::span<const Eigen::Vector3d> forces) const;
  /// The fine nodal displacement of the frames' displacement `dq` = q − q_rest (dof_count() entries) under the
  /// fine nodal forces `fine_force` (fine_dofs() entries, or empty for none): Φ dq + v with v the least-energy
  /// fluctuation (zero on held nodes, D-orthogonal to the constrained frames' space), two fine solves.
  [[nodiscard]] Eigen::VectorXd fine_displacement(const Eigen::VectorXd& dq, const Eigen::VectorXd& fine_force) const;
  /// The fine nodal displacement of the corotated relaxed model (CorotatedPartsEnergy) at the frames' DOFs `q`
  /// (rest `rest`, frames of `type`): u = Φ (q − rest) + R_p v(R_pᵀ q − rest) at a node of part p, the fluctuation
  /// of the part's unrotated state turned by its rotation (`part_rotations`, one per fine part, in the order of
  /// RelaxedStiffness::parts); the frames' field itself needs no rotation, being linear in q. One fine solve with
  /// ten right-hand sides (v is linear, so v(R_pᵀ q) = Σ_kl (R_pᵀ)_kl v(E_kl q) for the nine copies E_kl q that put
  /// component l of every 3-vector of q in component k). Needs a stiffness built with parts.
  [[nodiscard]] Eigen::VectorXd rotated_fine_displacement(kinematics::FrameType type, const Eigen::VectorXd& q,
                                                          const Eigen::VectorXd& rest,
                                                          std::span<const Eigen::Matrix3d> part_rotations) const;
  /// For fine nodal forces `fine_force`, the fluctuation's share of the generalised forces of each fine part's
  /// nodes turned by a rotation: per part p that the forces touch (FineModel::node_part), the dofs × 9 matrix of
  /// columns 3a + b, Vᵀ (E'_ab f_p), with f_p the forces on the part's nodes, E'_ab moving each node's component b
  /// into component a, and V = X − Φ the fluctuation. Then Vᵀ (R f_p) = Σ_ab R_ab column(3a + b) for any R. One fine
  /// solve per column. Needs a stiffness built with parts.
  [[nodiscard]] std::vector<std::pair<std::int32_t, Eigen::MatrixXd>>
  turned_fluctuation_forces(const Eigen::VectorXd& fine_force) const;
  /// The displacement of fine nodal displacement `u` at material points `points` (rest positions, as spread()),
  /// trilinear in each voxel. Throws InputError naming where(i) for a point more than a voxel off the object.
  [[nodiscard]] std::vector<Eigen::Vector3d> interpolate(const Eigen::VectorXd& u,
                                                         std::span<const Eigen::Vector3d> points,
                                                         const std::function<std::string(std::size_t)>& where) const;

private:
  std::unique_ptr<Data> m_data;
};

} // namespace framesim::energy
