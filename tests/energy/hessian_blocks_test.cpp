// Kronecker-structured frame-pair Hessian blocks (energy/hessian_blocks.hpp) against the dense J_aᵀ C J_b.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "framesim/energy/block_pattern.hpp"
#include "framesim/energy/hessian_blocks.hpp"
#include "framesim/kinematics/jacobian_blocks.hpp"

namespace framesim::energy {
namespace {

/// `block` (frame DOF order) with its rows and columns in the row-interleaved order of the kernel.
template <int M, class Block>
Block interleaved(const Block& block) {
  Block out;
  for (int j = 0; j < block.cols(); ++j)
    for (int i = 0; i < block.rows(); ++i)
      out(i, j) = block(frame_dof_of_interleaved(M, i), frame_dof_of_interleaved(M, j));
  return out;
}

/// Blocks with frames[a] <= frames[b] hold J_aᵀ C J_b (twice: two calls add), the others stay zero.
template <int M>
void check_against_dense(int k, unsigned seed) {
  constexpr int R = 1 + M;
  constexpr int N = 3 * R;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix9d C;
  for (int i = 0; i < 81; ++i)
    C.data()[i] = u(rng);
  C = (C + C.transpose()).eval(); // a tangent is symmetric
  std::vector<Eigen::Matrix<double, R, 3>> G(static_cast<std::size_t>(k));
  std::vector<const double*> pointers;
  for (auto& g : G) {
    for (int i = 0; i < R * 3; ++i)
      g.data()[i] = u(rng);
    pointers.push_back(g.data());
  }
  // Every ordered slot pair has its own block: pair[b·k + a] = b·k + a.
  std::vector<std::int64_t> pair(static_cast<std::size_t>(k * k));
  for (int i = 0; i < k * k; ++i)
    pair[static_cast<std::size_t>(i)] = i;
  // Frames in a scrambled order, as samples list them by weight, not by index.
  std::vector<std::int32_t> frames(static_cast<std::size_t>(k));
  for (int a = 0; a < k; ++a)
    frames[static_cast<std::size_t>(a)] = (5 * a + 3) % (k + 4);
  std::vector<double> blocks(static_cast<std::size_t>(k * k * N * N), 0.0);
  std::vector<double> workspace(kronecker_workspace_size<M>(k));
  for (int twice = 0; twice < 2; ++twice)
    add_kronecker_hessian_blocks<M>(C, pointers.data(), frames.data(), k, pair.data(), blocks.data(), workspace.data());
  double scale = 0.0;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      const auto Ja = kinematics::deformation_gradient_jacobian_block<R>(G[static_cast<std::size_t>(a)]);
      const auto Jb = kinematics::deformation_gradient_jacobian_block<R>(G[static_cast<std::size_t>(b)]);
      const bool upper = frames[static_cast<std::size_t>(a)] <= frames[static_cast<std::size_t>(b)];
      const Eigen::Matrix<double, N, N> dense =
          upper ? interleaved<M>(Eigen::Matrix<double, N, N>(2.0 * Ja.transpose() * C * Jb))
                : Eigen::Matrix<double, N, N>::Zero();
      const Eigen::Map<const Eigen::Matrix<double, N, N>> block(blocks.data() +
                                                                static_cast<std::size_t>(b * k + a) * N * N);
      scale = std::max(scale, dense.cwiseAbs().maxCoeff());
      EXPECT_LT((block - dense).cwiseAbs().maxCoeff(), 1e-13 * dense.cwiseAbs().maxCoeff() + 1e-14)
          << "M = " << M << ", slots " << a << ", " << b;
    }
  EXPECT_GT(scale, 0.1);
}

TEST(HessianBlocks, KroneckerMatchesDenseForEveryFrameType) {
  for (unsigned seed = 0; seed < 3; ++seed) {
    check_against_dense<0>(1, seed); // NODE (FEM nodes), a single slot
    check_against_dense<0>(8, seed); // hex8 element
    check_against_dense<3>(4, seed); // affine
    check_against_dense<3>(7, seed);
    check_against_dense<9>(4, seed); // quadratic
  }
}

TEST(HessianBlocks, AnAsymmetricTangentIsSymmetrised) {
  // C with an antisymmetric part: the blocks are those of (C + Cᵀ)/2, so the assembled Hessian is symmetric.
  Matrix9d C = Matrix9d::Identity();
  C(0, 4) = 1.0; // C(4, 0) stays 0
  Eigen::Matrix<double, 4, 3> G;
  G << 0.5, 0.0, 0.0, 0.1, 0.2, 0.3, -0.2, 0.4, 0.1, 0.0, 0.0, 1.0;
  const double* pointers[2] = {G.data(), G.data()};
  const std::int32_t frames[2] = {0, 1};
  // Slot pair (a, b) at b·2 + a; as a BlockPattern of frames {0, 1}: (0,0) = 0, (1,0) = 1, (0,1) = 2, (1,1) = 3.
  const std::int64_t pair[4] = {0, 1, 2, 3};
  std::vector<double> blocks(4 * 144, 0.0), workspace(kronecker_workspace_size<3>(2));
  add_kronecker_hessian_blocks<3>(C, pointers, frames, 2, pair, blocks.data(), workspace.data());
  const BlockPattern pattern(2, 12, std::vector<std::pair<std::int32_t, std::int32_t>>{{0, 1}});
  ASSERT_EQ(pattern.block(1, 0), 1);
  ASSERT_EQ(pattern.block(0, 1), 2);
  pattern.mirror_upper(blocks);
  const Eigen::Map<const Eigen::Matrix<double, 12, 12>> ab(blocks.data() + 2 * 144), ba(blocks.data() + 1 * 144);
  EXPECT_EQ(ab, ba.transpose());
  const Matrix9d Cs = 0.5 * (C + C.transpose());
  const auto J = kinematics::deformation_gradient_jacobian_block<4>(G);
  EXPECT_LT((ab - interleaved<3>(Eigen::Matrix<double, 12, 12>(J.transpose() * Cs * J))).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(HessianBlocks, TheInterleavedOrderIsAPermutationOfTheFrameDofs) {
  // Affine: row r of F moves translation r and the linear coefficients 3 + 3r .. 5 + 3r.
  const int expected[12] = {0, 3, 4, 5, 1, 6, 7, 8, 2, 9, 10, 11};
  for (int i = 0; i < 12; ++i)
    EXPECT_EQ(frame_dof_of_interleaved(3, i), expected[i]) << i;
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(frame_dof_of_interleaved(0, i), i); // nodes: the identity
  std::vector<int> seen(30, 0);
  for (int i = 0; i < 30; ++i)
    ++seen[static_cast<std::size_t>(frame_dof_of_interleaved(9, i))]; // quadratic
  EXPECT_EQ(seen, std::vector<int>(30, 1));
}

} // namespace
} // namespace framesim::energy
