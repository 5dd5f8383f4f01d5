#pragma once
/// Shared fixtures for the kinematics tests: random partition-of-unity influences, analytic Gaussian-Shepard
/// weights with exact derivatives, frame DOFs of a global polynomial field, and the formulas of
/// docs/derivations/kinematics.md written out directly (an independent reference for LinearMap).
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/monomial_basis.hpp"
#include "framesim/kinematics/point_influences.hpp"

namespace framesim::testing {

/// Seeds of the randomised tests: FRAMESIM_TEST_SEED when set (to rerun a failure), else a fixed list.
inline std::vector<std::uint64_t> kinematics_seeds() {
  if (const char* env = std::getenv("FRAMESIM_TEST_SEED"))
    return {std::stoull(env)};
  return {1, 2, 3, 17, 12345};
}

inline Eigen::Matrix3d random_symmetric(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::Matrix3d S;
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c)
      S(r, c) = S(c, r) = n(rng);
  return S;
}

/// Random frame rest positions in the unit cube, metres.
inline std::vector<Eigen::Vector3d> random_frames(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> c(static_cast<std::size_t>(count));
  for (auto& ci : c)
    ci = {u(rng), u(rng), u(rng)};
  return c;
}

/// Random points in the unit cube, each influenced by `influences` distinct random frames with positive
/// weights summing to 1 and gradients and Hessians summing to 0 (Σw = 1, Σ∇w = 0, Σ∇²w = 0), as
/// shape_functions::ShapeFunctions guarantees; the values themselves are arbitrary, which the identities must not need.
inline std::vector<kinematics::PointInfluences> random_points(std::mt19937_64& rng, int count, int frame_count,
                                                              int influences) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<kinematics::PointInfluences> points(static_cast<std::size_t>(count));
  std::vector<std::int32_t> all(static_cast<std::size_t>(frame_count));
  std::iota(all.begin(), all.end(), 0);
  for (auto& point : points) {
    point.rest_position = {u(rng), u(rng), u(rng)};
    std::shuffle(all.begin(), all.end(), rng);
    double sum = 0.0;
    Eigen::Vector3d gradient_sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d hessian_sum = Eigen::Matrix3d::Zero();
    for (int s = 0; s < influences; ++s) {
      shape_functions::Influence inf;
      inf.frame = all[static_cast<std::size_t>(s)];
      inf.weight = 0.1 + u(rng);
      inf.gradient = {n(rng), n(rng), n(rng)};
      inf.hessian = random_symmetric(rng, 3.0);
      sum += inf.weight;
      gradient_sum += inf.gradient;
      hessian_sum += inf.hessian;
      point.influences.push_back(inf);
    }
    for (auto& inf : point.influences) {
      inf.weight /= sum;
      inf.gradient -= gradient_sum / influences;
      inf.hessian -= hessian_sum / influences;
    }
  }
  return points;
}

/// Normalised Gaussian (Shepard-like) weights w_i = g_i / Σ_j g_j, g_i = exp(−|p − c_i|² / (2σ²)), with exact
/// gradients and Hessians by the quotient rule: a smooth partition of unity to check ∇F against FD in p.
inline std::vector<shape_functions::Influence> gaussian_shepard(const Eigen::Vector3d& p,
                                                                const std::vector<Eigen::Vector3d>& c, double sigma) {
  const double s2 = sigma * sigma;
  double S = 0.0;
  Eigen::Vector3d dS = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ddS = Eigen::Matrix3d::Zero();
  std::vector<shape_functions::Influence> raw(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d d = p - c[i];
    const double g = std::exp(-d.squaredNorm() / (2 * s2));
    raw[i].frame = static_cast<std::int32_t>(i);
    raw[i].weight = g;
    raw[i].gradient = -g * d / s2;
    raw[i].hessian = g * (d * d.transpose() / (s2 * s2) - Eigen::Matrix3d::Identity() / s2);
    S += g;
    dS += raw[i].gradient;
    ddS += raw[i].hessian;
  }
  std::vector<shape_functions::Influence> out = raw;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double w = raw[i].weight / S;
    const Eigen::Vector3d dw = (raw[i].gradient - w * dS) / S;
    out[i].weight = w;
    out[i].gradient = dw;
    out[i].hessian = (raw[i].hessian - w * ddS - dS * dw.transpose() - dw * dS.transpose()) / S;
  }
  return out;
}

/// A global polynomial field f(p) = b + L p + K [x², y², z², xy, yz, xz](p) (K = 0: affine).
struct PolynomialField {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d L = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 6> K = Eigen::Matrix<double, 3, 6>::Zero();

  [[nodiscard]] Eigen::Vector3d value(const Eigen::Vector3d& p) const {
    return b + L * p + K * kinematics::QuadraticBasis::monomials(p).tail<6>();
  }
  [[nodiscard]] Eigen::Matrix3d gradient(const Eigen::Vector3d& p) const {
    return L + K * kinematics::QuadraticBasis::jacobian(p).bottomRows<6>();
  }
  /// ∂(∇f)/∂p_k (constant).
  [[nodiscard]] Eigen::Matrix3d gradient_derivative(int k) const {
    return K * kinematics::QuadraticBasis::jacobian_derivative(k).bottomRows<6>();
  }
};

/// Frame DOFs q_i that reproduce `field` exactly around each c_i: t = f(c), linear part ∇f(c), quadratic
/// part K (the exact Taylor expansion of a quadratic). Precondition: K = 0 for AFFINE frames.
inline Eigen::VectorXd field_dofs(kinematics::FrameType type, const std::vector<Eigen::Vector3d>& c,
                                  const PolynomialField& field) {
  const int n = kinematics::dof_count(type);
  const int m = kinematics::monomial_count(type);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(c.size()) * n);
  for (std::size_t i = 0; i < c.size(); ++i) {
    auto qi = q.segment(static_cast<Eigen::Index>(i) * n, n);
    qi.head<3>() = field.value(c[i]);
    const Eigen::Matrix3d G = field.gradient(c[i]);
    for (int r = 0; r < 3; ++r) {
      for (int j = 0; j < 3; ++j)
        qi[3 + m * r + j] = G(r, j);
      if (m == 9)
        for (int j = 0; j < 6; ++j)
          qi[3 + m * r + 3 + j] = field.K(r, j);
    }
  }
  return q;
}

/// docs/derivations/kinematics.md written out per frame (no shared code with LinearMap): x, F and ∂F/∂p_k at one point,
/// with the frame's map y_i(p) = t_i + Q_i m(p − c_i) and its spatial Jacobian Q_i ∂m/∂p.
struct ReferenceKinematics {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dF[3] = {Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};
};

inline ReferenceKinematics reference_kinematics(kinematics::FrameType type, const std::vector<Eigen::Vector3d>& c,
                                                const kinematics::PointInfluences& point, const Eigen::VectorXd& q) {
  const int n = kinematics::dof_count(type);
  const int m = kinematics::monomial_count(type);
  ReferenceKinematics out;
  for (const shape_functions::Influence& inf : point.influences) {
    const auto qi = q.segment(static_cast<Eigen::Index>(inf.frame) * n, n);
    const Eigen::Vector3d t = qi.head<3>();
    Eigen::MatrixXd Q(3, m);
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < m; ++j)
        Q(r, j) = qi[3 + m * r + j];
    const Eigen::Vector3d u = point.rest_position - c[static_cast<std::size_t>(inf.frame)];
    Eigen::VectorXd mono = kinematics::QuadraticBasis::monomials(u).head(m);
    Eigen::MatrixXd dmono = kinematics::QuadraticBasis::jacobian(u).topRows(m);
    const Eigen::Vector3d y = t + Q * mono; // frame i's motion of p
    const Eigen::Matrix3d dy = Q * dmono;   // its spatial Jacobian (A for affine frames)
    out.x += inf.weight * y;
    out.F += y * inf.gradient.transpose() + inf.weight * dy;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d ddy = Q * kinematics::QuadraticBasis::jacobian_derivative(k).topRows(m);
      out.dF[k] +=
          y * inf.hessian.row(k) + dy.col(k) * inf.gradient.transpose() + inf.gradient[k] * dy + inf.weight * ddy;
    }
  }
  return out;
}

} // namespace framesim::testing
