#include "framesim/energy/sparse_sum.hpp"

#include <algorithm>

#include "framesim/core/error.hpp"

namespace framesim::energy {

namespace {

bool pattern_equals(const Eigen::SparseMatrix<double>& A, const std::vector<int>& outer,
                    const std::vector<int>& inner) {
  const auto n = static_cast<std::size_t>(A.outerSize()) + 1;
  const auto nnz = static_cast<std::size_t>(A.nonZeros());
  return outer.size() == n && inner.size() == nnz && std::equal(outer.begin(), outer.end(), A.outerIndexPtr()) &&
         std::equal(inner.begin(), inner.end(), A.innerIndexPtr());
}

void store_pattern(const Eigen::SparseMatrix<double>& A, std::vector<int>& outer, std::vector<int>& inner) {
  outer.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1);
  inner.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
}

} // namespace

bool SparseSum::same_patterns(std::span<const Eigen::SparseMatrix<double>> inputs) const {
  if (inputs.size() != m_outer.size())
    return false;
  for (std::size_t t = 0; t < inputs.size(); ++t)
    if (!pattern_equals(inputs[t], m_outer[t], m_inner[t]))
      return false;
  return true;
}

void SparseSum::rebuild(std::span<const Eigen::SparseMatrix<double>> inputs) {
  const Eigen::Index rows = inputs.empty() ? 0 : inputs[0].rows();
  const Eigen::Index cols = inputs.empty() ? 0 : inputs[0].cols();
  // The union pattern: column by column, the sorted union of the inputs' row indices.
  std::vector<Eigen::Triplet<double>> entries;
  std::size_t total = 0;
  for (const auto& A : inputs)
    total += static_cast<std::size_t>(A.nonZeros());
  entries.reserve(total);
  for (const auto& A : inputs)
    for (Eigen::Index c = 0; c < A.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
        entries.emplace_back(static_cast<int>(it.row()), static_cast<int>(c), 0.0);
  m_union = Eigen::SparseMatrix<double>(rows, cols);
  m_union.setFromTriplets(entries.begin(), entries.end());
  m_union.makeCompressed();
  // Each input entry's position: a merge of its column with the union's column.
  m_outer.resize(inputs.size());
  m_inner.resize(inputs.size());
  m_position.resize(inputs.size());
  for (std::size_t t = 0; t < inputs.size(); ++t) {
    const auto& A = inputs[t];
    store_pattern(A, m_outer[t], m_inner[t]);
    auto& position = m_position[t];
    position.resize(static_cast<std::size_t>(A.nonZeros()));
    for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
      std::int64_t u = m_union.outerIndexPtr()[c];
      for (int k = A.outerIndexPtr()[c]; k < A.outerIndexPtr()[c + 1]; ++k) {
        while (m_union.innerIndexPtr()[u] != A.innerIndexPtr()[k])
          ++u;
        position[static_cast<std::size_t>(k)] = u;
      }
    }
  }
}

Eigen::SparseMatrix<double> SparseSum::operator()(std::span<const Eigen::SparseMatrix<double>> inputs,
                                                  std::span<const double> weights) {
  FRAMESIM_CHECK(inputs.size() == weights.size(), "{} matrices, {} weights", inputs.size(), weights.size());
  for (const auto& A : inputs)
    FRAMESIM_CHECK(A.isCompressed() && A.rows() == inputs[0].rows() && A.cols() == inputs[0].cols(),
                   "sparse sum of a {}x{} matrix with a {}x{} one (or an uncompressed one)", A.rows(), A.cols(),
                   inputs[0].rows(), inputs[0].cols());
  const std::lock_guard lock(m_mutex);
  if (!same_patterns(inputs))
    rebuild(inputs);
  Eigen::SparseMatrix<double> sum = m_union;
  double* values = sum.valuePtr();
  std::fill(values, values + sum.nonZeros(), 0.0);
  for (std::size_t t = 0; t < inputs.size(); ++t) {
    const double* a = inputs[t].valuePtr();
    const double w = weights[t];
    const auto& position = m_position[t];
    for (std::size_t k = 0; k < position.size(); ++k)
      values[position[k]] += w * a[k];
  }
  return sum;
}

Eigen::SparseMatrix<double> SparseRestriction::operator()(const Eigen::SparseMatrix<double>& A,
                                                          std::span<const Eigen::Index> index, Eigen::Index kept) {
  FRAMESIM_CHECK(A.isCompressed() && A.rows() == A.cols() && static_cast<Eigen::Index>(index.size()) == A.rows(),
                 "restriction of a {}x{} matrix with {} indices", A.rows(), A.cols(), index.size());
  const std::lock_guard lock(m_mutex);
  if (!pattern_equals(A, m_outer, m_inner) || m_result.rows() != kept) {
    store_pattern(A, m_outer, m_inner);
    // Count the kept entries per kept column, then place them in column order (rows stay sorted).
    m_result = Eigen::SparseMatrix<double>(kept, kept);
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
    m_result.resizeNonZeros(outer.back());
    std::copy(outer.begin(), outer.end(), m_result.outerIndexPtr());
    m_position.assign(static_cast<std::size_t>(A.nonZeros()), -1);
    for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
      const Eigen::Index rc = index[static_cast<std::size_t>(c)];
      if (rc < 0)
        continue;
      int next = outer[static_cast<std::size_t>(rc)];
      for (int k = A.outerIndexPtr()[c]; k < A.outerIndexPtr()[c + 1]; ++k) {
        const Eigen::Index rr = index[static_cast<std::size_t>(A.innerIndexPtr()[k])];
        if (rr < 0)
          continue;
        m_result.innerIndexPtr()[next] = static_cast<int>(rr);
        m_position[static_cast<std::size_t>(k)] = next++;
      }
    }
  }
  Eigen::SparseMatrix<double> out = m_result;
  const double* a = A.valuePtr();
  double* values = out.valuePtr();
  for (std::size_t k = 0; k < m_position.size(); ++k)
    if (m_position[k] >= 0)
      values[m_position[k]] = a[k];
  return out;
}

} // namespace framesim::energy
