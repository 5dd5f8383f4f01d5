#pragma once
/// hessian() of a term that assembles its values into its own fixed pattern.
#include <Eigen/SparseCore>

#include "framesim/energy/energy_term.hpp"

namespace framesim::energy {

/// The term's hessian_pattern() filled by its add_hessian_values() (weight 1, every entry its own slot,
/// Tangent::CONFIGURED): hessian() for terms whose assembly writes values only.
[[nodiscard]] Eigen::SparseMatrix<double> hessian_from_values(const EnergyTerm& term, const Eigen::VectorXd& q);

} // namespace framesim::energy
