#pragma once
/// Shared fixtures for the rigid-frame tests: rigid frame states in the rotation regimes the derivatives must
/// survive (random, near and at a half turn, near the identity, after many increments), random points with
/// rigid weights, and stacked increments applied to every frame.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/kinematics/point_influences.hpp"
#include "framesim/kinematics/rigid_transform.hpp"

namespace framesim::testing {

enum class RotationCase { RANDOM, NEAR_HALF_TURN, HALF_TURN, NEAR_IDENTITY, ACCUMULATED };

inline constexpr RotationCase ROTATION_CASES[] = {RotationCase::RANDOM, RotationCase::NEAR_HALF_TURN,
                                                  RotationCase::HALF_TURN, RotationCase::NEAR_IDENTITY,
                                                  RotationCase::ACCUMULATED};

inline const char* rotation_case_name(RotationCase c) {
  switch (c) {
  case RotationCase::RANDOM:
    return "random";
  case RotationCase::NEAR_HALF_TURN:
    return "179.9 degrees";
  case RotationCase::HALF_TURN:
    return "exactly pi";
  case RotationCase::NEAR_IDENTITY:
    return "near identity";
  case RotationCase::ACCUMULATED:
    return "10000 increments";
  }
  return "?";
}

/// An influence of `frame` whose weight varies along x only: w = `weight`, ∇w = (`gradient_x`, 0, 0) (the bars of
/// the blending tests).
inline shape_functions::Influence axial_influence(std::int32_t frame, double weight, double gradient_x) {
  shape_functions::Influence out;
  out.frame = frame;
  out.weight = weight;
  out.gradient = {gradient_x, 0.0, 0.0};
  return out;
}

/// Number of random increments of the ACCUMULATED case.
inline constexpr int ACCUMULATED_STEPS = 10000;

inline Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v;
  do
    v = {n(rng), n(rng), n(rng)};
  while (v.norm() < 1e-3);
  return v.normalized();
}

inline Eigen::Quaterniond axis_angle(const Eigen::Vector3d& axis, double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

/// Random increment: δt ~ N(0, 0.05²) m, δθ ~ N(0, 0.3²) rad per component.
inline kinematics::Vector6d random_increment(std::mt19937_64& rng) {
  std::normal_distribution<double> t(0.0, 0.05);
  std::normal_distribution<double> r(0.0, 0.3);
  kinematics::Vector6d d;
  d << t(rng), t(rng), t(rng), r(rng), r(rng), r(rng);
  return d;
}

/// Frame states for `centres` in regime `c`. Translations are the centres moved by N(0, 0.3²) m. RANDOM: random
/// axes and angles in [0, π). NEAR_HALF_TURN: frame 0 at the identity, the others 179.9° about random axes.
/// HALF_TURN: frame 0 exactly π about z (quaternion (0, 0, 0, 1)), the others π about z turned by a further
/// 0.3 rad about random axes (so that no two quaternions are nearly orthogonal, where the DQS sign flips).
/// NEAR_IDENTITY: 1e-9 rad about random axes. ACCUMULATED: ACCUMULATED_STEPS random increments from rest.
inline std::vector<kinematics::RigidTransform> rigid_states(std::mt19937_64& rng, RotationCase c,
                                                            const std::vector<Eigen::Vector3d>& centres) {
  std::normal_distribution<double> n(0.0, 0.3);
  std::uniform_real_distribution<double> u(0.0, std::numbers::pi);
  std::vector<kinematics::RigidTransform> out;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Eigen::Vector3d t = centres[i] + Eigen::Vector3d(n(rng), n(rng), n(rng));
    Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
    switch (c) {
    case RotationCase::RANDOM:
      r = axis_angle(random_unit(rng), u(rng));
      break;
    case RotationCase::NEAR_HALF_TURN:
      if (i > 0)
        r = axis_angle(random_unit(rng), 179.9 * std::numbers::pi / 180.0);
      break;
    case RotationCase::HALF_TURN:
      r = Eigen::Quaterniond(0.0, 0.0, 0.0, 1.0);
      if (i > 0)
        r = axis_angle(random_unit(rng), 0.3) * r;
      break;
    case RotationCase::NEAR_IDENTITY:
      r = axis_angle(random_unit(rng), 1e-9);
      break;
    case RotationCase::ACCUMULATED: {
      kinematics::RigidTransform state = kinematics::RigidTransform::rest(centres[i]);
      for (int step = 0; step < ACCUMULATED_STEPS; ++step)
        state.increment(random_increment(rng));
      out.push_back(state);
      continue;
    }
    }
    out.emplace_back(t, r);
  }
  return out;
}

/// The states after applying the stacked increments δ (6 per frame, frame order).
inline std::vector<kinematics::RigidTransform> incremented(const std::vector<kinematics::RigidTransform>& frames,
                                                           const Eigen::VectorXd& delta) {
  std::vector<kinematics::RigidTransform> out = frames;
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i].increment(delta.segment<6>(6 * static_cast<Eigen::Index>(i)));
  return out;
}

/// A random point near the unit cube influenced by every frame (in order), with positive weights summing to
/// `total_weight` and gradients summing to `total_gradient` (Σw = 1, Σ∇w = 0 for rigid frames only; less than one
/// and non-zero for the rigid part of a point that affine frames also move).
inline kinematics::PointInfluences random_rigid_point(std::mt19937_64& rng, int frame_count, double total_weight,
                                                      const Eigen::Vector3d& total_gradient) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  kinematics::PointInfluences point;
  point.rest_position = {u(rng), u(rng), u(rng)};
  double sum = 0.0;
  Eigen::Vector3d gradient_sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < frame_count; ++i) {
    shape_functions::Influence inf;
    inf.frame = i;
    inf.weight = 0.1 + u(rng);
    inf.gradient = {n(rng), n(rng), n(rng)};
    sum += inf.weight;
    gradient_sum += inf.gradient;
    point.influences.push_back(inf);
  }
  for (auto& inf : point.influences) {
    inf.weight *= total_weight / sum;
    inf.gradient += (total_gradient - gradient_sum) / frame_count;
  }
  return point;
}

/// max |RᵀR − I|.
inline double orthonormality_error(const Eigen::Matrix3d& R) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
}

} // namespace framesim::testing
