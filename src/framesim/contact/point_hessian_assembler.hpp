#pragma once
/// Frame blocks of Jᵀ K J for energies of collision points whose point–point Hessian blocks K are known: the
/// body–body contact and friction terms.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framesim/energy/block_pattern.hpp"
#include "framesim/kinematics/linear_map.hpp"

namespace framesim::contact {

/// Accumulates H = Σ J_aᵀ K_ab J_b over point pairs (a, b), points of several bodies whose frames sit in one stacked
/// frame numbering (body i's frame f is frame_offsets[i] + f), and adds H's frame blocks to a BlockPattern's values.
///
/// Two stages, H = Jᵀ (K J), both run by add_to() (add() only records): first the rows of K J, one 3 × n block per
/// (point a, frame g of b), with the Kronecker structure of the point Jacobian (∂x/∂q_g = [φ₀ I₃ | I₃ ⊗ φ₁..ᴹᵀ],
/// kinematics/jacobian_blocks.hpp), 9(1+M) multiply-adds per frame of b; then each row times J_aᵀ once, 3n(1+M)
/// per (row, frame of a).
/// A point close to many triangles therefore costs its frames once, not once per pair: the cost is linear in the
/// number of point pairs plus the number of (point, frame) rows, where forming J_pairᵀ K J_pair per pair costs
/// (frames of the pair)² dense n×12·12×n products.
class PointHessianAssembler {
public:
  PointHessianAssembler() = default;
  /// `maps`: each body's point map (same frame type for all; they must outlive the assembler); `frame_offsets`: the
  /// stacked index of each body's frame 0.
  PointHessianAssembler(std::vector<const kinematics::LinearMap*> maps, std::vector<std::int32_t> frame_offsets);

  /// Forgets every added block (keeps the workspace).
  void clear();
  /// H += J_aᵀ K J_b, a = point `point_a` of body `body_a`, b likewise; K 3×3 (N/m). Recorded; the products are
  /// formed by add_to(). Not thread-safe (one assembler per thread).
  void add(int body_a, std::size_t point_a, int body_b, std::size_t point_b, const Eigen::Matrix3d& K);
  /// Adds H's block (f, g) to `blocks` at pattern.block(f, g) (layout of energy::BlockPattern), for every frame pair
  /// H couples; each must be in the pattern (InternalError otherwise). `blocks`: pattern.value_count() doubles.
  /// Parallel (TBB) over rows, then over column frames, each summing in a fixed order: deterministic.
  void add_to(const energy::BlockPattern& pattern, std::span<double> blocks);
  /// The maps it was built for (a copy of its owner rebuilds it when these moved).
  [[nodiscard]] const std::vector<const kinematics::LinearMap*>& maps() const { return m_maps; }
  /// True when nothing was added since the last clear().
  [[nodiscard]] bool empty() const { return m_used.empty(); }

private:
  /// One add(): point b's frames into row `row` (point a).
  struct Contribution {
    std::size_t row = 0;
    int body = 0;
    std::size_t point = 0;
    Eigen::Matrix3d K = Eigen::Matrix3d::Zero();
  };
  /// One row block of K J: the row point's 3 rows against the n DOFs of stacked frame `frame`.
  struct Entry {
    std::int32_t frame = 0;
    std::size_t values = 0; ///< offset of its 3 × n values (column-major) in the row's m_values
  };
  [[nodiscard]] std::size_t row_of(int body, std::size_t point);

  std::vector<const kinematics::LinearMap*> m_maps;
  std::vector<std::int32_t> m_frame_offsets;
  std::vector<std::size_t> m_point_offsets{0};            ///< #bodies + 1: global index of each body's point 0
  int m_monomials = 0;                                    ///< M of the frame type
  int m_frame_dofs = 0;                                   ///< n = 3 (1 + M)
  std::vector<std::int32_t> m_row;                        ///< per global point: its row, −1 when unused
  std::vector<std::size_t> m_used;                        ///< global point of each row
  std::vector<std::pair<int, std::size_t>> m_used_points; ///< (body, point) of each row
  std::vector<Contribution> m_contributions;
  // add_to()'s workspace (kept across calls).
  std::vector<std::size_t> m_row_start, m_order;                            ///< contributions grouped by row
  std::vector<std::vector<Entry>> m_entries;                                ///< per row, its frames
  std::vector<std::vector<double>> m_values;                                ///< per row, 3n doubles per entry
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> m_by_frame; ///< per frame g: (row, value offset)
};

} // namespace framesim::contact
