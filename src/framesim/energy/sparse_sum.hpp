#pragma once
/// Weighted sums of sparse matrices with fixed patterns (the Hessians of energy terms), reusing the union pattern
/// and one scatter map per input while the inputs' patterns stay the same (the Performance issue: no sparse
/// algebra or sorting in the Newton loop).
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include <Eigen/SparseCore>

namespace framesim::energy {

/// Σ_t w_t A_t over inputs of one size. The union pattern (explicit zeros kept, like Eigen's A + B) and the
/// position of every input entry in it are computed on the first call and whenever an input's pattern differs from
/// the last call's (compared index by index); otherwise a sum is one pass over the values. The entries are added in
/// input order, ((0 + w_0 a_0) + w_1 a_1) + …, the same bits as summing the matrices one by one with Eigen.
/// Thread-safe (a mutex guards the cached pattern).
class SparseSum {
public:
  [[nodiscard]] Eigen::SparseMatrix<double> operator()(std::span<const Eigen::SparseMatrix<double>> inputs,
                                                       std::span<const double> weights);

private:
  [[nodiscard]] bool same_patterns(std::span<const Eigen::SparseMatrix<double>> inputs) const;
  void rebuild(std::span<const Eigen::SparseMatrix<double>> inputs);

  std::mutex m_mutex;
  std::vector<std::vector<int>> m_outer, m_inner;    ///< each input's compressed pattern at the last rebuild
  std::vector<std::vector<std::int64_t>> m_position; ///< each input entry's index in the union's values
  Eigen::SparseMatrix<double> m_union;
};

/// The submatrix A(keep, keep) of a square sparse matrix, for the free DOFs of a solve: `index[i]` is i's position
/// among the kept rows/columns or −1, increasing over the kept ones (so rows stay sorted). The sub-pattern and each
/// kept entry's position in it are cached while A's pattern stays the same (compared index by index). Thread-safe.
class SparseRestriction {
public:
  [[nodiscard]] Eigen::SparseMatrix<double> operator()(const Eigen::SparseMatrix<double>& A,
                                                       std::span<const Eigen::Index> index, Eigen::Index kept);

private:
  std::mutex m_mutex;
  std::vector<int> m_outer, m_inner;    ///< A's pattern at the last rebuild
  std::vector<std::int64_t> m_position; ///< A's entry k → its index in m_result's values, or −1
  Eigen::SparseMatrix<double> m_result;
};

} // namespace framesim::energy
