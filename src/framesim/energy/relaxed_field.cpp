// The fine field of the relaxed model: consistent loads, fine displacements and their values at material points.
#include "framesim/energy/relaxed_field.hpp"

#include <fmt/format.h>

#include "framesim/energy/relaxed_field_data.hpp"

namespace framesim::energy {

RelaxedField::RelaxedField(std::unique_ptr<Data> data) : m_data(std::move(data)) {}
RelaxedField::~RelaxedField() = default;

Eigen::Index RelaxedField::fine_dofs() const {
  return m_data->fine;
}
Eigen::Index RelaxedField::dof_count() const {
  return m_data->coarse;
}

Eigen::VectorXd RelaxedField::spread(std::span<const Eigen::Vector3d> points,
                                     std::span<const Eigen::Vector3d> forces) const {
  FRAMESIM_CHECK(points.size() == forces.size(), "{} points, {} forces", points.size(), forces.size());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m_data->fine);
  std::vector<NodeWeight> nodes;
  for (std::size_t p = 0; p < points.size(); ++p) {
    FRAMESIM_CHECK(m_data->locate(points[p], nodes), "load point [{}, {}, {}] m is off the object", points[p].x(),
                   points[p].y(), points[p].z());
    for (const NodeWeight& n : nodes)
      f.segment<3>(3 * static_cast<Eigen::Index>(n.node)) += n.weight * forces[p];
  }
  return f;
}

Eigen::VectorXd RelaxedField::generalised_force(const Eigen::VectorXd& fine_force) const {
  const Data& d = *m_data;
  FRAMESIM_CHECK(fine_force.size() == d.fine, "{} fine forces for {} fine DOFs", fine_force.size(), d.fine);
  // Xᵀ f = Φᵀ f − Hᵀ y + Wᵀ S'⁻¹ C' y with y = K_FF⁻¹ f_F (docs/derivations/relaxed-stiffness.md).
  const Eigen::MatrixXd y = d.llt.solve(d.free_rows(fine_force));
  Eigen::VectorXd g = d.Phi.transpose() * fine_force;
  g -= d.H.transpose() * y.col(0);
  if (d.B.cols() > 0)
    g += d.W.transpose() * d.S.solve(d.constrain(y)).col(0);
  return g;
}

Eigen::VectorXd RelaxedField::generalised_force(std::span<const Eigen::Vector3d> points,
                                                std::span<const Eigen::Vector3d> forces) const {
  return generalised_force(spread(points, forces));
}

Eigen::VectorXd RelaxedField::fine_displacement(const Eigen::VectorXd& dq, const Eigen::VectorXd& fine_force) const {
  const Data& d = *m_data;
  FRAMESIM_CHECK(dq.size() == d.coarse, "{} DOF displacements for {} DOFs", dq.size(), d.coarse);
  FRAMESIM_CHECK(fine_force.size() == 0 || fine_force.size() == d.fine, "{} fine forces for {} fine DOFs",
                 fine_force.size(), d.fine);
  // The fluctuation's optimality: K_FF v + H dq − f_F + C'ᵀ λ = 0 with C' v = 0, so v = z − K_FF⁻¹ C'ᵀ λ with
  // z = K_FF⁻¹ (f_F − H dq) and S' λ = C' z.
  Eigen::MatrixXd rhs = -(d.H * dq);
  if (fine_force.size() > 0)
    rhs += d.free_rows(fine_force);
  Eigen::MatrixXd v = d.llt.solve(rhs);
  if (d.B.cols() > 0) {
    const Eigen::MatrixXd lambda = d.S.solve(d.constrain(v));
    v -= d.llt.solve(Eigen::MatrixXd(d.DPhiF * (d.B * lambda)));
  }
  Eigen::VectorXd u = d.Phi * dq;
  for (Eigen::Index k = 0; k < d.fine; ++k)
    if (const Eigen::Index f = d.free_of[static_cast<std::size_t>(k)]; f >= 0)
      u(k) += v(f, 0);
  return u;
}

std::vector<Eigen::Vector3d> RelaxedField::interpolate(const Eigen::VectorXd& u,
                                                       std::span<const Eigen::Vector3d> points,
                                                       const std::function<std::string(std::size_t)>& where) const {
  FRAMESIM_CHECK(u.size() == m_data->fine, "{} fine displacements for {} fine DOFs", u.size(), m_data->fine);
  std::vector<Eigen::Vector3d> out(points.size(), Eigen::Vector3d::Zero());
  std::vector<NodeWeight> nodes;
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (!m_data->locate(points[p], nodes))
      throw InputError(fmt::format("{}: point [{:g}, {:g}, {:g}] lies outside the object (more than one voxel from "
                                   "any inside voxel)",
                                   where(p), points[p].x(), points[p].y(), points[p].z()));
    for (const NodeWeight& n : nodes)
      out[p] += n.weight * u.segment<3>(3 * static_cast<Eigen::Index>(n.node));
  }
  return out;
}

} // namespace framesim::energy
