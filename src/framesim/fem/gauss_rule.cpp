#include "framesim/fem/gauss_rule.hpp"

#include <cmath>

#include "framesim/core/error.hpp"

namespace framesim::fem {

GaussRule gauss_legendre(int n) {
  switch (n) {
  case 1:
    return {{0.0}, {2.0}};
  case 2: {
    const double p = 1.0 / std::sqrt(3.0);
    return {{-p, p}, {1.0, 1.0}};
  }
  case 3: {
    const double p = std::sqrt(0.6);
    return {{-p, 0.0, p}, {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0}};
  }
  case 4: {
    // Roots of P₄: ±√(3/7 ∓ 2/7·√(6/5)), weights (18 ± √30)/36.
    const double inner = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
    const double outer = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
    const double w_inner = (18.0 + std::sqrt(30.0)) / 36.0;
    const double w_outer = (18.0 - std::sqrt(30.0)) / 36.0;
    return {{-outer, -inner, inner, outer}, {w_outer, w_inner, w_inner, w_outer}};
  }
  default:
    throw InputError(fmt::format("Gauss-Legendre rule with {} points per direction: allowed are 1 to 4", n));
  }
}

QuadGaussRule quad_gauss_rule(int n) {
  const GaussRule line = gauss_legendre(n);
  QuadGaussRule out;
  for (std::size_t j = 0; j < line.points.size(); ++j)
    for (std::size_t i = 0; i < line.points.size(); ++i) {
      out.points.emplace_back(line.points[i], line.points[j]);
      out.weights.push_back(line.weights[i] * line.weights[j]);
    }
  return out;
}

HexGaussRule hex_gauss_rule(int n) {
  const GaussRule line = gauss_legendre(n);
  HexGaussRule out;
  for (std::size_t k = 0; k < line.points.size(); ++k)
    for (std::size_t j = 0; j < line.points.size(); ++j)
      for (std::size_t i = 0; i < line.points.size(); ++i) {
        out.points.emplace_back(line.points[i], line.points[j], line.points[k]);
        out.weights.push_back(line.weights[i] * line.weights[j] * line.weights[k]);
      }
  return out;
}

} // namespace framesim::fem
