#include "framesim/energy/energy_term.hpp"

#include <algorithm>

#include "framesim/core/error.hpp"
#include "framesim/solve/sparse_patterns.hpp"

namespace framesim::energy {

void EnergyTerm::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  g += weight * gradient(q);
}

Eigen::SparseMatrix<double> EnergyTerm::hessian_pattern() const {
  Eigen::SparseMatrix<double> H = hessian(Eigen::VectorXd::Zero(dof_count()));
  H.makeCompressed();
  std::fill(H.valuePtr(), H.valuePtr() + H.nonZeros(), 0.0);
  return H;
}

void EnergyTerm::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent /*tangent*/, double weight,
                                    std::span<const std::int32_t> slots, std::span<double> values) const {
  Eigen::SparseMatrix<double> H = hessian(q);
  H.makeCompressed();
  add_matrix_values(H, weight, slots, values);
}

void EnergyTerm::add_matrix_values(const Eigen::SparseMatrix<double>& A, double weight,
                                   std::span<const std::int32_t> slots, std::span<double> values) {
  FRAMESIM_CHECK(A.isCompressed() && static_cast<std::size_t>(A.nonZeros()) == slots.size(),
                 "a Hessian with {} entries for a pattern of {}: the term's pattern changed", A.nonZeros(),
                 slots.size());
  solve::scatter_add(solve::values_of(A), weight, slots, values);
}

} // namespace framesim::energy
