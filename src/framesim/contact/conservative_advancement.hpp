#pragma once
/// Continuous collision detection of a point moving on a straight line against an obstacle.
#include <Eigen/Core>

#include "framesim/contact/obstacle.hpp"

namespace framesim::contact {

/// Fraction of the current distance a step may close at most (IPC's minimum separation, Li et al. 2020 §4.2):
/// a point at distance d₀ is never moved closer than CCD_SEPARATION · d₀ by one line-search step.
inline constexpr double CCD_SEPARATION = 0.1;

/// Largest α ∈ [0, 1] such that the point x + α' dx keeps a signed distance >= CCD_SEPARATION · d₀ to `obstacle`
/// (at time `time`) for every α' ∈ [0, α], d₀ = its distance at x: conservative advancement (Mirtich 1996), each
/// advance the remaining clearance divided by |dx| and the obstacle's Lipschitz bound (1 for exact signed
/// distances, 1.5 for the interpolated grid of a mesh), so no step tunnels through a thin obstacle. Returns 0 when
/// x is not outside (d₀ <= 0). `x`, `dx`: metres.
[[nodiscard]] double conservative_advancement(const Obstacle& obstacle, double time, const Eigen::Vector3d& x,
                                              const Eigen::Vector3d& dx);

} // namespace framesim::contact
