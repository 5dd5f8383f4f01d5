#include "framesim/contact/body_friction_energy.hpp"

#include <algorithm>
#include <map>
#include <tuple>

#include "framesim/contact/friction_smoothing.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/kinematics/frame_type.hpp"

namespace framesim::contact {

BodyFrictionEnergy::BodyFrictionEnergy(const BodyContactEnergy& contact, double friction, double epsilon)
    : BodyFrictionEnergy(contact, std::vector<double>(contact.surfaces().size() * contact.surfaces().size(), friction),
                         epsilon) {}

BodyFrictionEnergy::BodyFrictionEnergy(const BodyContactEnergy& contact, std::vector<double> friction, double epsilon)
    : m_contact(&contact), m_bodies(contact.surfaces().size()), m_friction(std::move(friction)), m_epsilon(epsilon) {
  FRAMESIM_CHECK(m_friction.size() == m_bodies * m_bodies, "{} friction coefficients for {} bodies", m_friction.size(),
                 m_bodies);
  FRAMESIM_CHECK(epsilon > 0.0, "body friction ε {}", epsilon);
  for (std::size_t a = 0; a < m_bodies; ++a)
    for (std::size_t b = 0; b < m_bodies; ++b)
      FRAMESIM_CHECK(m_friction[a * m_bodies + b] >= 0.0 &&
                         m_friction[a * m_bodies + b] == m_friction[b * m_bodies + a],
                     "body friction μ between bodies {} and {}: {} (and {} the other way)", a, b,
                     m_friction[a * m_bodies + b], m_friction[b * m_bodies + a]);
  m_positions = contact.block_pattern().assembled_positions();
}

std::vector<std::vector<Eigen::Vector3d>> BodyFrictionEnergy::positions(const Eigen::VectorXd& q) const {
  const auto& surfaces = m_contact->surfaces();
  std::vector<std::vector<Eigen::Vector3d>> x(surfaces.size());
  for (std::size_t b = 0; b < surfaces.size(); ++b) {
    const kinematics::LinearMap& map = surfaces[b].points.map;
    x[b] = map.points(Eigen::VectorXd(q.segment(surfaces[b].dof_offset, map.dof_count())));
  }
  return x;
}

Eigen::Vector3d BodyFrictionEnergy::sliding(const Lagged& l, const std::vector<std::vector<Eigen::Vector3d>>& x) const {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int c = 0; c < 4; ++c)
    s += l.gamma[static_cast<std::size_t>(c)] *
         x[static_cast<std::size_t>(l.corners[static_cast<std::size_t>(c)].first)]
          [static_cast<std::size_t>(l.corners[static_cast<std::size_t>(c)].second)];
  return l.P * (s - l.reference);
}

void BodyFrictionEnergy::lag(const Eigen::VectorXd& q) {
  m_lagged.clear();
  if (std::all_of(m_friction.begin(), m_friction.end(), [](double mu) { return mu == 0.0; }))
    return;
  const auto x = positions(q);
  const auto& surfaces = m_contact->surfaces();
  // Pairs of one point whose closest points are the same vertex or edge of the other surface (through different
  // triangles) slide alike: one lagged pair carries their summed normal force.
  using Key = std::tuple<std::int32_t, std::int32_t, std::int32_t, std::array<std::int32_t, 3>>;
  std::map<Key, std::size_t> merged;
  for (const BodyContactEnergy::ActivePair& a : m_contact->active_pairs(q)) {
    Lagged l;
    const auto& t = surfaces[static_cast<std::size_t>(a.triangle_body)].triangles[static_cast<std::size_t>(a.triangle)];
    l.corners = {{{a.point_body, a.point}, {a.triangle_body, t[0]}, {a.triangle_body, t[1]}, {a.triangle_body, t[2]}}};
    l.gamma = {1.0, -a.barycentric.x(), -a.barycentric.y(), -a.barycentric.z()};
    const double mu = friction(a.point_body, a.triangle_body);
    if (mu == 0.0)
      continue;
    l.mu_lambda = mu * a.normal_force;
    Key key{a.point_body, a.point, a.triangle_body, {-1, -1, -1}};
    for (std::size_t v = 0; v < 3; ++v)
      if (l.gamma[v + 1] != 0.0)
        std::get<3>(key)[v] = t[v];
    std::sort(std::get<3>(key).begin(), std::get<3>(key).end());
    if (const auto it = merged.find(key); it != merged.end()) {
      m_lagged[it->second].mu_lambda += l.mu_lambda;
      continue;
    }
    merged.emplace(key, m_lagged.size());
    l.P = Eigen::Matrix3d::Identity() - a.normal * a.normal.transpose();
    l.reference.setZero();
    for (int c = 0; c < 4; ++c)
      l.reference += l.gamma[static_cast<std::size_t>(c)] *
                     x[static_cast<std::size_t>(l.corners[static_cast<std::size_t>(c)].first)]
                      [static_cast<std::size_t>(l.corners[static_cast<std::size_t>(c)].second)];
    m_lagged.push_back(l);
  }
}

double BodyFrictionEnergy::value(const Eigen::VectorXd& q) const {
  if (m_lagged.empty())
    return 0.0;
  const auto x = positions(q);
  double sum = 0.0;
  for (const Lagged& l : m_lagged)
    sum += l.mu_lambda * friction_f0(sliding(l, x).norm(), m_epsilon);
  return sum;
}

Eigen::VectorXd BodyFrictionEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

void BodyFrictionEnergy::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  if (m_lagged.empty())
    return;
  const auto x = positions(q);
  const auto& surfaces = m_contact->surfaces();
  for (const Lagged& l : m_lagged) {
    const Eigen::Vector3d u = sliding(l, x);
    const Eigen::Vector3d f = weight * l.mu_lambda * friction_f1_over_y(u.norm(), m_epsilon) * (l.P * u);
    for (int c = 0; c < 4; ++c) {
      const auto [body, point] = l.corners[static_cast<std::size_t>(c)];
      const ContactSurface& s = surfaces[static_cast<std::size_t>(body)];
      auto segment = g.segment(s.dof_offset, s.points.map.dof_count());
      s.points.map.add_point_transpose_times(static_cast<std::size_t>(point), l.gamma[static_cast<std::size_t>(c)] * f,
                                             segment);
    }
  }
}

std::vector<Eigen::Vector3d> BodyFrictionEnergy::totals(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Vector3d> out(m_contact->surfaces().size(), Eigen::Vector3d::Zero());
  if (m_lagged.empty())
    return out;
  const auto x = positions(q);
  for (const Lagged& l : m_lagged) {
    const Eigen::Vector3d u = sliding(l, x);
    const Eigen::Vector3d f = -l.mu_lambda * friction_f1_over_y(u.norm(), m_epsilon) * (l.P * u);
    for (int c = 0; c < 4; ++c)
      out[static_cast<std::size_t>(l.corners[static_cast<std::size_t>(c)].first)] +=
          l.gamma[static_cast<std::size_t>(c)] * f;
  }
  return out;
}

Eigen::SparseMatrix<double> BodyFrictionEnergy::hessian_pattern() const {
  return m_contact->hessian_pattern();
}

Eigen::SparseMatrix<double> BodyFrictionEnergy::hessian(const Eigen::VectorXd& q) const {
  return energy::hessian_from_values(*this, q);
}

void BodyFrictionEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent /*tangent*/, double weight,
                                            std::span<const std::int32_t> slots, std::span<double> values) const {
  FRAMESIM_CHECK(slots.size() == m_positions.size(), "{} slots for a friction pattern of {} entries", slots.size(),
                 m_positions.size());
  if (m_lagged.empty())
    return;
  const auto x = positions(q);
  const energy::BlockPattern& pattern = m_contact->block_pattern();
  m_blocks.assign(pattern.value_count(), 0.0);
  // Per pair the point–point blocks γ_a γ_b K of Γᵀ K Γ, then Jᵀ (K J) once per (point, frame).
  PointHessianAssembler& assembler = m_contact->assembler();
  for (const Lagged& l : m_lagged) {
    const Eigen::Vector3d u = sliding(l, x);
    const double y = u.norm();
    Eigen::Matrix3d H = l.mu_lambda * friction_f1_over_y(y, m_epsilon) * l.P;
    if (y > 0.0)
      H += l.mu_lambda * friction_f2_over_y3(y, m_epsilon) * u * u.transpose();
    const Eigen::Matrix3d K = l.P * H * l.P; // u = P Γ X: the chain through P
    for (std::size_t a = 0; a < 4; ++a)
      for (std::size_t b = 0; b < 4; ++b)
        if (l.gamma[a] != 0.0 && l.gamma[b] != 0.0) // a vertex the pair's region leaves out
          assembler.add(l.corners[a].first, static_cast<std::size_t>(l.corners[a].second), l.corners[b].first,
                        static_cast<std::size_t>(l.corners[b].second), l.gamma[a] * l.gamma[b] * K);
  }
  assembler.add_to(pattern, m_blocks);
  for (std::size_t v = 0; v < m_blocks.size(); ++v) {
    const std::int32_t slot = slots[static_cast<std::size_t>(m_positions[v])];
    if (slot >= 0 && m_blocks[v] != 0.0)
      values[static_cast<std::size_t>(slot)] += weight * m_blocks[v];
  }
}

} // namespace framesim::contact
