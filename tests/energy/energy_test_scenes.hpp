#pragma once
// Fixtures of the energy tests: random integration samples with partition-of-unity influences, random states
// near rest, rigid and affine frame motions.
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/kinematics/linear_map.hpp"
#include "framesim/quadrature/sample.hpp"
#include "kinematics/kinematics_test_util.hpp"

namespace framesim::testing {

/// Random frames in the unit cube and `count` samples each influenced by `influences` of them (Σw = 1, Σ∇w = 0),
/// with random volumes (1e-3 m³ ± 50%), E in [1e4, 1e5] Pa and ν in [0, 0.45].
struct RandomSamples {
  std::vector<Eigen::Vector3d> frames;
  std::vector<quadrature::Sample> samples;
};

inline RandomSamples random_samples(std::uint64_t seed, int count = 12, int frame_count = 4, int influences = 3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomSamples out;
  out.frames = random_frames(rng, frame_count);
  for (const kinematics::PointInfluences& p : random_points(rng, count, frame_count, influences)) {
    quadrature::Sample s;
    s.position = p.rest_position;
    s.influences = p.influences;
    s.volume = 1e-3 * (0.5 + u(rng));
    s.youngs_modulus = 1e4 * std::pow(10.0, u(rng));
    s.poisson_ratio = 0.45 * u(rng);
    s.density = 1000.0;
    out.samples.push_back(s);
  }
  return out;
}

/// random_samples() with random second moments about the centre (extent ~0.05–0.1 m, arbitrary orientation, first
/// moment zero), so that each sample's moment cubature has 6 distinct points; E's moments follow the volume's.
inline RandomSamples samples_with_second_moments(std::uint64_t seed, int count, int frame_count, int influences) {
  RandomSamples scene = random_samples(seed, count, frame_count, influences);
  std::mt19937_64 rng(seed * 101 + 7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (quadrature::Sample& s : scene.samples) {
    Eigen::Matrix3d A = Eigen::Matrix3d::NullaryExpr([&] { return 0.05 * n(rng); });
    A.diagonal().array() += 0.05;
    s.moments.first = Eigen::Vector3d::Zero();
    s.moments.second = s.volume * (A * A.transpose());
    s.youngs_modulus_moments = s.moments;
    s.youngs_modulus_moments *= s.youngs_modulus;
  }
  return scene;
}

/// Rest DOFs plus N(0, scale²) noise on every DOF: a generic deformed state.
inline Eigen::VectorXd random_state(std::uint64_t seed, kinematics::FrameType type,
                                    const std::vector<Eigen::Vector3d>& frames, double scale) {
  std::mt19937_64 rng(seed * 7919 + 3);
  std::normal_distribution<double> n(0.0, scale);
  Eigen::VectorXd q = kinematics::rest_dofs(type, frames);
  for (Eigen::Index i = 0; i < q.size(); ++i)
    q[i] += n(rng);
  return q;
}

/// DOFs of the affine motion x = L p + b of all frames.
inline Eigen::VectorXd affine_motion(kinematics::FrameType type, const std::vector<Eigen::Vector3d>& frames,
                                     const Eigen::Matrix3d& L, const Eigen::Vector3d& b) {
  PolynomialField field;
  field.L = L;
  field.b = b;
  return field_dofs(type, frames, field);
}

/// A random rotation (uniform axis, angle up to π).
inline Eigen::Matrix3d random_rotation(std::uint64_t seed) {
  std::mt19937_64 rng(seed * 31 + 1);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const double angle = 3.14159 * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

} // namespace framesim::testing
