#pragma once
/// Gauss–Legendre quadrature rules on [-1,1], the square [-1,1]² and the cube [-1,1]³.
#include <vector>

#include <Eigen/Core>

namespace framesim::fem {

/// A 1D rule: ∫_{-1}^{1} f(ξ) dξ ≈ Σ_g weights[g] f(points[g]).
struct GaussRule {
  std::vector<double> points;  ///< #points abscissae in (-1, 1), increasing
  std::vector<double> weights; ///< #points weights, > 0, Σ = 2
};

/// A tensor-product rule on the square: ∫ f dξ dη ≈ Σ_g weights[g] f(points[g]).
struct QuadGaussRule {
  std::vector<Eigen::Vector2d> points; ///< n² points (ξ fastest, then η)
  std::vector<double> weights;         ///< n² weights, Σ = 4
};

/// A tensor-product rule on the cube: ∫ f dξ dη dζ ≈ Σ_g weights[g] f(points[g]).
struct HexGaussRule {
  std::vector<Eigen::Vector3d> points; ///< n³ points (ξ fastest, then η, then ζ)
  std::vector<double> weights;         ///< n³ weights, Σ = 8
};

/// The n-point Gauss–Legendre rule, exact for polynomials of degree <= 2n − 1 (Abramowitz & Stegun, Table 25.4).
/// Throws InputError when n is outside 1..4.
GaussRule gauss_legendre(int n);

/// The n×n tensor-product Gauss rule on [-1,1]², exact for polynomials of degree <= 2n − 1 in each variable.
/// Throws InputError when n is outside 1..4.
QuadGaussRule quad_gauss_rule(int n);

/// The n×n×n tensor-product Gauss rule on [-1,1]³, exact for polynomials of degree <= 2n − 1 in each variable.
/// Throws InputError when n is outside 1..4.
HexGaussRule hex_gauss_rule(int n);

} // namespace framesim::fem
