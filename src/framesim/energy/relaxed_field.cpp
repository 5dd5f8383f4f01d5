// The fine field of the relaxed model: consistent loads, fine displacements and their values at material points.
#include "framesim/energy/relaxed_field.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "framesim/energy/frame_vectors.hpp"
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

Eigen::MatrixXd turned_copies(kinematics::FrameType type, const Eigen::VectorXd& q) {
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  FRAMESIM_CHECK(q.size() % dofs == 0, "{} DOFs for frames of {}", q.size(), dofs);
  Eigen::MatrixXd columns = Eigen::MatrixXd::Zero(q.size(), 9);
  for (Eigen::Index base = 0; base < q.size(); base += dofs)
    for (int v = 0; v <= monomials; ++v) {
      const auto index = [&](int c) { return frame_vector_dof(base, monomials, v, c); };
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          columns(index(k), 3 * k + l) = q(index(l));
    }
  return columns;
}

Eigen::VectorXd RelaxedField::rotated_fine_displacement(kinematics::FrameType type, const Eigen::VectorXd& q,
                                                        const Eigen::VectorXd& rest,
                                                        std::span<const Eigen::Matrix3d> part_rotations) const {
  const Data& d = *m_data;
  FRAMESIM_CHECK(q.size() == d.coarse && rest.size() == d.coarse, "{} DOFs and {} rest DOFs for {} DOFs", q.size(),
                 rest.size(), d.coarse);
  FRAMESIM_CHECK(!d.node_part.empty() && d.rest_turned.cols() == 9,
                 "a rotated fine field of a relaxed stiffness without parts");
  // R_pᵀ q − rest = Σ_kl (R_pᵀ)_kl E_kl Δq + Σ_kl (R_pᵀ − I)_kl E_kl rest: both vanish at rest, so the rest state
  // has exactly zero displacement; v(E_kl rest) is kept from the precomputation.
  const Eigen::VectorXd dq = q - rest;
  const Eigen::MatrixXd v = d.fluctuation(turned_copies(type, dq));
  Eigen::VectorXd u = d.Phi * dq;
  for (Eigen::Index n = 0; 3 * n < d.fine; ++n) {
    const std::int32_t part = d.node_part[static_cast<std::size_t>(n)];
    if (part < 0)
      continue; // held, or in no part's element: no fluctuation
    FRAMESIM_CHECK(static_cast<std::size_t>(part) < part_rotations.size(), "part {} of {} rotations", part,
                   part_rotations.size());
    const Eigen::Matrix3d& R = part_rotations[static_cast<std::size_t>(part)];
    Eigen::Vector3d local = Eigen::Vector3d::Zero(); // v(R_pᵀ q − rest) at the node
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index f = d.free_of[static_cast<std::size_t>(3 * n + c)];
      if (f < 0)
        continue;
      double value = 0.0;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          value += R(l, k) * v(f, 3 * k + l) + (R(l, k) - (k == l ? 1.0 : 0.0)) * d.rest_turned(f, 3 * k + l);
      local(c) = value;
    }
    u.segment<3>(3 * n) += R * local;
  }
  return u;
}

std::vector<std::pair<std::int32_t, Eigen::MatrixXd>>
RelaxedField::turned_fluctuation_forces(const Eigen::VectorXd& fine_force) const {
  const Data& d = *m_data;
  FRAMESIM_CHECK(fine_force.size() == d.fine, "{} fine forces for {} fine DOFs", fine_force.size(), d.fine);
  FRAMESIM_CHECK(!d.node_part.empty(), "turned forces of a relaxed stiffness without parts");
  std::vector<std::int32_t> parts;
  for (std::size_t n = 0; n < d.node_part.size(); ++n)
    if (d.node_part[n] >= 0 && !fine_force.segment<3>(3 * static_cast<Eigen::Index>(n)).isZero(0.0) &&
        std::find(parts.begin(), parts.end(), d.node_part[n]) == parts.end())
      parts.push_back(d.node_part[n]);
  std::sort(parts.begin(), parts.end());
  std::vector<std::pair<std::int32_t, Eigen::MatrixXd>> out;
  constexpr std::size_t PARTS_PER_SOLVE = 7; // 63 right-hand sides
  for (std::size_t first = 0; first < parts.size(); first += PARTS_PER_SOLVE) {
    const std::size_t count = std::min(PARTS_PER_SOLVE, parts.size() - first);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(d.free, static_cast<Eigen::Index>(9 * count));
    for (std::size_t n = 0; n < d.node_part.size(); ++n) {
      const auto it = std::find(parts.begin() + static_cast<std::ptrdiff_t>(first),
                                parts.begin() + static_cast<std::ptrdiff_t>(first + count), d.node_part[n]);
      if (it == parts.begin() + static_cast<std::ptrdiff_t>(first + count))
        continue;
      const auto column = static_cast<Eigen::Index>(9 * (it - parts.begin() - static_cast<std::ptrdiff_t>(first)));
      for (int a = 0; a < 3; ++a)
        if (const Eigen::Index f = d.free_of[3 * n + static_cast<std::size_t>(a)]; f >= 0)
          for (int b = 0; b < 3; ++b)
            rhs(f, column + 3 * a + b) = fine_force(3 * static_cast<Eigen::Index>(n) + b);
    }
    // Vᵀ g = −Hᵀ y + Wᵀ S'⁻¹ C' y with y = K_FF⁻¹ g_F (generalised_force() without its Φᵀ g).
    const Eigen::MatrixXd y = d.llt.solve(rhs);
    Eigen::MatrixXd h = -(d.H.transpose() * y);
    if (d.B.cols() > 0)
      h += d.W.transpose() * d.S.solve(d.constrain(y));
    for (std::size_t k = 0; k < count; ++k)
      out.emplace_back(parts[first + k], h.middleCols(static_cast<Eigen::Index>(9 * k), 9));
  }
  return out;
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
