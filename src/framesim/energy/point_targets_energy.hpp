#pragma once
/// Stiff springs holding a set of material points at prescribed positions (the penalty boundary condition).
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/core/error.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/kinematics/linear_map.hpp"

namespace framesim::energy {

/// E(q) = ½ k Σ_p m_p |x_p(q) − y_p|²: a zero-length spring from each point of `map` to its target y_p, with
/// stiffness k·m_p (N/m) proportional to the point's amount m_p (mass or volume), so the penalty does not depend
/// on the voxel size the way a per-point constant would. Gradient k J_xᵀ diag(m) (x − y), Hessian
/// k J_xᵀ diag(m) J_x (constant, one block per frame pair sharing a point). Targets start at the rest positions.
/// `amounts`: map.point_count() values >= 0; `stiffness`: k >= 0 (N/m per unit amount).
class PointTargetsEnergy final : public EnergyTerm {
public:
  PointTargetsEnergy(kinematics::LinearMap map, std::span<const double> amounts, double stiffness);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_map.dof_count(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override { return m_hessian; }
  void add_hessian_values(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override {
    add_matrix_values(m_hessian, weight, slots, values);
  }
  [[nodiscard]] bool hessian_products() const override { return true; }
  void add_hessian_times(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double weight,
                         const Eigen::VectorXd& v, Eigen::VectorXd& out) const override {
    add_matrix_times(m_hessian, weight, v, out);
  }

  /// The held points (rest positions and influences).
  [[nodiscard]] const kinematics::LinearMap& map() const { return m_map; }
  /// Sets the targets, map().point_count() positions, metres.
  void set_targets(std::vector<Eigen::Vector3d> targets);
  [[nodiscard]] const std::vector<Eigen::Vector3d>& targets() const { return m_targets; }
  [[nodiscard]] double stiffness() const { return m_stiffness; }
  /// Largest |x_p(q) − y_p|, metres: how far the penalty lets the points drift.
  [[nodiscard]] double max_violation(const Eigen::VectorXd& q) const;

private:
  kinematics::LinearMap m_map;
  std::vector<double> m_amounts;
  double m_stiffness = 0.0;
  std::vector<Eigen::Vector3d> m_targets;
  Eigen::SparseMatrix<double> m_hessian;
};

} // namespace framesim::energy
