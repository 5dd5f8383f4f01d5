#include "framesim/energy/hessian_from_values.hpp"

#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

namespace framesim::energy {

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
