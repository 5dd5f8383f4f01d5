#pragma once
/// A term linear in q: the potential of constant generalised forces (gravity, point and region loads).
#include <utility>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/energy_term.hpp"

namespace framesim::energy {

/// E(q) = −fᵀ q with a constant generalised force f (dof_count() entries, newtons for translation DOFs, N·m for
/// the A DOFs). Because x(p) is linear and homogeneous in q, the potential of point forces f_p is exactly
/// −Σ_p f_p·x(p) = −(J_xᵀ f)ᵀ q. Gradient −f, Hessian zero (an empty pattern).
class LinearEnergy final : public EnergyTerm {
public:
  LinearEnergy() = default;
  explicit LinearEnergy(Eigen::VectorXd generalised_force) : m_force(std::move(generalised_force)) {}

  [[nodiscard]] Eigen::Index dof_count() const override { return m_force.size(); }
  [[nodiscard]] bool quadratic() const override { return true; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override { return -m_force.dot(q); }
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& /*q*/) const override { return -m_force; }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override {
    return Eigen::SparseMatrix<double>(m_force.size(), m_force.size());
  }
  void add_gradient(const Eigen::VectorXd& /*q*/, double weight, Eigen::VectorXd& g) const override {
    g.noalias() -= weight * m_force;
  }
  void add_hessian_values(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double /*weight*/,
                          std::span<const std::int32_t> /*slots*/, std::span<double> /*values*/) const override {}
  [[nodiscard]] bool hessian_products() const override { return true; }
  void add_hessian_times(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double /*weight*/,
                         const Eigen::VectorXd& /*v*/, Eigen::VectorXd& /*out*/) const override {} // zero Hessian
  /// f = −gradient.
  [[nodiscard]] const Eigen::VectorXd& generalised_force() const { return m_force; }

private:
  Eigen::VectorXd m_force;
};

} // namespace framesim::energy
