#pragma once
/// The fine field of the relaxed stiffness (relaxed_stiffness.hpp): the voxel-scale displacement that the frames'
/// DOFs stand for, its consistent loads, and its values at material points.
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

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
  /// The displacement of fine nodal displacement `u` at material points `points` (rest positions, as spread()),
  /// trilinear in each voxel. Throws InputError naming where(i) for a point more than a voxel off the object.
  [[nodiscard]] std::vector<Eigen::Vector3d> interpolate(const Eigen::VectorXd& u,
                                                         std::span<const Eigen::Vector3d> points,
                                                         const std::function<std::string(std::size_t)>& where) const;

private:
  std::unique_ptr<Data> m_data;
};

} // namespace framesim::energy
