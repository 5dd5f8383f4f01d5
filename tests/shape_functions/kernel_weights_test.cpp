// Analytic derivatives of the Shepard and hat baselines against central finite differences.
#include <gtest/gtest.h>

#include <random>

#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/shape_functions/kernel_weights.hpp"
#include "shape_functions/shape_test_scenes.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

shape_functions::ShapeFunctions kernel_setup(shape_functions::ShapeFunctionKind kind) {
  shape_functions::ShapeFunctions sf;
  sf.kind = kind;
  sf.influences = 3;
  sf.shepard_power = 2.5;
  sf.hat_radius = 0.35;
  // Two point frames and one region frame (a face-like box).
  sf.frame_regions = {Eigen::AlignedBox3d(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.0)),
                      Eigen::AlignedBox3d(Eigen::Vector3d(0.3, 0.1, 0.0), Eigen::Vector3d(0.3, 0.1, 0.0)),
                      Eigen::AlignedBox3d(Eigen::Vector3d(-0.2, -0.1, -0.1), Eigen::Vector3d(-0.2, 0.1, 0.1)),
                      Eigen::AlignedBox3d(Eigen::Vector3d(0.1, 0.3, 0.05), Eigen::Vector3d(0.1, 0.3, 0.05))};
  for (const auto& b : sf.frame_regions)
    sf.frame_positions.push_back(b.center());
  return sf;
}

double weight_of(const std::vector<shape_functions::Influence>& list, std::int32_t frame) {
  for (const auto& f : list)
    if (f.frame == frame)
      return f.weight;
  return 0.0;
}

class KernelDerivatives : public ::testing::TestWithParam<shape_functions::ShapeFunctionKind> {};

TEST_P(KernelDerivatives, GradientAndHessianMatchFiniteDifferences) {
  const shape_functions::ShapeFunctions sf = kernel_setup(GetParam());
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coord(-0.15, 0.25);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d x(coord(rng), coord(rng), coord(rng));
    const auto list = shape_functions::kernel_influences(sf, x);
    // Finite differences are only meaningful where the top-k set does not change within the stencil.
    bool stable = true;
    for (int a = 0; a < 3 && stable; ++a)
      for (double step : {-2e-5, 2e-5}) {
        Eigen::Vector3d y = x;
        y[a] += step;
        const auto other = shape_functions::kernel_influences(sf, y);
        if (other.size() != list.size())
          stable = false;
        for (const auto& f : list)
          if (weight_of(other, f.frame) == 0.0)
            stable = false;
      }
    if (!stable || list.size() < 2)
      continue;
    for (const auto& f : list) {
      auto w = [&](const Eigen::VectorXd& y) { return weight_of(shape_functions::kernel_influences(sf, y), f.frame); };
      auto grad = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
        for (const auto& g : shape_functions::kernel_influences(sf, y))
          if (g.frame == f.frame)
            return g.gradient;
        return Eigen::Vector3d::Zero();
      };
      // h = 1e-6 on O(0.1 m) coordinates: truncation ~h²·w''' and round-off ~1e-16/h both far below 1e-6.
      const Eigen::VectorXd fd_gradient = testing::finite_difference_gradient(w, x);
      const Eigen::MatrixXd fd_hessian = testing::finite_difference_jacobian(grad, x);
      EXPECT_LT(testing::relative_error(f.gradient, fd_gradient), 1e-6) << "x = " << x.transpose();
      EXPECT_LT(testing::relative_error(f.hessian, fd_hessian), 1e-5) << "x = " << x.transpose();
      EXPECT_LT((f.hessian - f.hessian.transpose()).norm(), 1e-9 * (1.0 + f.hessian.norm()));
    }
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

INSTANTIATE_TEST_SUITE_P(Kinds, KernelDerivatives,
                         ::testing::Values(shape_functions::ShapeFunctionKind::SHEPARD,
                                           shape_functions::ShapeFunctionKind::HAT));

TEST(KernelWeights, FrameRegionTakesWeightOneAndFarPointsTakeNearestFrame) {
  const shape_functions::ShapeFunctions hat = kernel_setup(shape_functions::ShapeFunctionKind::HAT);
  const auto at_region = shape_functions::kernel_influences(hat, Eigen::Vector3d(-0.2, 0.05, 0.0));
  ASSERT_EQ(at_region.size(), 1u);
  EXPECT_EQ(at_region[0].frame, 2);
  EXPECT_EQ(at_region[0].weight, 1.0);
  const auto far = shape_functions::kernel_influences(hat, Eigen::Vector3d(5.0, 0.1, 0.0));
  ASSERT_EQ(far.size(), 1u);
  EXPECT_EQ(far[0].frame, 1);
  const shape_functions::ShapeFunctions shepard = kernel_setup(shape_functions::ShapeFunctionKind::SHEPARD);
  const auto at_point = shape_functions::kernel_influences(shepard, Eigen::Vector3d(0.3, 0.1, 0.0));
  ASSERT_EQ(at_point.size(), 1u);
  EXPECT_EQ(at_point[0].frame, 1);
}

TEST(KernelWeights, RegionDistanceDerivatives) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.1, -0.2, 0.0), Eigen::Vector3d(0.1, 0.2, 0.0));
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(0.3, 0.05, 0.1), Eigen::Vector3d(0.3, 0.4, -0.2), Eigen::Vector3d(0.0, 0.0, 0.3)}) {
    const auto r = shape_functions::region_distance(x, box);
    auto d = [&](const Eigen::VectorXd& y) { return shape_functions::region_distance(y, box).d; };
    auto g = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
      return shape_functions::region_distance(y, box).gradient;
    };
    EXPECT_LT(testing::relative_error(r.gradient, testing::finite_difference_gradient(d, x)), 1e-7);
    EXPECT_LT(testing::relative_error(r.hessian, testing::finite_difference_jacobian(g, x)), 1e-6);
  }
}

} // namespace
} // namespace framesim
