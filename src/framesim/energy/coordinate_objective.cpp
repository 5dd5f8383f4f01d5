#include "framesim/energy/coordinate_objective.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "framesim/core/error.hpp"
#include "framesim/solve/sparse_patterns.hpp"

namespace framesim::energy {

namespace {

/// pattern's values += weight · source, where source's pattern is contained in pattern's (both compressed).
void add_into_pattern(const Eigen::SparseMatrix<double>& source, double weight, Eigen::SparseMatrix<double>& pattern) {
  for (Eigen::Index c = 0; c < source.outerSize(); ++c) {
    const auto* rows = pattern.innerIndexPtr();
    Eigen::Index p = pattern.outerIndexPtr()[c];
    const Eigen::Index p_end = pattern.outerIndexPtr()[c + 1];
    for (Eigen::SparseMatrix<double>::InnerIterator it(source, c); it; ++it) {
      while (p < p_end && rows[p] < it.row())
        ++p;
      FRAMESIM_CHECK(p < p_end && rows[p] == it.row(), "Hessian entry ({}, {}) outside the coordinates' pattern",
                     it.row(), c);
      pattern.valuePtr()[p] += weight * it.value();
    }
  }
}

/// The largest rotation a rigid frame may reach from its base within one solve (radians): just under a half turn.
constexpr double MAX_ROTATION = 0.95 * 3.14159265358979323846;

/// The largest α in (0, 1] such that every rigid frame's rotation vector stays within the chart, |θ + α' Δθ| <=
/// MAX_ROTATION for α' <= α, from a z inside it (1 without finite rotations). exp is one-to-one on |θ| < π and its
/// Jacobian is singular at |θ| = 2π: a longer Newton step would wrap the rotation around, where the gradient no
/// longer tells which way to turn (a finger's first load step took θ to 33 rad and stalled there).
double chart_step(const FrameCoordinates& coordinates, const Eigen::VectorXd& z, const Eigen::VectorXd& dz) {
  if (!coordinates.nonlinear())
    return 1.0;
  double alpha = 1.0;
  const double r2 = MAX_ROTATION * MAX_ROTATION;
  Eigen::Index removed = 0; // full DOFs before the frame that have no coordinate
  for (const ConstrainedFrame& frame : coordinates.frames()) {
    const Eigen::Index local = frame.offset - removed;
    const int full = 3 * (1 + frame.monomials);
    const bool rigid = frame.motion == placement::FrameMotion::RIGID;
    removed += full - (rigid ? 6 : 12);
    if (!rigid)
      continue;
    const Eigen::Vector3d theta = z.segment<3>(local + 3);
    const Eigen::Vector3d d = dz.segment<3>(local + 3);
    // |θ + α d|² = r²: the positive root of a α² + b α + c with c = |θ|² − r² <= 0 (θ inside the chart).
    const double a = d.squaredNorm();
    if (!(a > 0.0))
      continue;
    const double b = 2.0 * theta.dot(d);
    const double c = std::min(0.0, theta.squaredNorm() - r2);
    const double root = (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
    alpha = std::min(alpha, std::max(0.0, root));
  }
  return alpha;
}

} // namespace

CoordinateObjective::CoordinateObjective(const solve::Objective& full, const FrameCoordinates& coordinates)
    : m_full(&full), m_coordinates(&coordinates) {
  FRAMESIM_CHECK(coordinates.full_size() == full.size(), "coordinates of {} DOFs on an objective of {}",
                 coordinates.full_size(), full.size());
}

void CoordinateObjective::evaluate_map(const Eigen::VectorXd& z) const {
  m_coordinates->to_full(z, m_q);
  m_G = m_coordinates->jacobian(z);
}

double CoordinateObjective::value(const Eigen::VectorXd& z) const {
  m_coordinates->to_full(z, m_q);
  return m_full->value(m_q);
}

void CoordinateObjective::gradient_into(const Eigen::VectorXd& z, Eigen::VectorXd& g) const {
  evaluate_map(z);
  m_full->gradient_into(m_q, m_full_g);
  g.noalias() = m_G.transpose() * m_full_g;
}

Eigen::VectorXd CoordinateObjective::gradient(const Eigen::VectorXd& z) const {
  Eigen::VectorXd g;
  gradient_into(z, g);
  return g;
}

double CoordinateObjective::max_step(const Eigen::VectorXd& z, const Eigen::VectorXd& dz) const {
  const double chart = chart_step(*m_coordinates, z, dz);
  if (!(chart > 0.0))
    return 0.0;
  m_coordinates->to_full(z, m_q);
  m_coordinates->to_full(z + chart * dz, m_q_end);
  m_q_end -= m_q;
  return chart * m_full->max_step(m_q, m_q_end);
}

void CoordinateObjective::bind() const {
  if (m_bound && m_bound_version == m_full->hessian_pattern_version())
    return;
  Eigen::SparseMatrix<double> P = m_full->hessian_pattern();
  std::fill(P.valuePtr(), P.valuePtr() + P.nonZeros(), 1.0);
  Eigen::SparseMatrix<double> G = m_coordinates->jacobian(Eigen::VectorXd::Zero(size()));
  std::fill(G.valuePtr(), G.valuePtr() + G.nonZeros(), 1.0); // no cancellation can drop an entry
  Eigen::SparseMatrix<double> product = G.transpose() * (P * G);
  std::vector<Eigen::Triplet<double>> blocks;
  m_coordinates->add_curvature(Eigen::VectorXd::Zero(size()), Eigen::VectorXd::Ones(m_full->size()), false, blocks);
  Eigen::SparseMatrix<double> curvature(size(), size());
  for (Eigen::Triplet<double>& t : blocks)
    t = Eigen::Triplet<double>(t.row(), t.col(), 1.0);
  curvature.setFromTriplets(blocks.begin(), blocks.end());
  m_pattern = product + curvature;
  m_pattern.makeCompressed();
  std::fill(m_pattern.valuePtr(), m_pattern.valuePtr() + m_pattern.nonZeros(), 0.0);
  m_bound = true;
  m_bound_version = m_full->hessian_pattern_version();
}

Eigen::SparseMatrix<double> CoordinateObjective::hessian_pattern() const {
  bind();
  return m_pattern;
}

void CoordinateObjective::hessian_into(const Eigen::VectorXd& z, solve::Tangent tangent,
                                       Eigen::SparseMatrix<double>& H) const {
  bind();
  evaluate_map(z);
  m_full->hessian_into(m_q, tangent, m_full_H);
  solve::zeroed_values_in_pattern(H, m_pattern);
  const Eigen::SparseMatrix<double> product = m_G.transpose() * (m_full_H * m_G);
  add_into_pattern(product, 1.0, H);
  if (m_coordinates->nonlinear()) {
    m_full->gradient_into(m_q, m_full_g);
    m_curvature.clear();
    m_coordinates->add_curvature(z, m_full_g, tangent == solve::Tangent::PROJECTED, m_curvature);
    Eigen::SparseMatrix<double> C(size(), size());
    C.setFromTriplets(m_curvature.begin(), m_curvature.end());
    add_into_pattern(C, 1.0, H);
  }
}

void CoordinateObjective::add_hessian_values(const Eigen::VectorXd& z, solve::Tangent tangent, double weight,
                                             std::span<const std::int32_t> slots, std::span<double> values) const {
  hessian_into(z, tangent, m_H);
  FRAMESIM_CHECK(slots.size() == static_cast<std::size_t>(m_H.nonZeros()),
                 "{} slots for a Hessian pattern of {} entries", slots.size(), m_H.nonZeros());
  solve::scatter_add(solve::values_of(std::as_const(m_H)), weight, slots, values);
}

Eigen::SparseMatrix<double> CoordinateObjective::hessian(const Eigen::VectorXd& z) const {
  Eigen::SparseMatrix<double> H;
  hessian_into(z, solve::Tangent::CONFIGURED, H);
  return H;
}

void CoordinateObjective::hessian_times(const Eigen::VectorXd& z, solve::Tangent tangent, const Eigen::VectorXd& v,
                                        Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(v.size() == size(), "vector of {} entries, expected {}", v.size(), size());
  evaluate_map(z);
  m_full_v.noalias() = m_G * v;
  m_full->hessian_times(m_q, tangent, m_full_v, m_full_hv);
  out.noalias() = m_G.transpose() * m_full_hv;
  if (m_coordinates->nonlinear()) {
    m_full->gradient_into(m_q, m_full_g);
    m_curvature.clear();
    m_coordinates->add_curvature(z, m_full_g, tangent == solve::Tangent::PROJECTED, m_curvature);
    for (const Eigen::Triplet<double>& t : m_curvature)
      out[t.row()] += t.value() * v[t.col()];
  }
}

} // namespace framesim::energy
