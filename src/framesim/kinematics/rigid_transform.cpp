#include "framesim/kinematics/rigid_transform.hpp"

#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/core/tensor_layout.hpp"

namespace framesim::kinematics {

namespace {

/// sym(M) − tr(M) I: the Hessian in θ of ½ M : [θ]×², the second-order term of M : exp([θ]×) at θ = 0
/// (docs/derivations/rigid-frames.md, "Second derivatives").
Eigen::Matrix3d rotation_second_order(const Eigen::Matrix3d& M) {
  return 0.5 * (M + M.transpose()) - M.trace() * Eigen::Matrix3d::Identity();
}

} // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d K;
  K << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return K;
}

Eigen::Quaterniond rotation_exp(const Eigen::Vector3d& theta) {
  const double a2 = theta.squaredNorm();
  double c = 0.0; // cos(a/2)
  double s = 0.0; // sin(a/2) / a
  if (a2 < SMALL_ANGLE * SMALL_ANGLE) {
    c = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
    s = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0;
  } else {
    const double a = std::sqrt(a2);
    c = std::cos(0.5 * a);
    s = std::sin(0.5 * a) / a;
  }
  return {c, s * theta.x(), s * theta.y(), s * theta.z()};
}

Eigen::Matrix3d rotation_exp_matrix(const Eigen::Vector3d& theta) {
  const double a2 = theta.squaredNorm();
  double A = 0.0; // sin(a) / a
  double B = 0.0; // (1 − cos a) / a² = 2 sin²(a/2) / a²
  if (a2 < SMALL_ANGLE * SMALL_ANGLE) {
    A = 1.0 - a2 / 6.0 + a2 * a2 / 120.0;
    B = 0.5 - a2 / 24.0 + a2 * a2 / 720.0;
  } else {
    const double a = std::sqrt(a2);
    const double h = std::sin(0.5 * a) / a;
    A = std::sin(a) / a;
    B = 2.0 * h * h;
  }
  const Eigen::Matrix3d K = skew(theta);
  return Eigen::Matrix3d::Identity() + A * K + B * K * K;
}

Eigen::Vector3d rotation_log(const Eigen::Quaterniond& rotation) {
  Eigen::Quaterniond q = rotation.normalized();
  if (q.w() < 0.0)
    q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec(); // sin(a/2) n
  const double s2 = v.squaredNorm();
  double factor = 0.0;                 // a / sin(a/2) = 2 atan2(s, w) / s
  const double half = SMALL_ANGLE / 2; // s ≈ a/2
  if (s2 < half * half) {
    // 2 atan(y)/s with y = s/w: (2/w)(1 − y²/3 + y⁴/5); w ≥ 1 − s² here.
    const double w = q.w();
    const double y2 = s2 / (w * w);
    factor = 2.0 / w * (1.0 - y2 / 3.0 + y2 * y2 / 5.0);
  } else {
    const double s = std::sqrt(s2);
    factor = 2.0 * std::atan2(s, q.w()) / s;
  }
  return factor * v;
}

RigidTransform::RigidTransform(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation)
    : m_translation(translation), m_rotation(rotation) {
  const double norm = rotation.norm();
  FRAMESIM_CHECK(norm > 0.0 && std::isfinite(norm), "rigid frame rotation quaternion has norm {}", norm);
  m_rotation.coeffs() /= norm;
}

void RigidTransform::increment(const Vector6d& delta) {
  m_translation += delta.head<3>();
  // Left (world-axis) increment; re-normalising after each product keeps |r| = 1 to rounding over any number of
  // steps, so R(r) stays orthonormal without a polar decomposition.
  m_rotation = rotation_exp(delta.tail<3>()) * m_rotation;
  m_rotation.normalize();
}

Matrix36d rigid_point_jacobian(const RigidTransform& frame, const Eigen::Vector3d& rest_offset) {
  Matrix36d J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = -skew(frame.rotation() * rest_offset); // ∂(δθ × a)/∂δθ = −[a]×
  return J;
}

Matrix6d rigid_point_hessian(const RigidTransform& frame, const Eigen::Vector3d& rest_offset,
                             const Eigen::Vector3d& lambda) {
  const Eigen::Vector3d a = frame.rotation() * rest_offset;
  Matrix6d H = Matrix6d::Zero();
  H.bottomRightCorner<3, 3>() = rotation_second_order(lambda * a.transpose());
  return H;
}

Eigen::Matrix3d rigid_gradient_term(const RigidTransform& frame, const Eigen::Vector3d& rest_offset, double weight,
                                    const Eigen::Vector3d& weight_gradient) {
  return frame.map(rest_offset) * weight_gradient.transpose() + weight * frame.rotation_matrix();
}

namespace {

/// B = a ∇wᵀ + w R: the part of F_i that the rotation increment turns, F_i = E (B) + t ∇wᵀ.
Eigen::Matrix3d rotated_part(const RigidTransform& frame, const Eigen::Vector3d& rest_offset, double weight,
                             const Eigen::Vector3d& weight_gradient) {
  const Eigen::Matrix3d R = frame.rotation_matrix();
  return (R * rest_offset) * weight_gradient.transpose() + weight * R;
}

} // namespace

Matrix96d rigid_gradient_term_jacobian(const RigidTransform& frame, const Eigen::Vector3d& rest_offset, double weight,
                                       const Eigen::Vector3d& weight_gradient) {
  const Eigen::Matrix3d B = rotated_part(frame, rest_offset, weight, weight_gradient);
  Matrix96d J;
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix3d dt = Eigen::Matrix3d::Zero();
    dt.row(k) = weight_gradient.transpose();
    J.col(k) = flatten(dt);
    J.col(3 + k) = flatten(skew(Eigen::Vector3d::Unit(k)) * B);
  }
  return J;
}

Matrix6d rigid_gradient_term_hessian(const RigidTransform& frame, const Eigen::Vector3d& rest_offset, double weight,
                                     const Eigen::Vector3d& weight_gradient, const Eigen::Matrix3d& Lambda) {
  const Eigen::Matrix3d B = rotated_part(frame, rest_offset, weight, weight_gradient);
  Matrix6d H = Matrix6d::Zero();
  H.bottomRightCorner<3, 3>() = rotation_second_order(Lambda * B.transpose());
  return H;
}

RigidPointKinematics linear_rigid_blend(std::span<const RigidTransform> frames,
                                        std::span<const Eigen::Vector3d> rest_centres, const PointInfluences& point) {
  RigidPointKinematics out;
  for (const shape_functions::Influence& influence : point.influences) {
    if (influence.frame < 0)
      continue;
    const auto i = static_cast<std::size_t>(influence.frame);
    FRAMESIM_CHECK(i < frames.size() && i < rest_centres.size(), "influence names frame {} of {}", influence.frame,
                   frames.size());
    const Eigen::Vector3d u = point.rest_position - rest_centres[i];
    out.x += influence.weight * frames[i].map(u);
    out.F += rigid_gradient_term(frames[i], u, influence.weight, influence.gradient);
  }
  return out;
}

} // namespace framesim::kinematics
