// ElasticEnergy: derivatives against finite differences, rigid invariance, the affine patch test, Hessian
// symmetry / PSD after projection / fixed pattern, and an independent assembly through the sparse J_F.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <tbb/task_arena.h>

#include "energy/energy_test_scenes.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "support/finite_difference.hpp"
#include "support/law_domain.hpp"

namespace framesim {
namespace {

using constitutive::LawKind;
using kinematics::FrameType;

std::string law_name(LawKind kind) {
  return std::string(constitutive::to_string(kind));
}

class EnergyElasticDerivatives : public ::testing::TestWithParam<std::tuple<LawKind, FrameType>> {};

TEST_P(EnergyElasticDerivatives, GradientAndHessianMatchFiniteDifferences) {
  const auto [law, type] = GetParam();
  for (std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " law " + law_name(law));
    const testing::RandomSamples scene = testing::random_samples(seed);
    const energy::ElasticEnergy energy(type, scene.frames, scene.samples, {law, false});
    // DOF noise 0.03 keeps every F within ~10% of a rotation-free state: det F > 0 (Mooney–Rivlin) and far from
    // the SVD's degenerate singular values (corotational), where ψ is smooth.
    const Eigen::VectorXd q = testing::random_state(seed, type, scene.frames, 0.03);
    // Central differences with h = 1e-6 on O(1) DOFs: truncation h²|E'''| ~ 1e-12·E·V, round-off ~ eps·E/h ~
    // 1e-10 relative to |∇E| (E·V ~ 10..100 J): 1e-6 leaves four orders of margin.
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

INSTANTIATE_TEST_SUITE_P(EnergyElastic, EnergyElasticDerivatives,
                         ::testing::Combine(::testing::ValuesIn(constitutive::all_law_kinds().begin(),
                                                                constitutive::all_law_kinds().end()),
                                            ::testing::Values(FrameType::AFFINE, FrameType::QUADRATIC)));

class EnergyElasticRigid : public ::testing::TestWithParam<std::tuple<LawKind, FrameType>> {};

TEST_P(EnergyElasticRigid, RigidMotionGivesZeroEnergyAndForce) {
  const auto [law, type] = GetParam();
  for (std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const testing::RandomSamples scene = testing::random_samples(seed);
    const energy::ElasticEnergy energy(type, scene.frames, scene.samples, {law, false});
    const Eigen::VectorXd q =
        testing::affine_motion(type, scene.frames, testing::random_rotation(seed), Eigen::Vector3d(0.3, -1.0, 2.0));
    // Scale: E·V·|F|² ~ 100 J at unit strain; round-off of F = R to ~1e-15 gives ψ ~ 1e-28 E, P ~ 1e-15 E.
    EXPECT_NEAR(energy.value(q), 0.0, 1e-9);
    EXPECT_LT(energy.gradient(q).norm(), 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(EnergyElastic, EnergyElasticRigid,
                         ::testing::Combine(::testing::Values(LawKind::COROTATIONAL, LawKind::ST_VENANT_KIRCHHOFF,
                                                              LawKind::STABLE_NEO_HOOKEAN, LawKind::MOONEY_RIVLIN),
                                            ::testing::Values(FrameType::AFFINE, FrameType::QUADRATIC)));

TEST(EnergyElastic, AffinePatchTestGivesExactEnergy) {
  for (LawKind law : constitutive::all_law_kinds())
    for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC}) {
      const testing::RandomSamples scene = testing::random_samples(5);
      const energy::ElasticEnergy energy(type, scene.frames, scene.samples, {law, false});
      Eigen::Matrix3d L;
      L << 1.1, 0.05, -0.02, 0.03, 0.95, 0.04, -0.01, 0.02, 1.05;
      const Eigen::VectorXd q = testing::affine_motion(type, scene.frames, L, Eigen::Vector3d(0.1, 0.2, 0.3));
      double expected = 0.0;
      Eigen::Matrix3d expected_stress_sum = Eigen::Matrix3d::Zero();
      for (const quadrature::Sample& s : scene.samples) {
        const auto c = constitutive::ConstitutiveLaw::from_youngs_modulus(law, s.youngs_modulus, s.poisson_ratio);
        expected += s.volume * c.energy_density(L);
        expected_stress_sum += s.volume * c.first_piola(L);
      }
      // F = L at every sample up to round-off (Σw = 1, Σ∇w = 0 to ~1e-16): relative 1e-12.
      EXPECT_NEAR(energy.value(q), expected, 1e-12 * std::abs(expected)) << law_name(law);
      // Each sample's F is L, so every sample's force is V J_Fᵀ vec(P(L)) — checked through the map.
      std::vector<Eigen::Matrix3d> P;
      for (const quadrature::Sample& s : scene.samples)
        P.push_back(
            s.volume *
            constitutive::ConstitutiveLaw::from_youngs_modulus(law, s.youngs_modulus, s.poisson_ratio).first_piola(L));
      EXPECT_LT(testing::relative_error(energy.gradient(q), energy.map().deformation_gradients_transpose_times(P)),
                1e-12);
    }
}

TEST(EnergyElastic, HessianEqualsSparseJacobianAssembly) {
  // 700 samples in many colours, several samples per colour: the coloured parallel scatter is exercised.
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC}) {
    const testing::RandomSamples scene = testing::random_samples(11, 700, 6, 4);
    const energy::ElasticEnergy energy(type, scene.frames, scene.samples, {LawKind::STABLE_NEO_HOOKEAN, true});
    const Eigen::VectorXd q = testing::random_state(11, type, scene.frames, 0.1);
    const Eigen::SparseMatrix<double> JF = energy.map().deformation_gradient_matrix();
    const std::vector<Eigen::Matrix3d> F = energy.map().deformation_gradients(q);
    std::vector<Eigen::Triplet<double>> triplets;
    for (std::size_t s = 0; s < F.size(); ++s) {
      const quadrature::Sample& sample = scene.samples[s];
      const auto law = constitutive::ConstitutiveLaw::from_youngs_modulus(LawKind::STABLE_NEO_HOOKEAN,
                                                                          sample.youngs_modulus, sample.poisson_ratio);
      const Matrix9d C = sample.volume * law.first_piola_derivative(F[s], true);
      const auto o = 9 * static_cast<int>(s);
      for (int r = 0; r < 9; ++r)
        for (int c = 0; c < 9; ++c)
          triplets.emplace_back(o + r, o + c, C(r, c));
    }
    Eigen::SparseMatrix<double> C(JF.rows(), JF.rows());
    C.setFromTriplets(triplets.begin(), triplets.end());
    const Eigen::SparseMatrix<double> JFc = JF;
    const Eigen::MatrixXd expected = Eigen::MatrixXd(Eigen::SparseMatrix<double>(JFc.transpose() * C * JFc));
    // Same sums in another order: relative round-off ~ 1e-16 · #samples.
    EXPECT_LT(testing::relative_error(Eigen::MatrixXd(energy.hessian(q)), expected), 1e-12);
  }
}

TEST(EnergyElastic, ProjectedHessianIsSymmetricPsdWithFixedPattern) {
  for (LawKind law : constitutive::all_law_kinds()) {
    SCOPED_TRACE(law_name(law));
    const testing::RandomSamples scene = testing::random_samples(3, 40, 6, 4);
    const energy::ElasticEnergy energy(FrameType::AFFINE, scene.frames, scene.samples, {law, true});
    // A large deformation (noise 0.3 on every DOF, some samples inverted): the unprojected tangents of the
    // nonlinear laws are indefinite there. Mooney–Rivlin is undefined for det F <= 0: a milder 0.05.
    const double noise = testing::defined_when_inverted(law) ? 0.3 : 0.05;
    const Eigen::VectorXd q = testing::random_state(3, FrameType::AFFINE, scene.frames, noise);
    const Eigen::SparseMatrix<double> H = energy.hessian(q);
    const Eigen::MatrixXd Hd(H);
    EXPECT_LT(testing::relative_error(Hd, Hd.transpose()), 1e-13);
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Hd).eigenvalues();
    // Round-off of the assembly: eps times the largest eigenvalue, with a 1e3 margin.
    EXPECT_GE(eig.minCoeff(), -1e-12 * eig.cwiseAbs().maxCoeff());
    const Eigen::SparseMatrix<double> H_rest = energy.hessian(kinematics::rest_dofs(FrameType::AFFINE, scene.frames));
    EXPECT_EQ(H.nonZeros(), H_rest.nonZeros());
    // At rest the energy and force vanish for every law.
    EXPECT_NEAR(energy.value(kinematics::rest_dofs(FrameType::AFFINE, scene.frames)), 0.0, 1e-9);
  }
}

TEST(EnergyElastic, SampleEnergiesSumToValue) {
  const testing::RandomSamples scene = testing::random_samples(8, 500, 8, 4);
  const energy::ElasticEnergy energy(FrameType::AFFINE, scene.frames, scene.samples);
  const Eigen::VectorXd q = testing::random_state(8, FrameType::AFFINE, scene.frames, 0.05);
  double sum = 0.0;
  for (double e : energy.sample_energies(q))
    sum += e;
  EXPECT_NEAR(energy.value(q), sum, 1e-12 * std::abs(sum));
}

TEST(EnergyElastic, ResultsAreBitwiseTheSameOnOneAndTwoThreads) {
  // 3,000 samples (colours with hundreds of samples each, so the parallel path runs), with and without the
  // cubature and reduced shear, affine and quadratic frames.
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    for (const bool cubature : {false, true}) {
      SCOPED_TRACE(::testing::Message() << "quadratic " << (type == FrameType::QUADRATIC) << " cubature " << cubature);
      const testing::RandomSamples scene = testing::random_samples(7, 3000, 12, 4);
      energy::ElasticEnergyOptions options{LawKind::COROTATIONAL, true};
      options.moment_integration = cubature;
      options.reduced_shear = cubature;
      const energy::ElasticEnergy energy(type, scene.frames, scene.samples, options);
      const Eigen::VectorXd q = testing::random_state(7, type, scene.frames, 0.1);
      const auto run = [&](int threads) {
        tbb::task_arena arena(threads);
        return arena.execute(
            [&] { return std::make_tuple(energy.value(q), energy.gradient(q), Eigen::MatrixXd(energy.hessian(q))); });
      };
      const auto [e1, g1, H1] = run(1);
      const auto [e2, g2, H2] = run(2);
      EXPECT_EQ(e1, e2);
      EXPECT_TRUE(g1 == g2);
      EXPECT_TRUE(H1 == H2);
      EXPECT_LT((H1 - H1.transpose()).cwiseAbs().maxCoeff(), 1e-14 * H1.cwiseAbs().maxCoeff());
    }
}

} // namespace
} // namespace framesim
