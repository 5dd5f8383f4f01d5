#pragma once
// Timoshenko beam theory for the examples' cantilevers, the analytic answer the CLI tests compare with: a square
// section of side b clamped at x0, a total downward load P spread uniformly over [l0, l1] (the examples' loaded
// voxel layer), Young's modulus E(s) along the beam, Cowper's shear coefficient κ = 10 (1 + ν) / (12 + 11 ν) for a
// rectangle. A unit load at ξ deflects the point x by
//   w(x; ξ) = ∫_{x0}^{min(x, ξ)} [ (x − s)(ξ − s) / (E(s) I) + 1 / (κ G(s) A) ] ds,   I = b⁴ / 12, A = b², G = E / (2
//   (1 + ν)),
// (bending by the unit-load method, plus shear), and the spread load deflects it by P times the mean of w over ξ.
#include <algorithm>
#include <cmath>

namespace framesim::testing {

/// ∫_a^b f by composite Simpson on n (even) intervals; exact for the cubic integrands of a homogeneous beam.
template <class F>
double simpson(F f, double a, double b, int n = 64) {
  if (b <= a)
    return 0.0;
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i)
    sum += (i % 2 == 1 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

/// Downward deflection at x (positive) of the cantilever described above.
template <class YoungsModulus>
double timoshenko_deflection(double x, double x0, double l0, double l1, double P, double b, double nu,
                             YoungsModulus E) {
  const double I = b * b * b * b / 12.0, A = b * b;
  const double kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
  const auto unit = [&](double xi) {
    return simpson(
        [&](double s) {
          const double e = E(s);
          return (x - s) * (xi - s) / (e * I) + 2.0 * (1.0 + nu) / (kappa * e * A);
        },
        x0, std::min(x, xi), 256);
  };
  // w(x; ξ) has a kink at ξ = x: integrate the two sides separately.
  const double below = simpson(unit, l0, std::clamp(x, l0, l1)), above = simpson(unit, std::clamp(x, l0, l1), l1);
  return P * (below + above) / (l1 - l0);
}

} // namespace framesim::testing
