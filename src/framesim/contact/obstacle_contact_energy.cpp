#include "framesim/contact/obstacle_contact_energy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "framesim/contact/barrier.hpp"
#include "framesim/contact/conservative_advancement.hpp"
#include "framesim/contact/friction_smoothing.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/project_psd.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/kinematics/frame_type.hpp"

namespace framesim::contact {

ObstacleContactEnergy::ObstacleContactEnergy(CollisionPoints points, std::vector<ObstacleContact> obstacles,
                                             ContactParameters parameters)
    : m_points(std::move(points)), m_obstacles(std::move(obstacles)), m_parameters(parameters) {
  FRAMESIM_CHECK(m_points.areas.size() == m_points.map.point_count(), "{} areas for {} collision points",
                 m_points.areas.size(), m_points.map.point_count());
  FRAMESIM_CHECK(parameters.dhat > 0.0 && parameters.stiffness > 0.0 && parameters.friction_smoothing > 0.0,
                 "contact parameters d̂ {}, κ {}, ε {} must be > 0", parameters.dhat, parameters.stiffness,
                 parameters.friction_smoothing);
  for (const ObstacleContact& o : m_obstacles)
    FRAMESIM_CHECK(o.obstacle != nullptr && o.friction >= 0.0, "an obstacle is null or has friction {}", o.friction);
  const kinematics::LinearMap& map = m_points.map;
  const int n = kinematics::dof_count(map.frame_type());
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (std::size_t p = 0; p < map.point_count(); ++p)
    for (int a = 0; a < map.influence_count(p); ++a)
      for (int b = a; b < map.influence_count(p); ++b)
        pairs.emplace_back(map.frame(p, a), map.frame(p, b));
  m_pattern = energy::BlockPattern(map.frame_count(), n, pairs);
  m_positions = m_pattern.assembled_positions();
  m_lagged_start.assign(map.point_count() + 1, 0);
}

void ObstacleContactEnergy::set_time(double time) {
  m_time = time;
  for (Lagged& l : m_lagged)
    l.reference = l.lagged_point + m_obstacles[static_cast<std::size_t>(l.obstacle)].obstacle->displacement(
                                       l.lagged_point, m_lag_time, m_time);
}

void ObstacleContactEnergy::clear_friction() {
  m_lagged.clear();
  std::fill(m_lagged_start.begin(), m_lagged_start.end(), 0);
}

void ObstacleContactEnergy::lag_friction(const Eigen::VectorXd& q, double time) {
  clear_friction();
  m_lag_time = time;
  const std::vector<Eigen::Vector3d> x = m_points.map.points(q);
  const double kappa = m_parameters.stiffness;
  for (std::size_t p = 0; p < x.size(); ++p) {
    for (std::size_t o = 0; o < m_obstacles.size(); ++o) {
      if (m_obstacles[o].friction == 0.0)
        continue;
      const SignedDistance d = m_obstacles[o].obstacle->distance(x[p], time);
      if (!(d.value < m_parameters.dhat) || !(d.value > 0.0))
        continue;
      Lagged l;
      l.point = static_cast<std::int32_t>(p);
      l.obstacle = static_cast<std::int32_t>(o);
      l.normal_force = -kappa * m_points.areas[p] * barrier_first_derivative(d.value, m_parameters.dhat);
      const double g = d.gradient.norm();
      l.normal = g > 0.0 ? Eigen::Vector3d(d.gradient / g) : Eigen::Vector3d::UnitZ();
      l.lagged_point = x[p];
      m_lagged.push_back(l);
    }
    m_lagged_start[p + 1] = m_lagged.size();
  }
  set_time(m_time);
}

double ObstacleContactEnergy::point_terms(std::size_t p, const Eigen::Vector3d& x, Eigen::Vector3d* force_gradient,
                                          Eigen::Matrix3d* K, double* barrier_part) const {
  const double dhat = m_parameters.dhat;
  const double weight = m_parameters.stiffness * m_points.areas[p];
  double energy = 0.0;
  if (force_gradient != nullptr)
    force_gradient->setZero();
  if (K != nullptr)
    K->setZero();
  for (const ObstacleContact& o : m_obstacles) {
    const SignedDistance d = o.obstacle->distance(x, m_time);
    if (d.value >= dhat)
      continue;
    if (!(d.value > 0.0))
      return std::numeric_limits<double>::infinity();
    energy += weight * barrier(d.value, dhat);
    if (force_gradient != nullptr || K != nullptr) {
      const double b1 = barrier_first_derivative(d.value, dhat);
      if (force_gradient != nullptr)
        *force_gradient += weight * b1 * d.gradient;
      if (K != nullptr) {
        const double b2 = barrier_second_derivative(d.value, dhat);
        *K += core::project_psd<3>(weight * (b2 * d.gradient * d.gradient.transpose() + b1 * d.hessian));
      }
    }
  }
  if (barrier_part != nullptr)
    *barrier_part = energy;
  const double eps = m_parameters.friction_smoothing;
  for (std::size_t i = m_lagged_start[p]; i < m_lagged_start[p + 1]; ++i) {
    const Lagged& l = m_lagged[i];
    const double mu_lambda = m_obstacles[static_cast<std::size_t>(l.obstacle)].friction * l.normal_force;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - l.normal * l.normal.transpose();
    const Eigen::Vector3d u = P * (x - l.reference);
    const double y = u.norm();
    energy += mu_lambda * friction_f0(y, eps);
    if (force_gradient != nullptr)
      *force_gradient += mu_lambda * friction_f1_over_y(y, eps) * u;
    if (K != nullptr) {
      *K += mu_lambda * friction_f1_over_y(y, eps) * P;
      if (y > 0.0) // the u uᵀ term vanishes with y (|u uᵀ| / y = y)
        *K += mu_lambda * friction_f2_over_y3(y, eps) * u * u.transpose();
    }
  }
  return energy;
}

double ObstacleContactEnergy::value(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Vector3d> x = m_points.map.points(q);
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, x.size(), 256), 0.0,
      [&](const tbb::blocked_range<std::size_t>& range, double sum) {
        for (std::size_t p = range.begin(); p != range.end(); ++p)
          sum += point_terms(p, x[p], nullptr, nullptr, nullptr);
        return sum;
      },
      std::plus<>());
}

double ObstacleContactEnergy::barrier_energy(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Vector3d> x = m_points.map.points(q);
  double sum = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p) {
    double barrier_part = 0.0;
    point_terms(p, x[p], nullptr, nullptr, &barrier_part);
    sum += barrier_part;
  }
  return sum;
}

Eigen::VectorXd ObstacleContactEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

void ObstacleContactEnergy::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  const std::vector<Eigen::Vector3d> x = m_points.map.points(q);
  std::vector<Eigen::Vector3d> f(x.size(), Eigen::Vector3d::Zero());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, x.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t p = r.begin(); p != r.end(); ++p)
      point_terms(p, x[p], &f[p], nullptr, nullptr);
  });
  for (std::size_t p = 0; p < x.size(); ++p)
    if (!f[p].isZero(0.0))
      m_points.map.add_point_transpose_times(p, weight * f[p], g);
}

Eigen::SparseMatrix<double> ObstacleContactEnergy::hessian_pattern() const {
  const std::vector<double> zeros(m_pattern.value_count(), 0.0);
  Eigen::SparseMatrix<double> H = m_pattern.assemble(zeros);
  H.makeCompressed();
  return H;
}

Eigen::SparseMatrix<double> ObstacleContactEnergy::hessian(const Eigen::VectorXd& q) const {
  return energy::hessian_from_values(*this, q);
}

void ObstacleContactEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent /*tangent*/, double weight,
                                               std::span<const std::int32_t> slots, std::span<double> values) const {
  FRAMESIM_CHECK(slots.size() == m_positions.size(), "{} slots for a contact pattern of {} entries", slots.size(),
                 m_positions.size());
  const kinematics::LinearMap& map = m_points.map;
  const std::vector<Eigen::Vector3d> x = map.points(q);
  m_point_K.resize(x.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, x.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t p = r.begin(); p != r.end(); ++p)
      point_terms(p, x[p], nullptr, &m_point_K[p], nullptr);
  });
  // Only points within d̂ of an obstacle (or with friction) contribute; Jᵀ K J through the Kronecker structure of
  // the point Jacobian (PointHessianAssembler), not dense n × 3 · 3 × n products per frame pair.
  if (m_assembler.maps().size() != 1 || m_assembler.maps().front() != &map)
    m_assembler = PointHessianAssembler({&map}, {0});
  m_assembler.clear();
  for (std::size_t p = 0; p < x.size(); ++p)
    if (!m_point_K[p].isZero(0.0))
      m_assembler.add(0, p, 0, p, m_point_K[p]);
  if (m_assembler.empty())
    return;
  m_blocks.assign(m_pattern.value_count(), 0.0);
  m_assembler.add_to(m_pattern, m_blocks);
  for (std::size_t v = 0; v < m_blocks.size(); ++v) {
    const std::int32_t slot = slots[static_cast<std::size_t>(m_positions[v])];
    if (slot >= 0 && m_blocks[v] != 0.0)
      values[static_cast<std::size_t>(slot)] += weight * m_blocks[v];
  }
}

double ObstacleContactEnergy::max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
  if (m_obstacles.empty())
    return 1.0;
  const std::vector<Eigen::Vector3d> x = m_points.map.points(q);
  const std::vector<Eigen::Vector3d> dx = m_points.map.points(dq);
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, x.size(), 256), 1.0,
      [&](const tbb::blocked_range<std::size_t>& range, double alpha) {
        for (std::size_t p = range.begin(); p != range.end(); ++p)
          for (const ObstacleContact& o : m_obstacles)
            alpha = std::min(alpha, conservative_advancement(*o.obstacle, m_time, x[p], dx[p]));
        return alpha;
      },
      [](double a, double b) { return std::min(a, b); });
}

double ObstacleContactEnergy::min_distance(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Vector3d> x = m_points.map.points(q);
  double d = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& xp : x)
    for (const ObstacleContact& o : m_obstacles)
      d = std::min(d, o.obstacle->distance(xp, m_time).value);
  return d;
}

ContactForces ObstacleContactEnergy::forces(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Vector3d> x = m_points.map.points(q);
  ContactForces out;
  out.normal.assign(x.size(), Eigen::Vector3d::Zero());
  out.friction.assign(x.size(), Eigen::Vector3d::Zero());
  out.distance.assign(x.size(), std::numeric_limits<double>::infinity());
  out.on_obstacle.assign(m_obstacles.size(), Eigen::Vector3d::Zero());
  const double dhat = m_parameters.dhat;
  const double eps = m_parameters.friction_smoothing;
  for (std::size_t p = 0; p < x.size(); ++p) {
    const double weight = m_parameters.stiffness * m_points.areas[p];
    for (std::size_t o = 0; o < m_obstacles.size(); ++o) {
      const SignedDistance d = m_obstacles[o].obstacle->distance(x[p], m_time);
      out.distance[p] = std::min(out.distance[p], d.value);
      if (!(d.value < dhat) || !(d.value > 0.0))
        continue;
      ++out.active;
      const Eigen::Vector3d f = -weight * barrier_first_derivative(d.value, dhat) * d.gradient;
      out.normal[p] += f;
      out.on_obstacle[o] -= f;
    }
    for (std::size_t i = m_lagged_start[p]; i < m_lagged_start[p + 1]; ++i) {
      const Lagged& l = m_lagged[i];
      const double mu_lambda = m_obstacles[static_cast<std::size_t>(l.obstacle)].friction * l.normal_force;
      const Eigen::Vector3d u = (Eigen::Matrix3d::Identity() - l.normal * l.normal.transpose()) * (x[p] - l.reference);
      const Eigen::Vector3d f = -mu_lambda * friction_f1_over_y(u.norm(), eps) * u;
      out.friction[p] += f;
      out.on_obstacle[static_cast<std::size_t>(l.obstacle)] -= f;
    }
    out.total_normal += out.normal[p];
    out.total_friction += out.friction[p];
  }
  return out;
}

} // namespace framesim::contact
