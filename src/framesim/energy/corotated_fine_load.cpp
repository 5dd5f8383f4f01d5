// A dead load on the corotated fine field.
#include "framesim/energy/corotated_fine_load.hpp"

#include "framesim/core/error.hpp"
#include "framesim/core/tensor_layout.hpp"
#include "framesim/energy/frame_vectors.hpp"

namespace framesim::energy {
namespace {

/// Σ_b x_b y_bᵀ over the 3-vectors b of two DOF vectors of frames of `type` (translations and columns of Q).
Eigen::Matrix3d outer_sum(kinematics::FrameType type, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (Eigen::Index base = 0; base < x.size(); base += dofs)
    for (int v = 0; v <= monomials; ++v) {
      const auto index = [&](int c) { return frame_vector_dof(base, monomials, v, c); };
      const Eigen::Vector3d a(x(index(0)), x(index(1)), x(index(2)));
      const Eigen::Vector3d b(y(index(0)), y(index(1)), y(index(2)));
      sum += a * b.transpose();
    }
  return sum;
}

} // namespace

CorotatedFineLoad::CorotatedFineLoad(kinematics::FrameType type, Eigen::VectorXd rest,
                                     std::shared_ptr<const CorotatedPartsEnergy> parts, const RelaxedField& field,
                                     const Eigen::VectorXd& fine_force)
    : m_type(type), m_rest(std::move(rest)), m_parts(std::move(parts)), m_linear(field.generalised_force(fine_force)),
      m_turned(field.turned_fluctuation_forces(fine_force)) {
  FRAMESIM_CHECK(m_parts && m_parts->dof_count() == m_rest.size() && field.dof_count() == m_rest.size(),
                 "a corotated load of {} DOFs", m_rest.size());
  // Φᵀ f = Xᵀ f − Vᵀ f, and Vᵀ f = Σ_p Σ_a column(3a + a) of the turned forces (R = I).
  m_frames_force = m_linear;
  for (const auto& [part, h] : m_turned)
    for (int a = 0; a < 3; ++a)
      m_frames_force -= h.col(4 * a);
  m_y.resize(m_rest.size());
  m_z.resize(m_rest.size());
}

double CorotatedFineLoad::value(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == dof_count(), "{} DOFs for {}", q.size(), dof_count());
  double work = m_frames_force.dot(q - m_rest);
  for (const auto& [part, h] : m_turned) {
    const Eigen::Matrix3d R = m_parts->part_rotation(static_cast<std::size_t>(part), q).R;
    turn_dofs(m_type, q, R.transpose(), m_y);
    m_y -= m_rest;
    m_s.noalias() = h.transpose() * m_y; // s(3a + b) = h_ab · y
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        work += R(b, a) * m_s(3 * a + b);
  }
  return -work;
}

Eigen::VectorXd CorotatedFineLoad::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

void CorotatedFineLoad::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  FRAMESIM_CHECK(q.size() == dof_count() && g.size() == dof_count(), "{} DOFs, {} gradient entries for {}", q.size(),
                 g.size(), dof_count());
  g.noalias() -= weight * m_frames_force;
  for (const auto& [part, h] : m_turned) {
    const auto p = static_cast<std::size_t>(part);
    const CorotatedPartsEnergy::PartRotation rotation = m_parts->part_rotation(p, q);
    const Eigen::Matrix3d& R = rotation.R;
    turn_dofs(m_type, q, R.transpose(), m_y);
    m_y -= m_rest;
    m_s.noalias() = h.transpose() * m_y;
    m_z.setZero(); // ∂W_p/∂y = Σ_ab R(b, a) h_ab
    Eigen::Matrix3d dW_dR = Eigen::Matrix3d::Zero();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        m_z.noalias() += R(b, a) * h.col(3 * a + b);
        dW_dR(b, a) += m_s(3 * a + b);
      }
    dW_dR += outer_sum(m_type, q, m_z); // through y = Rᵀ q
    turn_dofs(m_type, m_z, R, m_y);
    g.noalias() -= weight * m_y;
    const Vector9d dW_dF = rotation.dR_dF.transpose() * flatten(dW_dR);
    m_parts->add_part_gradient_transpose(p, dW_dF, -weight, g);
  }
}

Eigen::SparseMatrix<double> CorotatedFineLoad::hessian(const Eigen::VectorXd& /*q*/) const {
  return hessian_pattern();
}

Eigen::SparseMatrix<double> CorotatedFineLoad::hessian_pattern() const {
  Eigen::SparseMatrix<double> empty(dof_count(), dof_count());
  empty.makeCompressed();
  return empty;
}

void CorotatedFineLoad::add_hessian_values(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double /*weight*/,
                                           std::span<const std::int32_t> slots, std::span<double> /*values*/) const {
  FRAMESIM_CHECK(slots.empty(), "{} slots for an empty Hessian", slots.size());
}

} // namespace framesim::energy
