#include "framesim/solve/objective.hpp"

#include <algorithm>

#include "framesim/core/error.hpp"
#include "framesim/solve/sparse_patterns.hpp"

namespace framesim::solve {

Eigen::SparseMatrix<double> Objective::hessian_pattern() const {
  Eigen::SparseMatrix<double> H = hessian(Eigen::VectorXd::Zero(size()));
  H.makeCompressed();
  std::fill(H.valuePtr(), H.valuePtr() + H.nonZeros(), 0.0);
  return H;
}

void Objective::add_hessian_values(const Eigen::VectorXd& q, Tangent /*tangent*/, double weight,
                                   std::span<const std::int32_t> slots, std::span<double> values) const {
  Eigen::SparseMatrix<double> H = hessian(q);
  H.makeCompressed();
  FRAMESIM_CHECK(static_cast<std::size_t>(H.nonZeros()) == slots.size(),
                 "the Hessian has {} entries, its pattern {}: the pattern changed", H.nonZeros(), slots.size());
  scatter_add(values_of(H), weight, slots, values);
}

void Objective::hessian_into(const Eigen::VectorXd& q, Tangent /*tangent*/, Eigen::SparseMatrix<double>& H) const {
  H = hessian(q);
  H.makeCompressed();
}

void Objective::hessian_times(const Eigen::VectorXd& q, Tangent tangent, const Eigen::VectorXd& v,
                              Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(v.size() == size(), "a vector of {} entries for {} DOFs", v.size(), size());
  Eigen::SparseMatrix<double> H;
  hessian_into(q, tangent, H);
  out.resize(size());
  out.noalias() = H * v; // both triangles stored
}

} // namespace framesim::solve
