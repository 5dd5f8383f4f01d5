#pragma once
/// Fixed sparsity patterns and scatter maps: how a Hessian is assembled straight into one compressed matrix
/// (no sparse sums, triplets or sorting in the Newton loop).
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/SparseCore>

namespace framesim::solve {

/// A scatter map: slots[k] is where entry k of a source's values goes in a target's values, or −1 to drop it.
using Slots = std::vector<std::int32_t>;

/// True when a and b have the same size and the same compressed pattern (outer and inner indices).
bool same_pattern(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b);

/// The union of the patterns of same-sized compressed `inputs` (values zero; explicit zeros of the inputs kept,
/// like Eigen's A + B), with positions[t][k] = the index in the union's values of input t's entry k.
Eigen::SparseMatrix<double> union_pattern(std::span<const Eigen::SparseMatrix<double>> inputs,
                                          std::vector<Slots>& positions);

/// The pattern of the submatrix A(keep, keep) of a square compressed A (values zero): `index[i]` is i's position
/// among the kept rows/columns or −1, increasing over the kept ones. positions[k] = the index in the result's values
/// of A's entry k, or −1 when its row or column is dropped.
Eigen::SparseMatrix<double> restricted_pattern(const Eigen::SparseMatrix<double>& A,
                                               std::span<const Eigen::Index> index, Eigen::Index kept,
                                               Slots& positions);

/// target[slots[k]] += weight · source[k] for every k with slots[k] >= 0 (source.size() == slots.size()).
void scatter_add(std::span<const double> source, double weight, std::span<const std::int32_t> slots,
                 std::span<double> target);

/// composed[k] = outer[inner[k]] (or −1 where inner[k] < 0): the scatter map of "inner, then outer".
void compose_slots(std::span<const std::int32_t> inner, std::span<const std::int32_t> outer, Slots& composed);

/// Gives H `pattern` unless it has it already (then its storage is kept), sets its values to zero and returns them:
/// the start of every hessian_into().
std::span<double> zeroed_values_in_pattern(Eigen::SparseMatrix<double>& H, const Eigen::SparseMatrix<double>& pattern);

/// The values of a compressed sparse matrix as a span.
inline std::span<double> values_of(Eigen::SparseMatrix<double>& A) {
  return {A.valuePtr(), static_cast<std::size_t>(A.nonZeros())};
}
inline std::span<const double> values_of(const Eigen::SparseMatrix<double>& A) {
  return {A.valuePtr(), static_cast<std::size_t>(A.nonZeros())};
}

} // namespace framesim::solve
