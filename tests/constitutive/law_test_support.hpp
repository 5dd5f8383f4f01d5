#pragma once
/// Shared inputs of the constitutive tests: the deformation gradients every law is checked at, random rotations,
/// and the seeds (overridable with FRAMESIM_TEST_SEED so a failure can be replayed).
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framesim/constitutive/lame_parameters.hpp"

namespace framesim::testing {

/// A steel-like-but-soft material: E = 1e5 Pa, ν = 0.3 (μ ≈ 3.8e4 Pa, λ ≈ 5.8e4 Pa), so ψ and P are far from 1
/// and the comparisons below are really relative.
inline constitutive::LameParameters test_lame() {
  return constitutive::lame_parameters(1e5, 0.3);
}

/// Seeds of the randomised tests: FRAMESIM_TEST_SEED alone when set, else a fixed list.
inline std::vector<std::uint64_t> test_seeds() {
  if (const char* env = std::getenv("FRAMESIM_TEST_SEED"))
    return {std::stoull(env)};
  return {1, 2, 3, 4, 5, 6, 7, 8};
}

/// A uniformly distributed rotation (normalised Gaussian quaternion).
inline Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

/// A generic deformation gradient: a random rotation times I + 0.3·(uniform [−1, 1] entries), det F > 0.
inline Eigen::Matrix3d random_deformation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (;;) {
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i)
      A(i / 3, i % 3) = uniform(rng);
    const Eigen::Matrix3d F = random_rotation(rng) * (Eigen::Matrix3d::Identity() + 0.3 * A);
    if (F.determinant() > 0.1)
      return F;
  }
}

/// U diag(s) Vᵀ with random rotations U, V.
inline Eigen::Matrix3d with_singular_values(std::mt19937_64& rng, const Eigen::Vector3d& s) {
  return random_rotation(rng) * s.asDiagonal() * random_rotation(rng).transpose();
}

/// The families of F every law is checked at (docs/conventions.md, "Tests").
enum class DeformationCase { IDENTITY, RANDOM, NEAR_SINGULAR, INVERTED, LARGE_STRETCH };

inline std::string to_string(DeformationCase c) {
  switch (c) {
  case DeformationCase::IDENTITY:
    return "identity";
  case DeformationCase::RANDOM:
    return "random";
  case DeformationCase::NEAR_SINGULAR:
    return "near_singular";
  case DeformationCase::INVERTED:
    return "inverted";
  case DeformationCase::LARGE_STRETCH:
    return "large_stretch";
  }
  return "unknown";
}

/// A deformation gradient of family `c`: det F ≈ 1e-3 for NEAR_SINGULAR, det F < 0 (σ = 1.1, 0.9, −0.7) for
/// INVERTED, a ×3 stretch with mild lateral change for LARGE_STRETCH; all rotated randomly on both sides.
inline Eigen::Matrix3d deformation(DeformationCase c, std::mt19937_64& rng) {
  switch (c) {
  case DeformationCase::IDENTITY:
    return Eigen::Matrix3d::Identity();
  case DeformationCase::RANDOM:
    return random_deformation(rng);
  case DeformationCase::NEAR_SINGULAR:
    return with_singular_values(rng, {1.3, 0.8, 1e-3 / 1.04});
  case DeformationCase::INVERTED:
    return with_singular_values(rng, {1.1, 0.9, -0.7});
  case DeformationCase::LARGE_STRETCH:
    return with_singular_values(rng, {3.0, 0.9, 1.1});
  }
  return Eigen::Matrix3d::Identity();
}

} // namespace framesim::testing
