#pragma once
/// The inertia term of an implicit Euler step.
#include <utility>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/core/error.hpp"
#include "framesim/energy/energy_term.hpp"

namespace framesim::energy {

/// E(q) = ½ h⁻² (q − q̃)ᵀ M (q − q̃) (docs/derivations/time-stepping.md; implicit Euler as a minimisation, PolyFEM's
/// ImplicitEuler): minimising it plus the potentials gives M (q − q̃)/h² = f(q), with q̃ = q_n + h v_n set by the
/// integrator before each step. `mass`: mass_matrix(), symmetric PSD; `time_step`: h > 0, seconds.
/// Gradient M (q − q̃)/h², Hessian M/h² (constant).
class InertiaEnergy final : public EnergyTerm {
public:
  InertiaEnergy(Eigen::SparseMatrix<double> mass, double time_step)
      : m_mass(std::move(mass)), m_time_step(time_step), m_x_tilde(Eigen::VectorXd::Zero(m_mass.rows())) {
    FRAMESIM_CHECK(m_mass.rows() == m_mass.cols(), "mass matrix {}x{}", m_mass.rows(), m_mass.cols());
    FRAMESIM_CHECK(time_step > 0.0, "time step {}", time_step);
    m_mass.makeCompressed();
  }

  [[nodiscard]] Eigen::Index dof_count() const override { return m_mass.rows(); }
  [[nodiscard]] bool quadratic() const override { return true; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override {
    m_work = q - m_x_tilde;
    m_product.noalias() = m_mass * m_work;
    return 0.5 * m_work.dot(m_product) / (m_time_step * m_time_step);
  }
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override {
    m_work = q - m_x_tilde;
    g.noalias() += (weight / (m_time_step * m_time_step)) * (m_mass * m_work);
  }
  void add_hessian_values(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override {
    add_matrix_values(m_mass, weight / (m_time_step * m_time_step), slots, values);
  }
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
    return m_mass * (q - m_x_tilde) / (m_time_step * m_time_step);
  }
  [[nodiscard]] bool hessian_products() const override { return true; }
  void add_hessian_times(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double weight,
                         const Eigen::VectorXd& v, Eigen::VectorXd& out) const override {
    FRAMESIM_CHECK(v.size() == dof_count() && out.size() == dof_count(), "{} and {} entries for {} DOFs", v.size(),
                   out.size(), dof_count());
    out.noalias() += (weight / (m_time_step * m_time_step)) * (m_mass * v);
  }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override {
    return m_mass / (m_time_step * m_time_step);
  }

  /// q̃, dof_count() entries (the predicted DOFs q_n + h v_n).
  void set_x_tilde(const Eigen::VectorXd& x_tilde) {
    FRAMESIM_CHECK(x_tilde.size() == dof_count(), "x_tilde has {} entries, expected {}", x_tilde.size(), dof_count());
    m_x_tilde = x_tilde;
  }
  [[nodiscard]] const Eigen::VectorXd& x_tilde() const { return m_x_tilde; }
  [[nodiscard]] double time_step() const { return m_time_step; }
  /// A new h (> 0, checked) for the next evaluations (the viewer's time-step slider).
  void set_time_step(double time_step) {
    FRAMESIM_CHECK(time_step > 0.0, "time step {}", time_step);
    m_time_step = time_step;
  }

private:
  Eigen::SparseMatrix<double> m_mass;
  double m_time_step;
  Eigen::VectorXd m_x_tilde;
  mutable Eigen::VectorXd m_work, m_product; ///< workspaces (no allocation once sized)
};

} // namespace framesim::energy
