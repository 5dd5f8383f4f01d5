#pragma once
/// The smooth log barrier of Incremental Potential Contact (Li et al. 2020, "Incremental Potential Contact:
/// intersection- and inversion-free, large-deformation dynamics", ACM TOG 39(4), eq. 6).

namespace framesim::contact {

/// b(d) = −(d − d̂)² ln(d / d̂) for 0 < d < d̂, 0 for d >= d̂ and +inf for d <= 0: the barrier on a signed distance
/// d (metres) with activation distance `dhat` d̂ > 0 (metres). C² at d̂ (b, b' and b'' vanish there), monotonically
/// decreasing and convex on (0, d̂), unbounded as d → 0⁺. Units: m².
[[nodiscard]] double barrier(double d, double dhat);
/// b'(d) = −2(d − d̂) ln(d/d̂) − (d − d̂)²/d on (0, d̂), 0 beyond; metres. −inf for d <= 0.
[[nodiscard]] double barrier_first_derivative(double d, double dhat);
/// b''(d) = −2 ln(d/d̂) − 4(d − d̂)/d + (d − d̂)²/d² on (0, d̂), 0 beyond; dimensionless, >= 0. +inf for d <= 0.
[[nodiscard]] double barrier_second_derivative(double d, double dhat);

} // namespace framesim::contact
