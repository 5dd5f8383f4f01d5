#include "framesim/kinematics/rotation_derivatives.hpp"

#include <cmath>

#include <Eigen/SVD>

#include "framesim/kinematics/rigid_transform.hpp"

namespace framesim::kinematics {

namespace {

/// f0 = sin(a/2)/a, f1 = f0'(a)/a and f2 = f1'(a)/a, with w = cos(a/2): the factors of ρ(θ) = (w, f0 θ) and its
/// derivatives ∂w/∂θ = −½ f0 θ, ∂f0/∂θ = f1 θ, ∂f1/∂θ = f2 θ.
struct HalfAngleFactors {
  double w = 1.0;
  double f0 = 0.5;
  double f1 = -1.0 / 24.0;
  double f2 = 1.0 / 480.0;
};

HalfAngleFactors half_angle_factors(double a2) {
  HalfAngleFactors out;
  if (a2 < SERIES_ANGLE * SERIES_ANGLE) {
    // sin(a/2)/a = Σ_k (−1)^k a^{2k} / (2^{2k+1} (2k+1)!), cos(a/2) = Σ_k (−1)^k a^{2k} / (2^{2k} (2k)!); f1 and f2
    // are its termwise derivatives divided by a. At a = 4 the 20th term is below 1e-25.
    double w = 0.0, f0 = 0.0, f1 = 0.0, f2 = 0.0;
    double power = 1.0;  // a^{2k}
    double cos_c = 1.0;  // 1 / (2^{2k} (2k)!)
    double sin_c = 0.5;  // 1 / (2^{2k+1} (2k+1)!)
    double lower = 0.0;  // a^{2k−2}
    double lowest = 0.0; // a^{2k−4}
    for (int k = 0; k < 20; ++k) {
      const double sign = (k % 2 == 0) ? 1.0 : -1.0;
      w += sign * cos_c * power;
      f0 += sign * sin_c * power;
      if (k >= 1)
        f1 += sign * sin_c * (2.0 * k) * lower;
      if (k >= 2)
        f2 += sign * sin_c * (2.0 * k) * (2.0 * k - 2.0) * lowest;
      lowest = lower;
      lower = power;
      power *= a2;
      cos_c /= 4.0 * (2.0 * k + 1.0) * (2.0 * k + 2.0);
      sin_c /= 4.0 * (2.0 * k + 2.0) * (2.0 * k + 3.0);
    }
    out = {w, f0, f1, f2};
    return out;
  }
  const double a = std::sqrt(a2);
  const double s = std::sin(0.5 * a);
  const double c = std::cos(0.5 * a);
  out.w = c;
  out.f0 = s / a;
  out.f1 = (0.5 * a * c - s) / (a2 * a);
  out.f2 = (3.0 * s - 1.5 * a * c - 0.25 * a2 * s) / (a2 * a2 * a);
  return out;
}

/// dR along the quaternion direction (dw, dv) at ρ = (w, v): the derivative of the quadratic form R(ρ).
Eigen::Matrix3d quaternion_differential(double w, const Eigen::Vector3d& v, double dw, const Eigen::Vector3d& dv) {
  return 2.0 * (w * dw - v.dot(dv)) * Eigen::Matrix3d::Identity() + 2.0 * (dv * v.transpose() + v * dv.transpose()) +
         2.0 * dw * skew(v) + 2.0 * w * skew(dv);
}

} // namespace

RotationDerivatives rotation_exp_derivatives(const Eigen::Vector3d& theta) {
  const HalfAngleFactors f = half_angle_factors(theta.squaredNorm());
  const double w = f.w;
  const Eigen::Vector3d v = f.f0 * theta;
  RotationDerivatives out;
  out.R = (w * w - v.squaredNorm()) * Eigen::Matrix3d::Identity() + 2.0 * v * v.transpose() + 2.0 * w * skew(v);
  // ρ_k = ∂ρ/∂θ_k.
  std::array<double, 3> dw{};
  std::array<Eigen::Vector3d, 3> dv;
  for (int k = 0; k < 3; ++k) {
    dw[k] = -0.5 * f.f0 * theta[k];
    dv[k] = f.f0 * Eigen::Vector3d::Unit(k) + f.f1 * theta[k] * theta;
    out.first[k] = quaternion_differential(w, v, dw[k], dv[k]);
  }
  for (int k = 0; k < 3; ++k)
    for (int l = k; l < 3; ++l) {
      // ρ_kl = ∂²ρ/∂θ_k∂θ_l.
      const double delta = k == l ? 1.0 : 0.0;
      const double dw_kl = -0.5 * (f.f0 * delta + f.f1 * theta[k] * theta[l]);
      const Eigen::Vector3d dv_kl =
          f.f1 * (theta[l] * Eigen::Vector3d::Unit(k) + theta[k] * Eigen::Vector3d::Unit(l) + delta * theta) +
          f.f2 * theta[k] * theta[l] * theta;
      // The second differential of the quadratic form along ρ_k and ρ_l, plus its first along ρ_kl.
      const Eigen::Matrix3d second = 2.0 * (dw[k] * dw[l] - dv[k].dot(dv[l])) * Eigen::Matrix3d::Identity() +
                                     2.0 * (dv[k] * dv[l].transpose() + dv[l] * dv[k].transpose()) +
                                     2.0 * dw[k] * skew(dv[l]) + 2.0 * dw[l] * skew(dv[k]) +
                                     quaternion_differential(w, v, dw_kl, dv_kl);
      out.second[k][l] = second;
      out.second[l][k] = second;
    }
  return out;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& A) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0)
    U.col(2) = -U.col(2); // the smallest singular value's direction
  return U * V.transpose();
}

} // namespace framesim::kinematics
