// The elastic energy under dual-quaternion skinning: zero energy and force under a rigid motion of every frame, the
// gradient against finite differences at twisted states, the Gauss–Newton Hessian (exact at rest, symmetric, PSD
// when projected, the same through add_hessian_values), and per-sample energies.
#include "framesim/energy/dqs_elastic_energy.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "kinematics/rigid_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;
using kinematics::RigidTransform;

/// A bar [0, 1] × [−0.1, 0.1]² of 10 × 2 × 2 samples: rigid frames 0 and 1 at its ends, a deformable frame 2 at its
/// middle, Bernstein weights (dqs_map_test.cpp).
struct Bar {
  std::vector<Eigen::Vector3d> centres{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.5, 0.0, 0.0}};
  std::vector<std::uint8_t> rigid{1, 1, 0};
  std::vector<quadrature::Sample> samples;
};

Bar make_bar() {
  Bar bar;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        const double s = (i + 0.5) / 10.0;
        quadrature::Sample sample;
        sample.position = {s, -0.05 + 0.1 * j, -0.05 + 0.1 * k};
        sample.volume = 0.1 * 0.1 * 0.1;
        sample.youngs_modulus = i < 5 ? 1e5 : 3e5;
        sample.poisson_ratio = 0.3;
        sample.influences = {testing::axial_influence(0, (1 - s) * (1 - s), -2 * (1 - s)),
                             testing::axial_influence(1, s * s, 2 * s),
                             testing::axial_influence(2, 2 * s * (1 - s), 2 - 4 * s)};
        bar.samples.push_back(sample);
      }
  return bar;
}

void set_frame(FrameType type, int frame, const Eigen::Vector3d& t, const Eigen::Matrix3d& A, Eigen::VectorXd& q) {
  const int N = kinematics::dof_count(type);
  const int M = kinematics::monomial_count(type);
  for (int r = 0; r < 3; ++r) {
    q[frame * N + r] = t[r];
    for (int j = 0; j < 3; ++j)
      q[frame * N + 3 + M * r + j] = A(r, j);
  }
}

/// Frame 1 twisted by `angle` about the bar's axis and moved, frame 0 turned a little, the deformable frame
/// stretched: a strained state on the rigid manifold.
Eigen::VectorXd twisted(FrameType type, const Bar& bar, double angle) {
  Eigen::VectorXd q = kinematics::rest_dofs(type, bar.centres);
  set_frame(type, 0, {0.01, 0.0, 0.02}, testing::axis_angle({0.0, 1.0, 0.2}, 0.1).toRotationMatrix(), q);
  set_frame(type, 1, {1.05, 0.03, -0.02}, testing::axis_angle({1.0, 0.1, 0.0}, angle).toRotationMatrix(), q);
  Eigen::Matrix3d A = testing::axis_angle({1.0, 0.0, 0.0}, 0.5 * angle).toRotationMatrix();
  A(0, 0) += 0.03;
  set_frame(type, 2, {0.52, 0.01, 0.0}, A, q);
  return q;
}

energy::ElasticEnergyOptions options(constitutive::LawKind law) {
  energy::ElasticEnergyOptions o;
  o.law = law;
  return o;
}

class DqsElasticEnergyTypes : public ::testing::TestWithParam<FrameType> {};

TEST_P(DqsElasticEnergyTypes, ARigidMotionOfEveryFrameCostsNothing) {
  const FrameType type = GetParam();
  const Bar bar = make_bar();
  const energy::DqsElasticEnergy energy(type, bar.centres, bar.rigid, bar.samples,
                                        options(constitutive::LawKind::STABLE_NEO_HOOKEAN));
  const Eigen::Matrix3d R = testing::axis_angle({0.3, -1.0, 0.5}, 2.8).toRotationMatrix();
  const Eigen::Vector3d T(0.2, 0.5, -0.4);
  Eigen::VectorXd q = kinematics::rest_dofs(type, bar.centres);
  for (int i = 0; i < 3; ++i)
    set_frame(type, i, R * bar.centres[static_cast<std::size_t>(i)] + T, R, q);
  EXPECT_NEAR(energy.value(q), 0.0, 1e-12);
  EXPECT_LT(energy.gradient(q).norm(), 1e-9);
}

TEST_P(DqsElasticEnergyTypes, TheGradientMatchesFiniteDifferencesAtTwistedStates) {
  const FrameType type = GetParam();
  const Bar bar = make_bar();
  for (const auto law : {constitutive::LawKind::COROTATIONAL, constitutive::LawKind::STABLE_NEO_HOOKEAN}) {
    const energy::DqsElasticEnergy energy(type, bar.centres, bar.rigid, bar.samples, options(law));
    for (const double angle : {0.7, 2.0, std::numbers::pi - 0.01}) {
      SCOPED_TRACE(::testing::Message() << "law " << static_cast<int>(law) << ", twist " << angle);
      const Eigen::VectorXd q = twisted(type, bar, angle);
      const Eigen::VectorXd g = energy.gradient(q);
      const Eigen::VectorXd fd =
          testing::finite_difference_gradient([&](const Eigen::VectorXd& x) { return energy.value(x); }, q);
      EXPECT_GT(g.norm(), 1.0);
      EXPECT_LT(testing::relative_error(g, fd), 1e-6);
    }
  }
}

TEST_P(DqsElasticEnergyTypes, TheGaussNewtonHessianIsExactAtRestAndPsdWhenProjected) {
  const FrameType type = GetParam();
  const Bar bar = make_bar();
  const energy::DqsElasticEnergy energy(type, bar.centres, bar.rigid, bar.samples,
                                        options(constitutive::LawKind::STABLE_NEO_HOOKEAN));
  // At rest P = 0, so the dropped term P : ∂²F vanishes and the Hessian is exact.
  const Eigen::VectorXd rest = kinematics::rest_dofs(type, bar.centres);
  const Eigen::MatrixXd H = Eigen::MatrixXd(energy.hessian(rest));
  const Eigen::MatrixXd fd =
      testing::finite_difference_jacobian([&](const Eigen::VectorXd& x) { return energy.gradient(x); }, rest);
  EXPECT_LT(testing::relative_error(H, fd), 1e-6);

  const Eigen::VectorXd q = twisted(type, bar, 2.5);
  const Eigen::SparseMatrix<double> exact = energy.hessian(q);
  EXPECT_LT((Eigen::MatrixXd(exact) - Eigen::MatrixXd(exact).transpose()).norm(), 1e-9 * exact.norm());
  // add_hessian_values fills the pattern with the same values.
  const Eigen::SparseMatrix<double> pattern = energy.hessian_pattern();
  std::vector<std::int32_t> slots(static_cast<std::size_t>(pattern.nonZeros()));
  for (std::size_t k = 0; k < slots.size(); ++k)
    slots[k] = static_cast<std::int32_t>(k);
  std::vector<double> values(slots.size(), 0.0);
  energy.add_hessian_values(q, solve::Tangent::CONFIGURED, 1.0, slots, values);
  Eigen::SparseMatrix<double> filled = pattern;
  std::copy(values.begin(), values.end(), filled.valuePtr());
  EXPECT_LT((Eigen::MatrixXd(filled) - Eigen::MatrixXd(exact)).norm(), 1e-12 * exact.norm());

  std::fill(values.begin(), values.end(), 0.0);
  energy.add_hessian_values(q, solve::Tangent::PROJECTED, 1.0, slots, values);
  std::copy(values.begin(), values.end(), filled.valuePtr());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(Eigen::MatrixXd(filled), Eigen::EigenvaluesOnly);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), -1e-9 * eigen.eigenvalues().maxCoeff());
}

INSTANTIATE_TEST_SUITE_P(FrameTypes, DqsElasticEnergyTypes, ::testing::Values(FrameType::AFFINE, FrameType::QUADRATIC),
                         [](const auto& param_info) {
                           return std::string(kinematics::frame_type_name(param_info.param));
                         });

TEST(DqsElasticEnergy, SampleEnergiesSumToTheValue) {
  const Bar bar = make_bar();
  energy::ElasticEnergyOptions o = options(constitutive::LawKind::COROTATIONAL);
  o.moment_integration = true;
  const energy::DqsElasticEnergy energy(FrameType::AFFINE, bar.centres, bar.rigid, bar.samples, o);
  const Eigen::VectorXd q = twisted(FrameType::AFFINE, bar, 1.5);
  const std::vector<double> e = energy.sample_energies(q);
  ASSERT_EQ(e.size(), bar.samples.size());
  double sum = 0.0;
  for (const double v : e) {
    EXPECT_GE(v, 0.0);
    sum += v;
  }
  EXPECT_NEAR(sum, energy.value(q), 1e-12 * sum);
  EXPECT_GT(sum, 0.0);
}

TEST(DqsElasticEnergy, ReducedShearIsRefused) {
  const Bar bar = make_bar();
  energy::ElasticEnergyOptions o = options(constitutive::LawKind::COROTATIONAL);
  o.moment_integration = true;
  o.reduced_shear = true;
  EXPECT_THROW(energy::DqsElasticEnergy(FrameType::AFFINE, bar.centres, bar.rigid, bar.samples, o), InputError);
}

} // namespace
} // namespace framesim
