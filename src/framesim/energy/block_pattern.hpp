#pragma once
/// The fixed block-sparse pattern of a frame-coupling matrix (Hessians, mass matrices): one n×n block per
/// coupled frame pair.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace framesim::energy {

/// Which frame pairs (i, j) couple, with n = block_size DOFs per frame; the pattern is symmetric (every pair is
/// stored as (i, j) and (j, i)) and always holds the diagonal blocks (i, i).
///
/// Blocks are numbered column-frame first: block b = (i, j) lives at b = start(j) + rank of i among the frames
/// coupled to j (sorted). Block values are stored as n×n column-major doubles at blocks[b·n² ...], which maps
/// straight onto the compressed column storage of the assembled Eigen::SparseMatrix (no sort, no search).
class BlockPattern {
public:
  BlockPattern() = default;
  /// `pairs`: coupled frames (either order, duplicates allowed), each in [0, frame_count).
  BlockPattern(std::int32_t frame_count, int block_size, std::span<const std::pair<std::int32_t, std::int32_t>> pairs);

  [[nodiscard]] std::int32_t frame_count() const { return m_frame_count; }
  [[nodiscard]] int block_size() const { return m_block_size; }
  /// Number of stored blocks (ordered pairs).
  [[nodiscard]] std::size_t block_count() const { return m_rows.size(); }
  /// Doubles needed to hold all block values: block_count()·n².
  [[nodiscard]] std::size_t value_count() const {
    return block_count() * static_cast<std::size_t>(m_block_size) * static_cast<std::size_t>(m_block_size);
  }
  /// The block index of pair (row frame i, column frame j); −1 when they do not couple.
  [[nodiscard]] std::int64_t block(std::int32_t i, std::int32_t j) const;

  /// Sets every lower block (i, j), i > j, to the transpose of the upper block (j, i): for symmetric matrices whose
  /// assembly only accumulated the upper blocks (i <= j).
  void mirror_upper(std::span<double> values) const;

  /// The sparse matrix, (frame_count·n)², whose blocks hold `values` (value_count() doubles, layout above).
  [[nodiscard]] Eigen::SparseMatrix<double> assemble(std::span<const double> values) const;

  /// For every block value (the layout above), its index among the stored entries of assemble(): value_count()
  /// entries, a permutation.
  [[nodiscard]] std::vector<std::int32_t> assembled_positions() const;

private:
  std::int32_t m_frame_count = 0;
  int m_block_size = 0;
  std::vector<std::size_t> m_start{0}; ///< #frames + 1, first block of each column frame
  std::vector<std::int32_t> m_rows;    ///< #blocks, row frame of each block, sorted within a column frame
};

} // namespace framesim::energy
