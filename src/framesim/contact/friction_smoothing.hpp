#pragma once
/// The C¹ smoothing of Coulomb's law that IPC's lagged friction potential uses (Li et al. 2020, eqs. 14–16),
/// written for a sliding displacement y = |u| over a step instead of a speed (ε_u = ε_v h).

namespace framesim::contact {

/// f₀(y) = −y³/(3ε²) + y²/ε + ε/3 for 0 <= y < ε, y beyond: the friction potential's profile (metres), with
/// f₀' = f₁. `epsilon`: ε > 0, metres: the slip below which friction acts as a stiff spring (static friction).
[[nodiscard]] inline double friction_f0(double y, double epsilon) {
  if (y >= epsilon)
    return y;
  return -y * y * y / (3.0 * epsilon * epsilon) + y * y / epsilon + epsilon / 3.0;
}
/// f₁(y) = f₀'(y) = 2y/ε − y²/ε² for y < ε, 1 beyond: the fraction of μλ the friction force reaches.
[[nodiscard]] inline double friction_f1(double y, double epsilon) {
  if (y >= epsilon)
    return 1.0;
  return 2.0 * y / epsilon - y * y / (epsilon * epsilon);
}
/// f₁(y)/y = 2/ε − y/ε² for y < ε, 1/y beyond (finite at y = 0: 2/ε); 1/m.
[[nodiscard]] inline double friction_f1_over_y(double y, double epsilon) {
  if (y >= epsilon)
    return 1.0 / y;
  return 2.0 / epsilon - y / (epsilon * epsilon);
}
/// (f₁'(y) y − f₁(y)) / y³ = −1/(ε² y) for y < ε, −1/y³ beyond: the coefficient of u uᵀ in the Hessian of
/// f₀(|u|); 1/m³. Callers multiply it by u uᵀ, so the y → 0 singularity cancels (|u uᵀ|/y = y).
[[nodiscard]] inline double friction_f2_over_y3(double y, double epsilon) {
  if (y >= epsilon)
    return -1.0 / (y * y * y);
  return -1.0 / (epsilon * epsilon * y);
}

} // namespace framesim::contact
