#pragma once
/// The first-order upwind update of the fast-marching eikonal solver.
#include <algorithm>
#include <array>
#include <cmath>

namespace framesim::distance {

/// One upwind term of the update: the smaller neighbour distance `value` (metres of the metric) along an axis
/// and the metric length `step` (metres) of the step to it: spacing along the axis times the face slowness.
struct UpwindTerm {
  double value;
  double step;
};

/// Solves Σ_i max(d − a_i, 0)² / τ_i² = 1 for d, the first-order upwind discretisation of |∇d| = s
/// (Sethian 1996), given up to three axis terms (a_i = `value`, τ_i = `step` > 0).
///
/// Terms are used in increasing order of a_i; a term is dropped when the root using it would not exceed its
/// value (the standard fallback of dropping the largest neighbour). With one term d = a + τ exactly, so along
/// an axis the solver sums the face lengths τ. The discriminant is written as
/// A − Σ_{i<j} w_i w_j (a_i − a_j)² (A = Σ w_i, w_i = 1/τ_i²), which avoids cancellation.
/// @param terms  `count` terms (1 <= count <= 3), in any order; reordered in place
inline double eikonal_update(std::array<UpwindTerm, 3>& terms, int count) {
  std::sort(terms.begin(), terms.begin() + count,
            [](const UpwindTerm& x, const UpwindTerm& y) { return x.value < y.value; });
  const double a0 = terms[0].value;
  double best = a0 + terms[0].step;
  double w_sum = 1.0 / (terms[0].step * terms[0].step);
  double wb_sum = 0.0; // Σ w_i b_i with b_i = a_i − a0
  double cross = 0.0;  // Σ_{i<j} w_i w_j (b_i − b_j)²
  std::array<double, 3> w{w_sum, 0.0, 0.0};
  for (int m = 1; m < count; ++m) {
    if (best <= terms[m].value)
      break; // the next neighbour is not upwind of the current root
    w[m] = 1.0 / (terms[m].step * terms[m].step);
    const double bm = terms[m].value - a0;
    for (int i = 0; i < m; ++i) {
      const double diff = bm - (terms[i].value - a0);
      cross += w[i] * w[m] * diff * diff;
    }
    w_sum += w[m];
    wb_sum += w[m] * bm;
    const double disc = w_sum - cross;
    if (disc < 0.0)
      break; // no valid root with this neighbour: keep the previous one
    best = a0 + (wb_sum + std::sqrt(disc)) / w_sum;
  }
  return best;
}

} // namespace framesim::distance
