#pragma once
/// One body's objective placed in the stacked DOF vector of several bodies (simulation::World).
#include <cstdint>
#include <span>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/energy_term.hpp"
#include "framesim/solve/objective.hpp"

namespace framesim::energy {

/// E(q) = E_b(q[offset, offset + n)): the objective `inner` of one body (n = inner.size() DOFs) as a term of the
/// stacked DOFs of several bodies (`total` entries). Its Hessian is the body's, shifted to the diagonal block at
/// `offset`; shifting rows and columns alike keeps the order of the stored entries, so the body's own assembly
/// writes straight into the stacked pattern. max_step() is the body's. `inner` must outlive this term; its pattern
/// must not change afterwards.
class StackedTerm final : public EnergyTerm {
public:
  StackedTerm(const solve::Objective& inner, Eigen::Index offset, Eigen::Index total);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_total; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  [[nodiscard]] double max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const override;
  [[nodiscard]] bool quadratic() const override { return m_inner->quadratic(); }

  [[nodiscard]] Eigen::Index offset() const { return m_offset; }
  [[nodiscard]] Eigen::Index size() const { return m_inner->size(); }

private:
  /// q's segment of the body, in m_segment.
  const Eigen::VectorXd& segment(const Eigen::VectorXd& q) const;
  /// The body's matrix `A` shifted to the diagonal block at m_offset of a total × total matrix.
  [[nodiscard]] Eigen::SparseMatrix<double> shifted(const Eigen::SparseMatrix<double>& A) const;

  const solve::Objective* m_inner;
  Eigen::Index m_offset = 0;
  Eigen::Index m_total = 0;
  mutable Eigen::VectorXd m_segment, m_step, m_gradient;
};

} // namespace framesim::energy
