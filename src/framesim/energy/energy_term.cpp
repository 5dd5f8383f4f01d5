#include "framesim/energy/energy_term.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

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

void EnergyTerm::add_hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                   const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(v.size() == dof_count() && out.size() == dof_count(), "{} and {} entries for {} DOFs", v.size(),
                 out.size(), dof_count());
  Eigen::SparseMatrix<double> H = hessian_pattern();
  H.makeCompressed();
  std::vector<std::int32_t> identity(static_cast<std::size_t>(H.nonZeros()));
  std::iota(identity.begin(), identity.end(), 0);
  add_hessian_values(q, tangent, 1.0, identity, std::span<double>(H.valuePtr(), identity.size()));
  out.noalias() += weight * (H * v);
}

void EnergyTerm::add_matrix_values(const Eigen::SparseMatrix<double>& A, double weight,
                                   std::span<const std::int32_t> slots, std::span<double> values) {
  FRAMESIM_CHECK(A.isCompressed() && static_cast<std::size_t>(A.nonZeros()) == slots.size(),
                 "a Hessian with {} entries for a pattern of {}: the term's pattern changed", A.nonZeros(),
                 slots.size());
  solve::scatter_add(solve::values_of(A), weight, slots, values);
}

void EnergyTerm::add_matrix_times(const Eigen::SparseMatrix<double>& A, double weight, const Eigen::VectorXd& v,
                                  Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(v.size() == dof_count() && out.size() == dof_count() && A.rows() == dof_count(),
                 "{} and {} entries, a {}-row matrix for {} DOFs", v.size(), out.size(), A.rows(), dof_count());
  out.noalias() += weight * (A * v);
}

Eigen::SparseMatrix<double> hessian_from_values(const EnergyTerm& term, const Eigen::VectorXd& q) {
  Eigen::SparseMatrix<double> H = term.hessian_pattern();
  H.makeCompressed();
  std::vector<std::int32_t> identity(static_cast<std::size_t>(H.nonZeros()));
  std::iota(identity.begin(), identity.end(), 0);
  term.add_hessian_values(q, solve::Tangent::CONFIGURED, 1.0, identity,
                          std::span<double>(H.valuePtr(), identity.size()));
  return H;
}

} // namespace framesim::energy
