#include "framesim/solve/sparse_patterns.hpp"

#include <algorithm>

#include "framesim/core/error.hpp"

namespace framesim::solve {

bool same_pattern(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros() || !a.isCompressed() ||
      !b.isCompressed())
    return false;
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}

Eigen::SparseMatrix<double> union_pattern(std::span<const Eigen::SparseMatrix<double>> inputs,
                                          std::vector<Slots>& positions) {
  const Eigen::Index rows = inputs.empty() ? 0 : inputs[0].rows();
  const Eigen::Index cols = inputs.empty() ? 0 : inputs[0].cols();
  for (const auto& A : inputs)
    FRAMESIM_CHECK(A.isCompressed() && A.rows() == rows && A.cols() == cols,
                   "union of a {}x{} pattern with a {}x{} one (or an uncompressed one)", A.rows(), A.cols(), rows,
                   cols);
  // Column by column, the sorted union of the inputs' row indices.
  Eigen::SparseMatrix<double> U(rows, cols);
  std::vector<int> outer(static_cast<std::size_t>(cols) + 1, 0);
  std::vector<int> inner;
  std::vector<int> column;
  for (Eigen::Index c = 0; c < cols; ++c) {
    column.clear();
    for (const auto& A : inputs)
      column.insert(column.end(), A.innerIndexPtr() + A.outerIndexPtr()[c],
                    A.innerIndexPtr() + A.outerIndexPtr()[c + 1]);
    std::sort(column.begin(), column.end());
    column.erase(std::unique(column.begin(), column.end()), column.end());
    inner.insert(inner.end(), column.begin(), column.end());
    outer[static_cast<std::size_t>(c) + 1] = static_cast<int>(inner.size());
  }
  U.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), U.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), U.innerIndexPtr());
  std::fill(U.valuePtr(), U.valuePtr() + U.nonZeros(), 0.0);
  // Each input entry's position: a merge of its column with the union's column (both sorted).
  positions.resize(inputs.size());
  for (std::size_t t = 0; t < inputs.size(); ++t) {
    const auto& A = inputs[t];
    Slots& position = positions[t];
    position.resize(static_cast<std::size_t>(A.nonZeros()));
    for (Eigen::Index c = 0; c < cols; ++c) {
      int u = U.outerIndexPtr()[c];
      for (int k = A.outerIndexPtr()[c]; k < A.outerIndexPtr()[c + 1]; ++k) {
        while (U.innerIndexPtr()[u] != A.innerIndexPtr()[k])
          ++u;
        position[static_cast<std::size_t>(k)] = u;
      }
    }
  }
  return U;
}

Eigen::SparseMatrix<double> restricted_pattern(const Eigen::SparseMatrix<double>& A,
                                               std::span<const Eigen::Index> index, Eigen::Index kept,
                                               Slots& positions) {
  FRAMESIM_CHECK(A.isCompressed() && A.rows() == A.cols() && static_cast<Eigen::Index>(index.size()) == A.rows(),
                 "restriction of a {}x{} matrix with {} indices", A.rows(), A.cols(), index.size());
  // Count the kept entries per kept column, then place them in column order (rows stay sorted).
  Eigen::SparseMatrix<double> R(kept, kept);
  std::vector<int> outer(static_cast<std::size_t>(kept) + 1, 0);
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    const Eigen::Index rc = index[static_cast<std::size_t>(c)];
    if (rc < 0)
      continue;
    for (int k = A.outerIndexPtr()[c]; k < A.outerIndexPtr()[c + 1]; ++k)
      outer[static_cast<std::size_t>(rc) + 1] += index[static_cast<std::size_t>(A.innerIndexPtr()[k])] >= 0;
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(kept); ++c)
    outer[c + 1] += outer[c];
  R.resizeNonZeros(outer.back());
  std::copy(outer.begin(), outer.end(), R.outerIndexPtr());
  std::fill(R.valuePtr(), R.valuePtr() + R.nonZeros(), 0.0);
  positions.assign(static_cast<std::size_t>(A.nonZeros()), -1);
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    const Eigen::Index rc = index[static_cast<std::size_t>(c)];
    if (rc < 0)
      continue;
    int next = outer[static_cast<std::size_t>(rc)];
    for (int k = A.outerIndexPtr()[c]; k < A.outerIndexPtr()[c + 1]; ++k) {
      const Eigen::Index rr = index[static_cast<std::size_t>(A.innerIndexPtr()[k])];
      if (rr < 0)
        continue;
      R.innerIndexPtr()[next] = static_cast<int>(rr);
      positions[static_cast<std::size_t>(k)] = next++;
    }
  }
  return R;
}

std::span<double> zeroed_values_in_pattern(Eigen::SparseMatrix<double>& H, const Eigen::SparseMatrix<double>& pattern) {
  if (!same_pattern(H, pattern))
    H = pattern;
  std::fill(H.valuePtr(), H.valuePtr() + H.nonZeros(), 0.0);
  return {H.valuePtr(), static_cast<std::size_t>(H.nonZeros())};
}

void scatter_add(std::span<const double> source, double weight, std::span<const std::int32_t> slots,
                 std::span<double> target) {
  FRAMESIM_CHECK(source.size() == slots.size(), "{} values for {} slots", source.size(), slots.size());
  double* out = target.data();
  const std::size_t n = source.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t s = slots[k];
    if (s >= 0) {
      FRAMESIM_DCHECK(static_cast<std::size_t>(s) < target.size(), "slot {} of {}", s, target.size());
      out[s] += weight * source[k];
    }
  }
}

void compose_slots(std::span<const std::int32_t> inner, std::span<const std::int32_t> outer, Slots& composed) {
  composed.resize(inner.size());
  for (std::size_t k = 0; k < inner.size(); ++k) {
    const std::int32_t s = inner[k];
    FRAMESIM_CHECK(s < static_cast<std::int32_t>(outer.size()), "slot {} of {}", s, outer.size());
    composed[k] = s >= 0 ? outer[static_cast<std::size_t>(s)] : -1;
  }
}

} // namespace framesim::solve
