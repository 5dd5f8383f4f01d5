// PointHessianAssembler: the frame blocks of Σ J_aᵀ K_ab J_b against the dense product with the maps' point
// matrices, for affine and quadratic frames on two bodies, repeated points and a cleared, reused assembler; frame
// pairs missing from the pattern are an InternalError.
#include <gtest/gtest.h>

#include <random>
#include <tuple>
#include <vector>

#include "framesim/contact/point_hessian_assembler.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/block_pattern.hpp"

namespace framesim::contact {
namespace {

/// A body of `frames` frames at random places in the unit cube, `points` points each blended from three random
/// frames with random positive weights.
kinematics::LinearMap random_map(kinematics::FrameType type, int frames, int points, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> centres;
  for (int f = 0; f < frames; ++f)
    centres.emplace_back(u(rng), u(rng), u(rng));
  std::vector<kinematics::PointInfluences> influences;
  for (int p = 0; p < points; ++p) {
    kinematics::PointInfluences point;
    point.rest_position = Eigen::Vector3d(u(rng), u(rng), u(rng));
    std::vector<int> chosen;
    while (chosen.size() < 3) {
      const int f = static_cast<int>(u(rng) * frames) % frames;
      if (std::find(chosen.begin(), chosen.end(), f) == chosen.end())
        chosen.push_back(f);
    }
    for (const int f : chosen)
      point.influences.push_back({f, 0.1 + u(rng), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()});
    influences.push_back(point);
  }
  return kinematics::LinearMap(type, centres, influences, kinematics::MapOrder::POINT);
}

class PointHessianAssemblerTest : public ::testing::TestWithParam<kinematics::FrameType> {};

TEST_P(PointHessianAssemblerTest, MatchesTheDenseProductOfPointJacobians) {
  const kinematics::FrameType type = GetParam();
  std::mt19937 rng(20261222);
  const std::vector<kinematics::LinearMap> maps{random_map(type, 4, 9, rng), random_map(type, 3, 7, rng)};
  const int n = kinematics::dof_count(type);
  const std::vector<std::int32_t> offsets{0, 4};
  const Eigen::Index dofs = 7 * n;
  // The stacked point Jacobian: body 0's points then body 1's, over both bodies' DOFs.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * (9 + 7), dofs);
  J.block(0, 0, 27, 4 * n) = Eigen::MatrixXd(maps[0].point_matrix());
  J.block(27, 4 * n, 21, 3 * n) = Eigen::MatrixXd(maps[1].point_matrix());
  const auto row = [](int body, std::size_t point) { return static_cast<Eigen::Index>(3 * (body * 9 + point)); };

  std::vector<std::pair<std::int32_t, std::int32_t>> all;
  for (std::int32_t a = 0; a < 7; ++a)
    for (std::int32_t b = 0; b < 7; ++b)
      all.emplace_back(a, b);
  const energy::BlockPattern pattern(7, n, all);
  PointHessianAssembler assembler({&maps[0], &maps[1]}, offsets);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int round = 0; round < 2; ++round) { // the second round reuses the cleared workspace
    assembler.clear();
    EXPECT_TRUE(assembler.empty());
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(dofs, dofs);
    std::uniform_int_distribution<int> body(0, 1);
    for (int k = 0; k < 40 + 20 * round; ++k) {
      const int ba = body(rng), bb = body(rng);
      const std::size_t pa = static_cast<std::size_t>(rng() % (ba == 0 ? 9 : 7));
      const std::size_t pb = static_cast<std::size_t>(rng() % (bb == 0 ? 9 : 7));
      Eigen::Matrix3d K;
      for (int i = 0; i < 9; ++i)
        K(i / 3, i % 3) = u(rng);
      assembler.add(ba, pa, bb, pb, K);
      expected += J.middleRows(row(ba, pa), 3).transpose() * K * J.middleRows(row(bb, pb), 3);
    }
    EXPECT_FALSE(assembler.empty());
    std::vector<double> blocks(pattern.value_count(), 0.0);
    assembler.add_to(pattern, blocks);
    const Eigen::MatrixXd H = Eigen::MatrixXd(pattern.assemble(blocks));
    EXPECT_LT((H - expected).norm(), 1e-12 * expected.norm()) << "round " << round;
  }
}

INSTANTIATE_TEST_SUITE_P(FrameTypes, PointHessianAssemblerTest,
                         ::testing::Values(kinematics::FrameType::AFFINE, kinematics::FrameType::QUADRATIC));

TEST(PointHessianAssembler, FramePairsOutsideThePatternAreAnError) {
  std::mt19937 rng(7);
  const kinematics::LinearMap map = random_map(kinematics::FrameType::AFFINE, 4, 5, rng);
  const std::vector<std::pair<std::int32_t, std::int32_t>> diagonal{{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  const energy::BlockPattern pattern(4, 12, diagonal);
  PointHessianAssembler assembler({&map}, {0});
  assembler.add(0, 0, 0, 1, Eigen::Matrix3d::Identity()); // points blended from three frames each: off-diagonal
  std::vector<double> blocks(pattern.value_count(), 0.0);
  EXPECT_THROW(assembler.add_to(pattern, blocks), InternalError);
  EXPECT_THROW(PointHessianAssembler({&map}, {0, 4}), InternalError);
}

} // namespace
} // namespace framesim::contact
