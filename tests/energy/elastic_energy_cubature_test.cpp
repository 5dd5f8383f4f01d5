// ElasticEnergy with moment_integration (the cubature of quadrature::moment_cubature) and reduced_shear:
// derivatives against finite differences, rigid invariance, the affine patch test, per-sample energies, the
// unchanged Hessian pattern, and the 1D piecewise-E bar against the continuum.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <tuple>

#include "energy/energy_test_scenes.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/solve/newton.hpp"
#include "shape_functions/shape_test_scenes.hpp"
#include "support/finite_difference.hpp"
#include "support/point_force_energy.hpp"

namespace framesim {
namespace {

using constitutive::LawKind;
using kinematics::FrameType;

/// random_samples() with random second moments (extent ~0.05–0.1 m, arbitrary orientation) and a small random
/// offset of the centroid, so that every sample expands into 6 distinct points away from p_s.
testing::RandomSamples samples_with_moments(std::uint64_t seed, int count = 12, int frame_count = 4,
                                            int influences = 3) {
  testing::RandomSamples scene = testing::random_samples(seed, count, frame_count, influences);
  std::mt19937_64 rng(seed * 101 + 7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (quadrature::Sample& s : scene.samples) {
    Eigen::Matrix3d A = Eigen::Matrix3d::NullaryExpr([&] { return 0.05 * n(rng); });
    A.diagonal().array() += 0.05;
    const Eigen::Vector3d c(0.01 * n(rng), 0.01 * n(rng), 0.01 * n(rng));
    s.moments.first = s.volume * c;
    s.moments.second = s.volume * (A * A.transpose() + c * c.transpose());
    s.youngs_modulus_moments = s.moments;
    s.youngs_modulus_moments *= s.youngs_modulus;
  }
  return scene;
}

energy::ElasticEnergyOptions options(LawKind law, bool reduced_shear, bool project = false) {
  energy::ElasticEnergyOptions o;
  o.law = law;
  o.project_psd = project;
  o.moment_integration = true;
  o.reduced_shear = reduced_shear;
  return o;
}

class EnergyCubatureDerivatives : public ::testing::TestWithParam<std::tuple<LawKind, bool>> {};

TEST_P(EnergyCubatureDerivatives, GradientAndHessianMatchFiniteDifferences) {
  const auto [law, reduced_shear] = GetParam();
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    for (std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " law " << constitutive::to_string(law));
      const testing::RandomSamples scene = samples_with_moments(seed);
      const energy::ElasticEnergy energy(type, scene.frames, scene.samples, options(law, reduced_shear));
      ASSERT_EQ(energy.map().point_count(), 6 * scene.samples.size());
      // As in elastic_energy_test.cpp: noise 0.03 keeps F near rest-like states where ψ is smooth; h = 1e-6
      // central differences leave ~4 orders of margin at 1e-6.
      const Eigen::VectorXd q = testing::random_state(seed, type, scene.frames, 0.03);
      const Eigen::VectorXd g = energy.gradient(q);
      const Eigen::VectorXd g_fd =
          testing::finite_difference_gradient([&](const Eigen::VectorXd& x) { return energy.value(x); }, q);
      EXPECT_LT(testing::relative_error(g, g_fd), 1e-6);
      const Eigen::MatrixXd H = Eigen::MatrixXd(energy.hessian(q));
      const Eigen::MatrixXd H_fd =
          testing::finite_difference_jacobian([&](const Eigen::VectorXd& x) { return energy.gradient(x); }, q);
      EXPECT_LT(testing::relative_error(H, H_fd), 1e-6);
      EXPECT_LT(testing::relative_error(H, H.transpose()), 1e-13);
    }
}

INSTANTIATE_TEST_SUITE_P(EnergyCubature, EnergyCubatureDerivatives,
                         ::testing::Combine(::testing::ValuesIn(constitutive::all_law_kinds().begin(),
                                                                constitutive::all_law_kinds().end()),
                                            ::testing::Bool()));

TEST(EnergyCubature, RigidMotionGivesZeroEnergyAndForce) {
  for (bool reduced_shear : {false, true})
    for (LawKind law : {LawKind::COROTATIONAL, LawKind::ST_VENANT_KIRCHHOFF, LawKind::STABLE_NEO_HOOKEAN})
      for (std::uint64_t seed : testing::kinematics_seeds()) {
        SCOPED_TRACE(::testing::Message() << "seed " << seed << " reduced shear " << reduced_shear);
        const testing::RandomSamples scene = samples_with_moments(seed);
        const energy::ElasticEnergy energy(FrameType::AFFINE, scene.frames, scene.samples, options(law, reduced_shear));
        const Eigen::VectorXd q = testing::affine_motion(FrameType::AFFINE, scene.frames,
                                                         testing::random_rotation(seed), Eigen::Vector3d(0.3, -1, 2));
        // Same scales as elastic_energy_test.cpp: round-off of F = R gives ψ ~ 1e-28 E, P ~ 1e-15 E.
        EXPECT_NEAR(energy.value(q), 0.0, 1e-9);
        EXPECT_LT(energy.gradient(q).norm(), 1e-8);
      }
}

TEST(EnergyCubature, AffinePatchTestGivesExactEnergy) {
  for (bool reduced_shear : {false, true})
    for (LawKind law : constitutive::all_law_kinds()) {
      const testing::RandomSamples scene = samples_with_moments(5);
      const energy::ElasticEnergy energy(FrameType::AFFINE, scene.frames, scene.samples, options(law, reduced_shear));
      Eigen::Matrix3d L;
      L << 1.1, 0.05, -0.02, 0.03, 0.95, 0.04, -0.01, 0.02, 1.05;
      const Eigen::VectorXd q =
          testing::affine_motion(FrameType::AFFINE, scene.frames, L, Eigen::Vector3d(0.1, 0.2, 0.3));
      const std::vector<double> per_sample = energy.sample_energies(q);
      ASSERT_EQ(per_sample.size(), scene.samples.size());
      double expected = 0.0;
      for (std::size_t s = 0; s < scene.samples.size(); ++s) {
        const quadrature::Sample& sample = scene.samples[s];
        const double e = sample.volume * constitutive::ConstitutiveLaw::from_youngs_modulus(law, sample.youngs_modulus,
                                                                                            sample.poisson_ratio)
                                             .energy_density(L);
        // F = L at every cubature point (the shifted weights keep Σw = 1, Σ∇w = 0): relative 1e-12.
        EXPECT_NEAR(per_sample[s], e, 1e-12 * std::abs(e)) << "sample " << s;
        expected += e;
      }
      EXPECT_NEAR(energy.value(q), expected, 1e-12 * std::abs(expected));
    }
}

TEST(EnergyCubature, SampleEnergiesSumTheirPointsAndThePatternIsUnchanged) {
  const testing::RandomSamples scene = samples_with_moments(8, 400, 8, 4);
  const energy::ElasticEnergy one_point(FrameType::AFFINE, scene.frames, scene.samples);
  for (bool reduced_shear : {false, true}) {
    const energy::ElasticEnergy energy(FrameType::AFFINE, scene.frames, scene.samples,
                                       options(LawKind::COROTATIONAL, reduced_shear));
    const Eigen::VectorXd q = testing::random_state(8, FrameType::AFFINE, scene.frames, 0.05);
    EXPECT_EQ(energy.sample_count(), scene.samples.size());
    double sum = 0.0;
    for (double e : energy.sample_energies(q))
      sum += e;
    EXPECT_NEAR(energy.value(q), sum, 1e-12 * std::abs(sum));
    double volume = 0.0;
    for (std::size_t j = 0; j < energy.map().point_count(); ++j)
      volume += energy.point_volume(j);
    double sample_volume = 0.0;
    for (const quadrature::Sample& s : scene.samples)
      sample_volume += s.volume;
    EXPECT_NEAR(volume, sample_volume, 1e-13 * sample_volume);
    const Eigen::SparseMatrix<double> H = energy.hessian(q);
    const Eigen::SparseMatrix<double> H1 = one_point.hessian(q);
    ASSERT_EQ(H.nonZeros(), H1.nonZeros());
    for (int k = 0; k < H.outerSize(); ++k)
      EXPECT_EQ(H.outerIndexPtr()[k + 1], H1.outerIndexPtr()[k + 1]);
  }
}

TEST(EnergyCubature, SamplesWithoutSecondMomentsReduceToTheOnePointRule) {
  // random_samples() carries zero moments: every sample is one centre point of weight V, so the energy is the
  // one-point energy up to round-off (the centre map's F enters the shear part as F + S(F_c − F), F_c − F ≈ 0).
  const testing::RandomSamples scene = testing::random_samples(3, 50, 6, 4);
  const energy::ElasticEnergy one_point(FrameType::AFFINE, scene.frames, scene.samples);
  const energy::ElasticEnergy cubature(FrameType::AFFINE, scene.frames, scene.samples,
                                       options(LawKind::COROTATIONAL, true));
  const Eigen::VectorXd q = testing::random_state(3, FrameType::AFFINE, scene.frames, 0.05);
  EXPECT_EQ(cubature.map().point_count(), scene.samples.size());
  EXPECT_NEAR(cubature.value(q), one_point.value(q), 1e-14 * std::abs(one_point.value(q)));
  EXPECT_LT(testing::relative_error(cubature.gradient(q), one_point.gradient(q)), 1e-15);
}

// The 1D bar with piecewise E of bar_statics_test.cpp (40 voxels, three materials, two frames sourced on the end
// columns, which the shape functions make rigid, linear law, frame 0 clamped, axial tip force) with the cubature
// on voxel and region samples: the tip displacement matches the continuum f/A ∫dx/E between the two columns' inner
// faces, and no transverse motion appears.
TEST(EnergyCubature, PiecewiseStiffBarMatchesTheContinuum) {
  constexpr int NX = 40;
  constexpr double H = 0.01, FORCE = 0.01;
  const auto E_of = [](int i) { return i < 13 ? 1e5 : (i < 27 ? 1e7 : 1e6); };
  const auto label_of = [](int i) { return i < 13 ? 0 : (i < 27 ? 1 : 2); };
  material::MaterialImage m = testing::bar(NX, 1, 1, H, E_of, label_of);
  for (double& nu : m.poisson_ratio)
    nu = 0.0;
  std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, NX - 1)};
  for (placement::Frame& f : frames)
    f.source = placement::FrameSource::Kind::REGION;
  shape_functions::ShapeFunctionOptions sfo;
  sfo.hessians = true;
  sfo.rigid_regions = true;
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, sfo);
  double compliance = 0.0; // ∫ dx/E between the inner faces of the two end columns
  for (int j = 1; j + 1 < NX; ++j)
    compliance += H / E_of(j);
  const double continuum = FORCE / (H * H) * compliance;
  for (auto mode : {quadrature::SampleMode::VOXEL, quadrature::SampleMode::REGION}) {
    SCOPED_TRACE(to_string(mode));
    quadrature::SampleOptions so;
    so.mode = mode;
    const quadrature::Samples samples = quadrature::build_samples(m, sf, so);
    const auto type = FrameType::AFFINE;
    auto elastic = std::make_shared<energy::ElasticEnergy>(type, sf.frame_positions, samples.samples,
                                                           options(LawKind::LINEAR, false));
    const std::int64_t last = m.grid.index(Eigen::Vector3i(NX - 1, 0, 0));
    auto load = std::make_shared<energy::LinearEnergy>(testing::point_force_energy(
        type, sf.frame_positions, {m.grid.centre(last), sf.at(last)}, Eigen::Vector3d(FORCE, 0.0, 0.0)));
    energy::TotalEnergy total(elastic->dof_count());
    total.add(elastic);
    total.add(load);
    const Eigen::VectorXd rest = kinematics::rest_dofs(type, sf.frame_positions);
    const std::vector<std::int32_t> clamped = {0};
    const energy::ReducedObjective reduced(total, energy::fixed_frame_mask(type, 2, clamped), rest);
    Eigen::VectorXd q = reduced.to_reduced(rest);
    solve::NewtonOptions newton;
    newton.gradient_tolerance = 1e-12;
    ASSERT_TRUE(solve::newton(reduced, q, newton).converged());
    const kinematics::LinearMap map(type, sf.frame_positions,
                                    std::vector<kinematics::PointInfluences>{{m.grid.centre(last), sf.at(last)}},
                                    kinematics::MapOrder::POINT);
    const Eigen::Vector3d u = map.points(reduced.to_full(q))[0] - m.grid.centre(last);
    // The voxel one-point model is within ~0.1% of this continuum (bar_statics_test.cpp); the cubature only adds
    // the in-voxel variation of the (nearly constant) axial strain: 0.5% leaves a margin of 5.
    EXPECT_NEAR(u.x() / continuum, 1.0, 5e-3) << "tip u " << u.x() << " m, continuum " << continuum << " m";
    EXPECT_LT(u.tail<2>().norm(), 1e-12 * u.x());
  }
}

} // namespace
} // namespace framesim
