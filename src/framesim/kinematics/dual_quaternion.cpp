#include "framesim/kinematics/dual_quaternion.hpp"

#include <cmath>

#include "framesim/core/error.hpp"

namespace framesim::kinematics {

namespace {

/// (w, x, y, z).
Eigen::Vector4d coefficients_of(const Eigen::Quaterniond& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

Eigen::Quaterniond quaternion_of(const Eigen::Vector4d& c) {
  return {c[0], c[1], c[2], c[3]};
}

/// The pure quaternion (0, v).
Eigen::Quaterniond pure(const Eigen::Vector3d& v) {
  return {0.0, v.x(), v.y(), v.z()};
}

/// The symmetric 8×8 M with bᵀ M b = λ·g(b), g(b) = b_r p b_r* + 2 vec(b_d b_r*) (the numerator of x̄), or, without
/// the translation, λ·(b_r p b_r*) alone (docs/derivations/rigid-frames.md, "DQS as a rational map"). With
/// b_r = (w, v): λ·(b_r p b_r*) = w² λ·p + 2 w v·(p × λ) + vᵀ (p λᵀ + λ pᵀ − (λ·p) I) v and
/// λ·2 vec(b_d b_r*) = 2 [w λ·d_v − d_0 λ·v + d_vᵀ [λ]× v].
Matrix8d quadratic_form(const Eigen::Vector3d& lambda, const Eigen::Vector3d& p, bool with_translation) {
  Matrix8d M = Matrix8d::Zero();
  const double lp = lambda.dot(p);
  const Eigen::Vector3d pl = p.cross(lambda);
  M(0, 0) = lp;
  M.block<3, 1>(1, 0) = pl;
  M.block<1, 3>(0, 1) = pl.transpose();
  M.block<3, 3>(1, 1) = p * lambda.transpose() + lambda * p.transpose() - lp * Eigen::Matrix3d::Identity();
  if (with_translation) {
    Eigen::Matrix4d C = Eigen::Matrix4d::Zero(); // rows: dual coefficients, columns: real coefficients
    C.block<1, 3>(0, 1) = -lambda.transpose();
    C.block<3, 1>(1, 0) = lambda;
    C.block<3, 3>(1, 1) = skew(lambda);
    M.block<4, 4>(4, 0) = C;
    M.block<4, 4>(0, 4) = C.transpose();
  }
  return M;
}

} // namespace

DualQuaternion DualQuaternion::from_rigid(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation) {
  DualQuaternion q;
  q.real = rotation.normalized();
  q.dual.coeffs() = 0.5 * (pure(translation) * q.real).coeffs();
  return q;
}

DualQuaternion DualQuaternion::from_coefficients(const Vector8d& coefficients) {
  DualQuaternion q;
  q.real = quaternion_of(coefficients.head<4>());
  q.dual = quaternion_of(coefficients.tail<4>());
  return q;
}

Vector8d DualQuaternion::coefficients() const {
  Vector8d c;
  c << coefficients_of(real), coefficients_of(dual);
  return c;
}

DualQuaternion DualQuaternion::normalized() const {
  const double n = real.norm();
  FRAMESIM_CHECK(n > 0.0, "dual quaternion with a zero real part cannot be normalised");
  DualQuaternion c;
  c.real.coeffs() = real.coeffs() / n;
  c.dual.coeffs() = dual.coeffs() / n;
  c.dual.coeffs() -= c.real.coeffs() * c.real.coeffs().dot(c.dual.coeffs());
  return c;
}

Eigen::Vector3d DualQuaternion::translation() const {
  return 2.0 * (dual * real.conjugate()).vec() / real.squaredNorm();
}

Eigen::Vector3d DualQuaternion::transform(const Eigen::Vector3d& p) const {
  return (real * pure(p) * real.conjugate()).vec() / real.squaredNorm() + translation();
}

DualQuaternion frame_dual_quaternion(const RigidTransform& frame, const Eigen::Vector3d& rest_centre) {
  return DualQuaternion::from_rigid(frame.rotation(), frame.translation() - frame.rotation() * rest_centre);
}

DualQuaternionSkinning::DualQuaternionSkinning(std::span<const RigidTransform> frames,
                                               std::span<const Eigen::Vector3d> rest_centres,
                                               const PointInfluences& point)
    : m_rest_position(point.rest_position) {
  for (const shape_functions::Influence& influence : point.influences) {
    if (influence.frame < 0)
      continue;
    const auto i = static_cast<std::size_t>(influence.frame);
    FRAMESIM_CHECK(i < frames.size() && i < rest_centres.size(), "influence names frame {} of {}", influence.frame,
                   frames.size());
    Slot slot;
    slot.frame = influence.frame;
    slot.weight = influence.weight;
    slot.weight_gradient = influence.gradient;
    const RigidTransform& state = frames[i];
    const DualQuaternion q = frame_dual_quaternion(state, rest_centres[i]);
    slot.q = q.coefficients();
    // ∂q̂/∂δ at δ = 0: r ← e r, d = ½ (t + δt) e r − ½ e (R c) r with e = exp_q(δθ), ∂e/∂δθ_k = ½ e_k.
    const Eigen::Quaterniond t = pure(state.translation());
    const Eigen::Quaterniond a = pure(state.rotation() * rest_centres[i]);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Quaterniond ek = pure(Eigen::Vector3d::Unit(k));
      slot.Q.block<4, 1>(4, k) = 0.5 * coefficients_of(ek * q.real);
      slot.Q.block<4, 1>(0, 3 + k) = 0.5 * coefficients_of(ek * q.real);
      slot.Q.block<4, 1>(4, 3 + k) = 0.25 * (coefficients_of(t * ek * q.real) - coefficients_of(ek * a * q.real));
    }
    m_rigid_weight += slot.weight;
    m_rigid_weight_gradient += slot.weight_gradient;
    m_slots.push_back(slot);
  }
  FRAMESIM_CHECK(!m_slots.empty(), "dual-quaternion skinning of a point with no rigid influence");
  for (int s = 1; s < slot_count(); ++s)
    if (slot_data(s).weight > slot_data(m_pivot).weight)
      m_pivot = s;
  const Eigen::Vector4d pivot = slot_data(m_pivot).q.head<4>();
  m_weight_gradient_blend.setZero();
  for (Slot& slot : m_slots) {
    slot.sign = slot.q.head<4>().dot(pivot) >= 0.0 ? 1.0 : -1.0;
    m_b += slot.weight * slot.sign * slot.q;
    m_weight_gradient_blend += slot.sign * slot.q * slot.weight_gradient.transpose();
  }
  m_s = m_b.head<4>().squaredNorm();
  FRAMESIM_CHECK(m_s > 0.0, "dual-quaternion blend with a zero real part (weights must be non-negative)");

  const DualQuaternion b = DualQuaternion::from_coefficients(m_b);
  m_blended_point = b.transform(m_rest_position);
  // ∂x̄_m/∂b = (2 M_m b − x̄_m v)ᵀ / s with x̄_m = bᵀ M_m b / s, s = bᵀ P b, v = 2 P b.
  Vector8d v = Vector8d::Zero();
  v.head<4>() = 2.0 * m_b.head<4>();
  for (int m = 0; m < 3; ++m) {
    const Matrix8d M = quadratic_form(Eigen::Vector3d::Unit(m), m_rest_position, true);
    m_jacobian_b.row(m) = (2.0 * M * m_b - m_blended_point[m] * v).transpose() / m_s;
  }
  m_blended_gradient = b.rotation().toRotationMatrix() + m_jacobian_b * m_weight_gradient_blend;
}

Eigen::Matrix3d DualQuaternionSkinning::deformation_gradient() const {
  return m_blended_point * m_rigid_weight_gradient.transpose() + m_rigid_weight * m_blended_gradient;
}

Matrix36d DualQuaternionSkinning::point_jacobian(int slot) const {
  const Slot& s = slot_data(slot);
  return (m_rigid_weight * s.sign * s.weight) * m_jacobian_b * s.Q;
}

Matrix8d DualQuaternionSkinning::blend_hessian(const Eigen::Vector3d& lambda) const {
  // f = bᵀ M b / s: ∇²f = (2 M − 2 f P − v ∇fᵀ − ∇f vᵀ) / s.
  const Matrix8d M = quadratic_form(lambda, m_rest_position, true);
  const double f = lambda.dot(m_blended_point);
  const Vector8d gradient = m_jacobian_b.transpose() * lambda;
  Vector8d v = Vector8d::Zero();
  v.head<4>() = 2.0 * m_b.head<4>();
  Matrix8d H = 2.0 * M - v * gradient.transpose() - gradient * v.transpose();
  H.topLeftCorner<4, 4>().diagonal().array() -= 2.0 * f;
  return H / m_s;
}

Matrix6d DualQuaternionSkinning::frame_second_derivative(const Slot& slot, const Vector8d& mu) const {
  // ∂²r/∂δθ_k∂δθ_l = −¼ δ_kl r, ∂²d/∂δθ_k∂δθ_l = −¼ δ_kl d, ∂²d/∂δt_k∂δθ_l = ¼ e_k e_l r, ∂²/∂δt² = 0.
  const Eigen::Quaterniond r = quaternion_of(slot.q.head<4>());
  Matrix6d K = Matrix6d::Zero();
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) {
      const Eigen::Quaterniond ekl = pure(Eigen::Vector3d::Unit(k)) * pure(Eigen::Vector3d::Unit(l)) * r;
      K(k, 3 + l) = K(3 + l, k) = 0.25 * mu.tail<4>().dot(coefficients_of(ekl));
    }
  K.bottomRightCorner<3, 3>().diagonal().setConstant(-0.25 * mu.dot(slot.q));
  return K;
}

Matrix6d DualQuaternionSkinning::point_hessian(int slot_i, int slot_j, const Matrix8d& Hb, const Vector8d& mu) const {
  // x̄ = X(b), b = Σ σ_i w_i q̂_i(δ_i): the chain rule through b plus, on the diagonal, q̂_i's own curvature.
  const Slot& si = slot_data(slot_i);
  const Slot& sj = slot_data(slot_j);
  Matrix6d H = (si.sign * si.weight * sj.sign * sj.weight) * si.Q.transpose() * Hb * sj.Q;
  if (slot_i == slot_j)
    H += (si.sign * si.weight) * frame_second_derivative(si, mu);
  return H;
}

Matrix6d DualQuaternionSkinning::point_hessian(int slot_i, int slot_j, const Eigen::Vector3d& lambda) const {
  const Eigen::Vector3d scaled = m_rigid_weight * lambda; // x_r = W_r x̄
  return point_hessian(slot_i, slot_j, blend_hessian(scaled), m_jacobian_b.transpose() * scaled);
}

Eigen::MatrixXd DualQuaternionSkinning::point_hessian(const Eigen::Vector3d& lambda) const {
  const Eigen::Vector3d scaled = m_rigid_weight * lambda;
  const Matrix8d Hb = blend_hessian(scaled);
  const Vector8d mu = m_jacobian_b.transpose() * scaled;
  const int n = slot_count();
  Eigen::MatrixXd H(6 * n, 6 * n);
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) {
      const Matrix6d block = point_hessian(i, j, Hb, mu);
      H.block<6, 6>(6 * i, 6 * j) = block;
      H.block<6, 6>(6 * j, 6 * i) = block.transpose();
    }
  return H;
}

Matrix96d DualQuaternionSkinning::deformation_gradient_jacobian(int slot) const {
  // F̄ = R̄(b) + (∂x̄/∂b)(b) B: δ_i moves b by σ w Q δ and B by σ (Q δ) ∇wᵀ; R̄_mk = ∂x̄_m/∂p_k is the rotation-only
  // quadratic form of (e_m, e_k) over s, whose gradient has the same form as ∂x̄/∂b's rows.
  const Slot& s = slot_data(slot);
  Vector8d v = Vector8d::Zero();
  v.head<4>() = 2.0 * m_b.head<4>();
  const Eigen::Matrix3d R = DualQuaternion::from_coefficients(m_b).rotation().toRotationMatrix();
  const Eigen::Matrix<double, 3, 6> dx = (s.sign * s.weight) * m_jacobian_b * s.Q; // ∂x̄/∂δ_i
  Matrix96d J;
  for (int m = 0; m < 3; ++m) {
    const Matrix8d Hm = blend_hessian(Eigen::Vector3d::Unit(m));
    const Eigen::Matrix<double, 1, 6> row_jacobian = m_jacobian_b.row(m) * s.Q;
    for (int k = 0; k < 3; ++k) {
      const Matrix8d Mmk = quadratic_form(Eigen::Vector3d::Unit(m), Eigen::Vector3d::Unit(k), false);
      const Vector8d rotation_gradient = (2.0 * Mmk * m_b - R(m, k) * v) / m_s;
      const Vector8d db = rotation_gradient + Hm * m_weight_gradient_blend.col(k);
      const Eigen::Matrix<double, 1, 6> dF =
          s.sign * (s.weight * db.transpose() * s.Q + s.weight_gradient[k] * row_jacobian);
      J.row(3 * m + k) = dx.row(m) * m_rigid_weight_gradient[k] + m_rigid_weight * dF;
    }
  }
  return J;
}

} // namespace framesim::kinematics
