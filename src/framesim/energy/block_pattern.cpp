#include "framesim/energy/block_pattern.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"

namespace framesim::energy {

namespace {
constexpr std::size_t PARALLEL_BLOCKS = 2048; ///< mirror_upper runs on one thread below this many blocks
} // namespace

BlockPattern::BlockPattern(std::int32_t frame_count, int block_size,
                           std::span<const std::pair<std::int32_t, std::int32_t>> pairs)
    : m_frame_count(frame_count), m_block_size(block_size) {
  FRAMESIM_CHECK(frame_count >= 0 && block_size > 0, "frame_count {} block_size {}", frame_count, block_size);
  std::vector<std::vector<std::int32_t>> rows(static_cast<std::size_t>(frame_count));
  for (std::int32_t j = 0; j < frame_count; ++j)
    rows[static_cast<std::size_t>(j)].push_back(j);
  for (const auto& [i, j] : pairs) {
    FRAMESIM_CHECK(i >= 0 && i < frame_count && j >= 0 && j < frame_count, "pair ({}, {}) of {} frames", i, j,
                   frame_count);
    rows[static_cast<std::size_t>(j)].push_back(i);
    rows[static_cast<std::size_t>(i)].push_back(j);
  }
  m_start.assign(1, 0);
  for (auto& r : rows) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    m_rows.insert(m_rows.end(), r.begin(), r.end());
    m_start.push_back(m_rows.size());
  }
}

std::int64_t BlockPattern::block(std::int32_t i, std::int32_t j) const {
  if (i < 0 || i >= m_frame_count || j < 0 || j >= m_frame_count)
    return -1;
  const auto first = m_rows.begin() + static_cast<std::ptrdiff_t>(m_start[static_cast<std::size_t>(j)]);
  const auto last = m_rows.begin() + static_cast<std::ptrdiff_t>(m_start[static_cast<std::size_t>(j) + 1]);
  const auto it = std::lower_bound(first, last, i);
  if (it == last || *it != i)
    return -1;
  return static_cast<std::int64_t>(it - m_rows.begin());
}

void BlockPattern::mirror_upper(std::span<double> values) const {
  FRAMESIM_CHECK(values.size() == value_count(), "{} block values for a pattern of {}", values.size(), value_count());
  const auto n = static_cast<std::size_t>(m_block_size);
  const auto column_frames = [&](std::int32_t first, std::int32_t last) {
    for (std::int32_t j = first; j < last; ++j)
      for (std::size_t b = m_start[static_cast<std::size_t>(j)]; b < m_start[static_cast<std::size_t>(j) + 1]; ++b) {
        const std::int32_t i = m_rows[b];
        if (i <= j)
          continue; // (i, j) with i > j is a lower block: the transpose of (j, i)
        const double* upper = values.data() + static_cast<std::size_t>(block(j, i)) * n * n;
        double* lower = values.data() + b * n * n;
        for (std::size_t c = 0; c < n; ++c)
          for (std::size_t r = 0; r < n; ++r)
            lower[r + n * c] = upper[c + n * r];
      }
  };
  // Each lower block is written by its column frame's task and only upper blocks are read: no races.
  if (block_count() < PARALLEL_BLOCKS)
    column_frames(0, m_frame_count);
  else
    tbb::parallel_for(tbb::blocked_range<std::int32_t>(0, m_frame_count, 8),
                      [&](const auto& range) { column_frames(range.begin(), range.end()); });
}

Eigen::SparseMatrix<double> BlockPattern::assemble(std::span<const double> values) const {
  FRAMESIM_CHECK(values.size() == value_count(), "{} block values for a pattern of {}", values.size(), value_count());
  const Eigen::Index n = m_block_size;
  const Eigen::Index size = n * m_frame_count;
  Eigen::SparseMatrix<double> A(size, size);
  A.resizeNonZeros(static_cast<Eigen::Index>(value_count()));
  int* outer = A.outerIndexPtr();
  int* inner = A.innerIndexPtr();
  double* data = A.valuePtr();
  std::size_t k = 0;
  outer[0] = 0;
  for (std::int32_t j = 0; j < m_frame_count; ++j) {
    const std::size_t first = m_start[static_cast<std::size_t>(j)];
    const std::size_t last = m_start[static_cast<std::size_t>(j) + 1];
    for (Eigen::Index c = 0; c < n; ++c) {
      for (std::size_t b = first; b < last; ++b) {
        const double* block = values.data() + b * static_cast<std::size_t>(n * n) + static_cast<std::size_t>(c * n);
        for (Eigen::Index r = 0; r < n; ++r) {
          inner[k] = static_cast<int>(n * m_rows[b] + r);
          data[k] = block[r];
          ++k;
        }
      }
      outer[n * j + c + 1] = static_cast<int>(k);
    }
  }
  return A;
}

std::vector<std::int32_t> BlockPattern::assembled_positions() const {
  const auto n = static_cast<std::size_t>(m_block_size);
  std::vector<std::int32_t> positions(value_count());
  std::int32_t k = 0;
  for (std::int32_t j = 0; j < m_frame_count; ++j)
    for (std::size_t c = 0; c < n; ++c)
      for (std::size_t b = m_start[static_cast<std::size_t>(j)]; b < m_start[static_cast<std::size_t>(j) + 1]; ++b)
        for (std::size_t r = 0; r < n; ++r)
          positions[b * n * n + c * n + r] = k++;
  return positions;
}

} // namespace framesim::energy
