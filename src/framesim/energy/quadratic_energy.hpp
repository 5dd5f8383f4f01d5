#pragma once
/// A quadratic term ½ (q − c)ᵀ H (q − c) with a constant matrix: Rayleigh damping of an implicit Euler step.
#include <utility>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/core/error.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/solve/sparse_patterns.hpp"

namespace framesim::energy {

/// E(q) = ½ (q − c)ᵀ H (q − c), gradient H (q − c), Hessian H. With H = D/h (D = αM + βK the Rayleigh damping
/// matrix, h the time step) and c = q_n, its gradient D (q − q_n)/h = D v_{n+1} is the damping force of a
/// backward Euler step (the dissipation potential of Rayleigh damping, linearised at q_n).
/// `matrix`: symmetric PSD, dof_count()²; set_matrix() must keep the pattern for the solver's symbolic analysis.
class QuadraticEnergy final : public EnergyTerm {
public:
  explicit QuadraticEnergy(Eigen::SparseMatrix<double> matrix)
      : m_matrix(std::move(matrix)), m_centre(Eigen::VectorXd::Zero(m_matrix.rows())) {
    FRAMESIM_CHECK(m_matrix.rows() == m_matrix.cols(), "matrix {}x{}", m_matrix.rows(), m_matrix.cols());
    m_matrix.makeCompressed();
  }
  [[nodiscard]] Eigen::Index dof_count() const override { return m_matrix.rows(); }
  [[nodiscard]] bool quadratic() const override { return true; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override {
    m_work = q - m_centre;
    m_product.noalias() = m_matrix * m_work;
    return 0.5 * m_work.dot(m_product);
  }
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override { return m_matrix * (q - m_centre); }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override { return m_matrix; }
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override {
    m_work = q - m_centre;
    g.noalias() += weight * (m_matrix * m_work);
  }
  [[nodiscard]] bool hessian_products() const override { return true; }
  void add_hessian_times(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double weight,
                         const Eigen::VectorXd& v, Eigen::VectorXd& out) const override {
    add_matrix_times(m_matrix, weight, v, out);
  }
  void add_hessian_values(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override {
    add_matrix_values(m_matrix, weight, slots, values);
  }

  /// Replaces the matrix; after the first Hessian was taken, it must keep the pattern (checked: a Newton solver's
  /// symbolic factorisation and TotalEnergy's scatter maps were made for it).
  void set_matrix(Eigen::SparseMatrix<double> matrix) {
    FRAMESIM_CHECK(matrix.rows() == dof_count() && matrix.cols() == dof_count(), "matrix {}x{}, expected {}",
                   matrix.rows(), matrix.cols(), dof_count());
    matrix.makeCompressed();
    FRAMESIM_CHECK(m_matrix.nonZeros() == 0 || solve::same_pattern(matrix, m_matrix),
                   "quadratic energy: the new matrix ({} entries) has another pattern than the old ({} entries)",
                   matrix.nonZeros(), m_matrix.nonZeros());
    m_matrix = std::move(matrix);
  }
  void set_centre(const Eigen::VectorXd& centre) {
    FRAMESIM_CHECK(centre.size() == dof_count(), "centre has {} entries, expected {}", centre.size(), dof_count());
    m_centre = centre;
  }
  [[nodiscard]] const Eigen::SparseMatrix<double>& matrix() const { return m_matrix; }
  [[nodiscard]] const Eigen::VectorXd& centre() const { return m_centre; }

private:
  Eigen::SparseMatrix<double> m_matrix;
  Eigen::VectorXd m_centre;
  mutable Eigen::VectorXd m_work, m_product; ///< workspaces (no allocation once sized)
};

} // namespace framesim::energy
