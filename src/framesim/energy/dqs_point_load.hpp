#pragma once
/// The potential of constant point forces when some of the points are moved by dual-quaternion skinning.
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/energy_term.hpp"
#include "framesim/kinematics/dqs_map.hpp"

namespace framesim::energy {

/// E(q) = −bᵀ q − Σ_p f_p·x_p(q): the points that DQS and linear blending move alike in the constant generalised force
/// b (as LinearEnergy), the others through kinematics::DqsMap, whose x is not linear in q.
///   gradient = −b − Σ_p J_x,p(q)ᵀ f_p     (exact)
///   Hessian  = 0                           (the load stiffness −Σ_p f_p·∂²x_p/∂q² is dropped: it is indefinite,
///                                           and a Newton step with the exact gradient still converges to the
///                                           exact equilibrium)
/// The pattern is empty, and Hessian products are zero.
class DqsPointLoad final : public EnergyTerm {
public:
  /// `linear_force`: b, map.dof_count() entries; `forces`: one per point of `map`, newtons.
  DqsPointLoad(Eigen::VectorXd linear_force, kinematics::DqsMap map, std::vector<Eigen::Vector3d> forces);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_linear.size(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override {
    return Eigen::SparseMatrix<double>(dof_count(), dof_count());
  }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override {
    return Eigen::SparseMatrix<double>(dof_count(), dof_count());
  }
  void add_hessian_values(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double /*weight*/,
                          std::span<const std::int32_t> /*slots*/, std::span<double> /*values*/) const override {}
  [[nodiscard]] bool hessian_products() const override { return true; }
  void add_hessian_times(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double /*weight*/,
                         const Eigen::VectorXd& /*v*/, Eigen::VectorXd& /*out*/) const override {}

  [[nodiscard]] const kinematics::DqsMap& map() const { return m_map; }

private:
  Eigen::VectorXd m_linear;
  kinematics::DqsMap m_map;
  std::vector<Eigen::Vector3d> m_forces;
};

} // namespace framesim::energy
