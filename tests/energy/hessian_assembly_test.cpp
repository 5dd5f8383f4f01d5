// Hessians assembled straight into one fixed pattern: EnergyTerm / Objective::hessian_pattern(), add_hessian_values()
// and hessian_into() against the allocating hessian(); ElasticEnergy's Tangent::PROJECTED, its cache of the last q
// and the LINEAR law's constant Hessian; TotalEnergy's union pattern (rebuilt after add()) and ReducedObjective's
// free-DOF pattern (rebuilt when the full pattern's version changes); the Objective defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "energy/energy_test_scenes.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/drag_spring_energy.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/linear_energy.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/solve/objective.hpp"
#include "framesim/solve/sparse_patterns.hpp"
#include "support/point_force_energy.hpp"

namespace framesim {
namespace {

using constitutive::LawKind;
using kinematics::FrameType;
using solve::Tangent;

constexpr int AFFINE_DOFS = 12; // kinematics::dof_count(FrameType::AFFINE)

std::vector<std::int32_t> identity_slots(Eigen::Index n) {
  std::vector<std::int32_t> slots(static_cast<std::size_t>(n));
  std::iota(slots.begin(), slots.end(), 0);
  return slots;
}

std::vector<double> values_vector(const Eigen::SparseMatrix<double>& A) {
  const std::span<const double> v = solve::values_of(A);
  return {v.begin(), v.end()};
}

/// Same compressed pattern and every stored value equal (==: exact, ±0 count as equal).
::testing::AssertionResult exactly_equal(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  if (!solve::same_pattern(a, b))
    return ::testing::AssertionFailure() << "patterns differ: " << a.rows() << "x" << a.cols() << " with "
                                         << a.nonZeros() << " entries (compressed " << a.isCompressed() << ") vs "
                                         << b.rows() << "x" << b.cols() << " with " << b.nonZeros()
                                         << " entries (compressed " << b.isCompressed() << ")";
  for (Eigen::Index k = 0; k < a.nonZeros(); ++k)
    if (!(a.valuePtr()[k] == b.valuePtr()[k]))
      return ::testing::AssertionFailure() << "entry " << k << ": " << a.valuePtr()[k] << " vs " << b.valuePtr()[k];
  return ::testing::AssertionSuccess();
}

/// Same pattern and |a_k − b_k| <= tol · max(|a_k|, |b_k|) for every stored entry.
::testing::AssertionResult entrywise_close(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b,
                                           double tol) {
  if (!solve::same_pattern(a, b))
    return ::testing::AssertionFailure() << "patterns differ: " << a.nonZeros() << " vs " << b.nonZeros() << " entries";
  for (Eigen::Index k = 0; k < a.nonZeros(); ++k) {
    const double x = a.valuePtr()[k], y = b.valuePtr()[k];
    if (!(std::abs(x - y) <= tol * std::max(std::abs(x), std::abs(y))))
      return ::testing::AssertionFailure() << "entry " << k << ": " << x << " vs " << y;
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult all_zero(const Eigen::SparseMatrix<double>& A) {
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k)
    if (A.valuePtr()[k] != 0.0)
      return ::testing::AssertionFailure() << "entry " << k << " = " << A.valuePtr()[k];
  return ::testing::AssertionSuccess();
}

Eigen::SparseMatrix<double> compressed(Eigen::SparseMatrix<double> A) {
  A.makeCompressed();
  return A;
}

/// 12 samples on 4 affine frames (3 influences each), the corotational law.
testing::RandomSamples small_scene() {
  return testing::random_samples(41, 12, 4, 3);
}

/// A corotational state with compression: F ≈ diag(0.7, 0.8, 0.85) plus a little shear and noise, so that
/// σ_a + σ_b < 2 at every sample and the twist eigenvalues of ∂P/∂F, 2μ + 2c/(σ_a + σ_b) with c = λ tr(S − I) − 2μ,
/// are negative: the PSD projection changes every sample's tangent.
Eigen::VectorXd compressed_state(const std::vector<Eigen::Vector3d>& frames) {
  Eigen::Matrix3d L;
  L << 0.70, 0.04, -0.02, 0.01, 0.80, 0.03, -0.03, 0.02, 0.85;
  Eigen::VectorXd q = testing::affine_motion(FrameType::AFFINE, frames, L, Eigen::Vector3d(0.1, -0.2, 0.05));
  q += testing::random_state(43, FrameType::AFFINE, frames, 0.01) - kinematics::rest_dofs(FrameType::AFFINE, frames);
  return q;
}

energy::ElasticEnergy make_elastic(const testing::RandomSamples& scene, LawKind law, bool project_psd) {
  return energy::ElasticEnergy(FrameType::AFFINE, scene.frames, scene.samples, {law, project_psd});
}

/// How ElasticEnergy integrates: one point per sample; the moment cubature (several points per sample, gathered
/// per sample); the cubature with reduced shear (dense blocks through the sample centres' F).
enum class Integration { ONE_POINT, CUBATURE, REDUCED_SHEAR };

energy::ElasticEnergyOptions options_for(Integration integration, bool project_psd) {
  energy::ElasticEnergyOptions options{LawKind::COROTATIONAL, project_psd};
  options.moment_integration = integration != Integration::ONE_POINT;
  options.reduced_shear = integration == Integration::REDUCED_SHEAR;
  return options;
}

std::string integration_name(Integration integration) {
  switch (integration) {
  case Integration::ONE_POINT:
    return "OnePoint";
  case Integration::CUBATURE:
    return "Cubature";
  case Integration::REDUCED_SHEAR:
    return "ReducedShear";
  }
  return "?";
}

std::string integration_param_name(const ::testing::TestParamInfo<Integration>& info) {
  return integration_name(info.param);
}

const auto ALL_INTEGRATIONS =
    ::testing::Values(Integration::ONE_POINT, Integration::CUBATURE, Integration::REDUCED_SHEAR);

TEST(HessianAssemblyElastic, PatternIsThatOfTheHessian) {
  const testing::RandomSamples scene = small_scene();
  const energy::ElasticEnergy energy = make_elastic(scene, LawKind::COROTATIONAL, false);
  const Eigen::VectorXd q = compressed_state(scene.frames);
  const Eigen::SparseMatrix<double> pattern = energy.hessian_pattern();
  const Eigen::SparseMatrix<double> H = energy.hessian(q);
  EXPECT_TRUE(pattern.isCompressed());
  EXPECT_TRUE(solve::same_pattern(pattern, H));
  EXPECT_TRUE(all_zero(pattern));
  EXPECT_EQ(pattern.rows(), energy.dof_count());
  // Every pair of the 4 frames shares a sample here, so the pattern is the full 48×48 block matrix.
  EXPECT_GT(H.nonZeros(), 0);
}

TEST(HessianAssemblyElastic, AddHessianValuesWithIdentitySlotsGivesTheHessian) {
  const testing::RandomSamples scene = small_scene();
  const energy::ElasticEnergy energy = make_elastic(scene, LawKind::COROTATIONAL, false);
  const Eigen::VectorXd q = compressed_state(scene.frames);
  const Eigen::SparseMatrix<double> H = energy.hessian(q);
  const std::vector<std::int32_t> slots = identity_slots(H.nonZeros());

  Eigen::SparseMatrix<double> into = energy.hessian_pattern();
  energy.add_hessian_values(q, Tangent::CONFIGURED, 1.0, slots, solve::values_of(into));
  EXPECT_TRUE(exactly_equal(into, H));

  // Weight 2.5: 0 + 2.5·h_k, the same operation as Eigen's 2.5 · H.
  Eigen::SparseMatrix<double> weighted = energy.hessian_pattern();
  energy.add_hessian_values(q, Tangent::CONFIGURED, 2.5, slots, solve::values_of(weighted));
  EXPECT_TRUE(exactly_equal(weighted, compressed(2.5 * H)));

  // Adds (does not overwrite): a second call doubles the values.
  energy.add_hessian_values(q, Tangent::CONFIGURED, 1.0, slots, solve::values_of(into));
  EXPECT_TRUE(exactly_equal(into, compressed(2.0 * H)));
}

TEST(HessianAssemblyElastic, SlotsScatterAndNegativeSlotsAreDropped) {
  const testing::RandomSamples scene = small_scene();
  const energy::ElasticEnergy energy = make_elastic(scene, LawKind::COROTATIONAL, false);
  const Eigen::VectorXd q = compressed_state(scene.frames);
  const std::vector<double> h = values_vector(energy.hessian(q));
  const auto n = static_cast<std::int32_t>(h.size());

  // Even entries go to the reversed position, odd ones are dropped; the target starts at 7 everywhere.
  std::vector<std::int32_t> slots(h.size());
  for (std::int32_t k = 0; k < n; ++k)
    slots[static_cast<std::size_t>(k)] = k % 2 == 0 ? n - 1 - k : -1;
  std::vector<double> values(h.size(), 7.0);
  energy.add_hessian_values(q, Tangent::CONFIGURED, -0.5, slots, values);
  int untouched = 0;
  std::vector<double> expected(h.size(), 7.0);
  for (std::int32_t k = 0; k < n; k += 2)
    expected[static_cast<std::size_t>(n - 1 - k)] = 7.0 + -0.5 * h[static_cast<std::size_t>(k)];
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(values[i], expected[i]) << "value " << i;
    untouched += values[i] == 7.0;
  }
  EXPECT_GE(untouched, n / 2);

  // All slots −1: nothing is written.
  const std::vector<std::int32_t> none(h.size(), -1);
  std::vector<double> sentinel(h.size(), 7.0);
  energy.add_hessian_values(q, Tangent::CONFIGURED, 1.0, none, sentinel);
  EXPECT_TRUE(std::all_of(sentinel.begin(), sentinel.end(), [](double v) { return v == 7.0; }));
}

TEST(HessianAssemblyElastic, WrongSlotCountIsAnInternalError) {
  const testing::RandomSamples scene = small_scene();
  const energy::ElasticEnergy energy = make_elastic(scene, LawKind::COROTATIONAL, false);
  const Eigen::VectorXd q = compressed_state(scene.frames);
  const Eigen::Index nnz = energy.hessian_pattern().nonZeros();
  std::vector<std::int32_t> slots = identity_slots(nnz - 1);
  std::vector<double> values(static_cast<std::size_t>(nnz), 0.0);
  EXPECT_THROW(energy.add_hessian_values(q, Tangent::CONFIGURED, 1.0, slots, values), InternalError);
}

class HessianAssemblyProjected : public ::testing::TestWithParam<Integration> {};

TEST_P(HessianAssemblyProjected, ProjectedTangentEqualsTheProjectPsdEnergyAndDiffersFromTheExactHessian) {
  const testing::RandomSamples scene = small_scene();
  const energy::ElasticEnergy exact(FrameType::AFFINE, scene.frames, scene.samples, options_for(GetParam(), false));
  const energy::ElasticEnergy projecting(FrameType::AFFINE, scene.frames, scene.samples, options_for(GetParam(), true));
  const Eigen::VectorXd q = compressed_state(scene.frames);
  const Eigen::SparseMatrix<double> H_exact = exact.hessian(q);
  const Eigen::SparseMatrix<double> H_projected = projecting.hessian(q);
  const std::vector<std::int32_t> slots = identity_slots(H_exact.nonZeros());

  Eigen::SparseMatrix<double> asked = exact.hessian_pattern();
  exact.add_hessian_values(q, Tangent::PROJECTED, 1.0, slots, solve::values_of(asked));
  // The same per-point projection and the same summation order: equal bit for bit.
  EXPECT_TRUE(exactly_equal(asked, H_projected));

  // The projection changes something in this compressed state ...
  const Eigen::MatrixXd De(H_exact), Dp(H_projected);
  EXPECT_GT((De - Dp).cwiseAbs().maxCoeff(), 1e-3 * De.cwiseAbs().maxCoeff());
  // ... the exact Hessian is indefinite, the projected one PSD (up to assembly round-off, eps · λ_max with margin).
  const Eigen::VectorXd eig_exact = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(De).eigenvalues();
  const Eigen::VectorXd eig_projected = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Dp).eigenvalues();
  EXPECT_LT(eig_exact.minCoeff(), -1e-3 * eig_exact.cwiseAbs().maxCoeff());
  EXPECT_GE(eig_projected.minCoeff(), -1e-12 * eig_projected.cwiseAbs().maxCoeff());

  // CONFIGURED still means exact for this energy after a PROJECTED request (no leftover of the projection) ...
  Eigen::SparseMatrix<double> configured = exact.hessian_pattern();
  exact.add_hessian_values(q, Tangent::CONFIGURED, 1.0, slots, solve::values_of(configured));
  EXPECT_TRUE(exactly_equal(configured, H_exact));
  EXPECT_TRUE(exactly_equal(exact.hessian(q), H_exact));
  // ... and an energy built with project_psd projects for both tangents.
  Eigen::SparseMatrix<double> both = projecting.hessian_pattern();
  projecting.add_hessian_values(q, Tangent::CONFIGURED, 1.0, slots, solve::values_of(both));
  EXPECT_TRUE(exactly_equal(both, H_projected));
}

INSTANTIATE_TEST_SUITE_P(HessianAssembly, HessianAssemblyProjected, ALL_INTEGRATIONS, integration_param_name);

/// The four evaluations of the cache test, in order: value(q1), gradient(q2), hessian(q1), value(q2).
struct Evaluations {
  double value1 = 0.0;
  Eigen::VectorXd gradient2;
  Eigen::SparseMatrix<double> hessian1;
  double value2 = 0.0;
};

class HessianAssemblyCache : public ::testing::TestWithParam<Integration> {};

TEST_P(HessianAssemblyCache, InterleavedStatesGiveTheBitsOfFreshEnergies) {
  const testing::RandomSamples scene = small_scene();
  const energy::ElasticEnergyOptions options = options_for(GetParam(), false); // reduced shear: the centre-F cache
  const auto fresh = [&] { return energy::ElasticEnergy(FrameType::AFFINE, scene.frames, scene.samples, options); };
  const Eigen::VectorXd q1 = compressed_state(scene.frames);
  const Eigen::VectorXd q2 = testing::random_state(44, FrameType::AFFINE, scene.frames, 0.05);

  const energy::ElasticEnergy energy = fresh();
  Evaluations interleaved;
  interleaved.value1 = energy.value(q1);
  interleaved.gradient2 = energy.gradient(q2);
  interleaved.hessian1 = energy.hessian(q1);
  interleaved.value2 = energy.value(q2);

  Evaluations alone;
  alone.value1 = fresh().value(q1);
  alone.gradient2 = fresh().gradient(q2);
  alone.hessian1 = fresh().hessian(q1);
  alone.value2 = fresh().value(q2);

  EXPECT_EQ(interleaved.value1, alone.value1);
  EXPECT_TRUE(interleaved.gradient2 == alone.gradient2);
  EXPECT_TRUE(exactly_equal(interleaved.hessian1, alone.hessian1));
  EXPECT_EQ(interleaved.value2, alone.value2);
  // The two states really differ (a cache that ignored q would fail the comparisons above).
  EXPECT_NE(alone.value1, alone.value2);

  // The same q again, in the order Newton asks (value, gradient, Hessian), after other states: still the same bits.
  EXPECT_EQ(energy.value(q1), alone.value1);
  EXPECT_TRUE(energy.gradient(q1) == fresh().gradient(q1));
  EXPECT_TRUE(exactly_equal(energy.hessian(q1), alone.hessian1));
  // A q equal in value but another object hits the cache without changing the result.
  const Eigen::VectorXd q2_copy = q2;
  EXPECT_TRUE(energy.gradient(q2_copy) == alone.gradient2);
}

INSTANTIATE_TEST_SUITE_P(HessianAssembly, HessianAssemblyCache, ALL_INTEGRATIONS, integration_param_name);

TEST(HessianAssemblyLinearLaw, HessianIsConstantAndEqualsAFreshEnergys) {
  // 12 samples (one assembly chunk) and 600 (two chunks, summed): the kept constant Hessian must be the sum.
  for (const int count : {12, 600}) {
    SCOPED_TRACE(::testing::Message() << count << " samples");
    const testing::RandomSamples scene = testing::random_samples(45, count, 5, 3);
    const energy::ElasticEnergy energy = make_elastic(scene, LawKind::LINEAR, false);
    const Eigen::VectorXd q1 = testing::random_state(46, FrameType::AFFINE, scene.frames, 0.05);
    const Eigen::VectorXd q2 = compressed_state(scene.frames);
    const Eigen::SparseMatrix<double> H1 = energy.hessian(q1);
    const Eigen::SparseMatrix<double> H2 = energy.hessian(q2);
    EXPECT_TRUE(exactly_equal(H1, H2));
    EXPECT_TRUE(exactly_equal(H2, make_elastic(scene, LawKind::LINEAR, false).hessian(q2)));
    EXPECT_TRUE(exactly_equal(H1, make_elastic(scene, LawKind::LINEAR, false).hessian(q1)));
    // Not a trivially zero matrix.
    EXPECT_GT(Eigen::MatrixXd(H1).cwiseAbs().maxCoeff(), 0.0);
    // The linear law's C is constant and PSD: PROJECTED gives the same values.
    Eigen::SparseMatrix<double> projected = energy.hessian_pattern();
    energy.add_hessian_values(q1, Tangent::PROJECTED, 1.0, identity_slots(projected.nonZeros()),
                              solve::values_of(projected));
    EXPECT_TRUE(exactly_equal(projected, H1));
    // The gradient still follows q (only the Hessian is kept): linear in q, so g(q1) − g(q2) = H (q1 − q2).
    const Eigen::VectorXd dg = energy.gradient(q1) - energy.gradient(q2);
    EXPECT_LT((dg - H1 * (q1 - q2)).norm(), 1e-10 * dg.norm());
  }
}

/// Elastic energy, a drag spring and a point load on 6 affine frames whose samples (2 influences each) leave some
/// frame pairs uncoupled, so that springs on such pairs enlarge the union pattern.
struct SumProblem {
  testing::RandomSamples scene;
  std::shared_ptr<energy::ElasticEnergy> elastic;
  std::vector<std::pair<std::int32_t, std::int32_t>> uncoupled; ///< frame pairs outside the elastic pattern
  std::shared_ptr<energy::LinearEnergy> load;
  Eigen::VectorXd q;

  [[nodiscard]] std::shared_ptr<energy::DragSpringEnergy> spring(std::size_t pair, double stiffness) const {
    kinematics::PointInfluences point;
    point.rest_position = Eigen::Vector3d(0.3 + 0.1 * static_cast<double>(pair), 0.6, 0.45);
    for (const std::int32_t f : {uncoupled[pair].first, uncoupled[pair].second}) {
      shape_functions::Influence inf;
      inf.frame = f;
      inf.weight = 0.5;
      point.influences.push_back(inf);
    }
    auto s = std::make_shared<energy::DragSpringEnergy>(FrameType::AFFINE, scene.frames, point, stiffness);
    s->set_target(point.rest_position + Eigen::Vector3d(0.02, -0.04, 0.01));
    return s;
  }
};

SumProblem sum_problem() {
  SumProblem p;
  // 12 samples, each coupling one pair of the 15: at least 3 pairs stay uncoupled.
  p.scene = testing::random_samples(47, 12, 6, 2);
  p.elastic = std::make_shared<energy::ElasticEnergy>(FrameType::AFFINE, p.scene.frames, p.scene.samples,
                                                      energy::ElasticEnergyOptions{LawKind::COROTATIONAL, false});
  const Eigen::SparseMatrix<double> P = p.elastic->hessian_pattern();
  for (std::int32_t a = 0; a < 6; ++a)
    for (std::int32_t b = a + 1; b < 6; ++b) {
      bool coupled = false;
      for (Eigen::SparseMatrix<double>::InnerIterator it(P, b * AFFINE_DOFS); it; ++it)
        coupled = coupled || it.row() / AFFINE_DOFS == a;
      if (!coupled)
        p.uncoupled.emplace_back(a, b);
    }
  const kinematics::PointInfluences loaded{p.scene.samples[1].position, p.scene.samples[1].influences};
  p.load = std::make_shared<energy::LinearEnergy>(
      testing::point_force_energy(FrameType::AFFINE, p.scene.frames, loaded, Eigen::Vector3d(3.0, 0.0, -1.0)));
  p.q = compressed_state(p.scene.frames);
  return p;
}

TEST(HessianAssemblyTotal, HessianIntoIsTheWeightedSumOfTermHessiansInTheUnionPattern) {
  const SumProblem p = sum_problem();
  ASSERT_GE(p.uncoupled.size(), 2u);
  const auto spring = p.spring(0, 500.0);
  energy::TotalEnergy total(p.elastic->dof_count());
  total.add(p.elastic, 1.0);
  total.add(spring, 2.0);
  total.add(p.load, 0.5);

  const Eigen::SparseMatrix<double> expected =
      compressed(p.elastic->hessian(p.q) + 2.0 * spring->hessian(p.q) + 0.5 * p.load->hessian(p.q));
  Eigen::SparseMatrix<double> H;
  total.hessian_into(p.q, Tangent::CONFIGURED, H);
  EXPECT_TRUE(entrywise_close(H, expected, 1e-13));
  // The union is strictly larger than the elastic pattern (the spring couples an uncoupled pair).
  EXPECT_GT(H.nonZeros(), p.elastic->hessian_pattern().nonZeros());
  EXPECT_TRUE(solve::same_pattern(total.hessian_pattern(), H));
  EXPECT_TRUE(all_zero(total.hessian_pattern()));
  EXPECT_TRUE(exactly_equal(total.hessian(p.q), H));

  // gradient_into: the weighted sum of the gradients (written over whatever g held).
  Eigen::VectorXd g = Eigen::VectorXd::Constant(3, 1e30);
  total.gradient_into(p.q, g);
  const Eigen::VectorXd g_expected =
      p.elastic->gradient(p.q) + 2.0 * spring->gradient(p.q) + 0.5 * p.load->gradient(p.q);
  ASSERT_EQ(g.size(), g_expected.size());
  EXPECT_LT((g - g_expected).norm(), 1e-13 * g_expected.norm());

  // hessian_into into an H holding the pattern writes only the values: stale values are overwritten and the
  // storage is kept.
  std::fill(H.valuePtr(), H.valuePtr() + H.nonZeros(), std::nan(""));
  const double* storage = H.valuePtr();
  total.hessian_into(p.q, Tangent::CONFIGURED, H);
  EXPECT_EQ(H.valuePtr(), storage);
  EXPECT_TRUE(entrywise_close(H, expected, 1e-13));
  // An H of another pattern takes the union's.
  Eigen::SparseMatrix<double> other(total.size(), total.size());
  other.setIdentity();
  total.hessian_into(p.q, Tangent::CONFIGURED, other);
  EXPECT_TRUE(entrywise_close(other, expected, 1e-13));

  // PROJECTED reaches the elastic term: the sum with the projected elastic Hessian.
  const energy::ElasticEnergy projecting(FrameType::AFFINE, p.scene.frames, p.scene.samples,
                                         {LawKind::COROTATIONAL, true});
  const Eigen::SparseMatrix<double> expected_projected =
      compressed(projecting.hessian(p.q) + 2.0 * spring->hessian(p.q) + 0.5 * p.load->hessian(p.q));
  total.hessian_into(p.q, Tangent::PROJECTED, H);
  EXPECT_TRUE(entrywise_close(H, expected_projected, 1e-13));
}

TEST(HessianAssemblyTotal, AddHessianValuesComposesTheCallersSlots) {
  const SumProblem p = sum_problem();
  const auto spring = p.spring(0, 500.0);
  energy::TotalEnergy total(p.elastic->dof_count());
  total.add(p.elastic, 1.5);
  total.add(spring, 2.0);
  const Eigen::SparseMatrix<double> H = total.hessian(p.q);
  const std::vector<double> h = values_vector(H);
  const auto n = static_cast<std::int32_t>(h.size());
  const std::vector<std::int32_t> identity = identity_slots(n);
  std::vector<std::int32_t> reversed(identity.rbegin(), identity.rend());
  for (std::int32_t k = 0; k < n; k += 3)
    reversed[static_cast<std::size_t>(k)] = -1;

  // Identity slots, weight 3: 4.5 H_e + 6 H_s against 3 (1.5 H_e + 2 H_s), the same sum up to the round-off of
  // one addition (eps relative to the largest entry, with margin).
  const double scale =
      std::abs(*std::max_element(h.begin(), h.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }));
  std::vector<double> values(h.size(), 0.0);
  total.add_hessian_values(p.q, Tangent::CONFIGURED, 3.0, identity, values);
  for (std::size_t k = 0; k < h.size(); ++k)
    EXPECT_NEAR(values[k], 3.0 * h[k], 1e-14 * scale) << k;
  // Then other slots (the composed maps must be rebuilt, not those of the identity).
  std::vector<double> scattered(h.size(), 0.0);
  total.add_hessian_values(p.q, Tangent::CONFIGURED, 1.0, reversed, scattered);
  for (std::int32_t k = 0; k < n; ++k) {
    const double expected = k % 3 == 0 ? 0.0 : h[static_cast<std::size_t>(k)];
    // Weight 1: the products and sums of hessian() itself, so the same bits.
    EXPECT_EQ(scattered[static_cast<std::size_t>(n - 1 - k)], expected) << k;
  }
}

TEST(HessianAssemblyTotal, WeightZeroTermKeepsItsPatternEntries) {
  const SumProblem p = sum_problem();
  const auto spring = p.spring(0, 500.0);
  energy::TotalEnergy total(p.elastic->dof_count());
  total.add(p.elastic, 1.0);
  const std::size_t index = total.add(spring, 2.0);
  total.add(p.load, 1.0);
  Eigen::SparseMatrix<double> with_spring;
  total.hessian_into(p.q, Tangent::CONFIGURED, with_spring);
  const std::uint64_t version = total.hessian_pattern_version();

  total.set_weight(index, 0.0);
  EXPECT_EQ(total.hessian_pattern_version(), version) << "a weight is not a pattern change";
  Eigen::SparseMatrix<double> H;
  total.hessian_into(p.q, Tangent::CONFIGURED, H);
  EXPECT_TRUE(solve::same_pattern(H, with_spring));
  // The values are the elastic Hessian's, with explicit zeros where only the spring has entries.
  const Eigen::SparseMatrix<double> elastic = p.elastic->hessian(p.q);
  EXPECT_GT(H.nonZeros(), elastic.nonZeros());
  const Eigen::MatrixXd D(H);
  EXPECT_EQ((D - Eigen::MatrixXd(elastic)).cwiseAbs().maxCoeff(), 0.0);
  // A spring of stiffness 0 keeps its pattern as well (k J_xᵀ J_x with explicit zeros).
  EXPECT_TRUE(solve::same_pattern(p.spring(0, 0.0)->hessian_pattern(), spring->hessian_pattern()));
  // The gradient skips the term too; value() does not.
  EXPECT_LT((total.gradient(p.q) - p.elastic->gradient(p.q) - p.load->gradient(p.q)).norm(),
            1e-13 * p.elastic->gradient(p.q).norm());
  EXPECT_NEAR(total.value(p.q), p.elastic->value(p.q) + p.load->value(p.q),
              1e-13 * std::abs(p.elastic->value(p.q)) + 1e-13);
}

TEST(HessianAssemblyTotal, AddBumpsTheVersionAndTheNextHessianHasTheLargerPattern) {
  const SumProblem p = sum_problem();
  ASSERT_GE(p.uncoupled.size(), 2u);
  const auto first = p.spring(0, 500.0);
  const auto second = p.spring(1, 800.0);
  energy::TotalEnergy total(p.elastic->dof_count());
  const std::uint64_t empty_version = total.hessian_pattern_version();
  total.add(p.elastic);
  total.add(first, 2.0);
  const std::uint64_t version = total.hessian_pattern_version();
  EXPECT_NE(version, empty_version);
  Eigen::SparseMatrix<double> H;
  total.hessian_into(p.q, Tangent::CONFIGURED, H);
  const Eigen::Index before = H.nonZeros();

  total.add(second, 3.0);
  EXPECT_NE(total.hessian_pattern_version(), version);
  total.hessian_into(p.q, Tangent::CONFIGURED, H); // H holds the old pattern: it must take the new one
  EXPECT_GT(H.nonZeros(), before);
  const Eigen::SparseMatrix<double> expected =
      compressed(p.elastic->hessian(p.q) + 2.0 * first->hessian(p.q) + 3.0 * second->hessian(p.q));
  EXPECT_TRUE(entrywise_close(H, expected, 1e-13));
  EXPECT_TRUE(solve::same_pattern(total.hessian_pattern(), expected));
}

/// The free rows and columns of full (explicit zeros kept), as a compressed matrix over the free DOFs.
Eigen::SparseMatrix<double> free_block(const Eigen::SparseMatrix<double>& full,
                                       const std::vector<std::uint8_t>& fixed) {
  std::vector<Eigen::Index> reduced(fixed.size(), -1);
  Eigen::Index kept = 0;
  for (std::size_t i = 0; i < fixed.size(); ++i)
    if (!fixed[i])
      reduced[i] = kept++;
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index c = 0; c < full.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(full, c); it; ++it) {
      const Eigen::Index r = reduced[static_cast<std::size_t>(it.row())];
      const Eigen::Index k = reduced[static_cast<std::size_t>(it.col())];
      if (r >= 0 && k >= 0)
        t.emplace_back(r, k, it.value());
    }
  Eigen::SparseMatrix<double> R(kept, kept);
  R.setFromTriplets(t.begin(), t.end());
  R.makeCompressed();
  return R;
}

TEST(HessianAssemblyReduced, HessianIntoIsTheFreeBlockOfTheFullHessian) {
  const SumProblem p = sum_problem();
  ASSERT_GE(p.uncoupled.size(), 2u);
  const auto first = p.spring(0, 500.0);
  const auto second = p.spring(1, 800.0);
  energy::TotalEnergy total(p.elastic->dof_count());
  total.add(p.elastic);
  total.add(first, 2.0);
  total.add(p.load);
  // Fix two frames outside the second spring's pair, so that adding it enlarges the free-DOF pattern.
  std::vector<std::int32_t> fixed_frames;
  for (std::int32_t f = 0; f < 6 && fixed_frames.size() < 2; ++f)
    if (f != p.uncoupled[1].first && f != p.uncoupled[1].second)
      fixed_frames.push_back(f);
  const std::vector<std::uint8_t> mask = energy::fixed_frame_mask(FrameType::AFFINE, 6, fixed_frames);
  const energy::ReducedObjective reduced(total, mask, p.q);
  ASSERT_EQ(reduced.size(), 4 * AFFINE_DOFS);
  const Eigen::VectorXd q = reduced.to_reduced(p.q);

  Eigen::SparseMatrix<double> H;
  reduced.hessian_into(q, Tangent::CONFIGURED, H);
  EXPECT_TRUE(exactly_equal(H, free_block(total.hessian(p.q), mask)));
  EXPECT_TRUE(solve::same_pattern(reduced.hessian_pattern(), H));
  EXPECT_TRUE(exactly_equal(reduced.hessian(q), H));
  Eigen::SparseMatrix<double> full_projected;
  total.hessian_into(p.q, Tangent::PROJECTED, full_projected);
  Eigen::SparseMatrix<double> H_projected;
  reduced.hessian_into(q, Tangent::PROJECTED, H_projected);
  EXPECT_TRUE(exactly_equal(H_projected, free_block(full_projected, mask)));
  EXPECT_FALSE(exactly_equal(H_projected, H)) << "the projection changes nothing: the test would not see it";

  // add_hessian_values with weight 2 and identity slots, then with other slots (composed maps rebuilt).
  const std::vector<std::int32_t> identity = identity_slots(H.nonZeros());
  std::vector<double> values(identity.size(), 0.0);
  reduced.add_hessian_values(q, Tangent::CONFIGURED, 2.0, identity, values);
  for (Eigen::Index k = 0; k < H.nonZeros(); ++k)
    EXPECT_EQ(values[static_cast<std::size_t>(k)], 2.0 * H.valuePtr()[k]) << k;
  const std::vector<std::int32_t> reversed(identity.rbegin(), identity.rend());
  std::vector<double> scattered(identity.size(), 0.0);
  reduced.add_hessian_values(q, Tangent::CONFIGURED, 1.0, reversed, scattered);
  for (Eigen::Index k = 0; k < H.nonZeros(); ++k)
    EXPECT_EQ(scattered[static_cast<std::size_t>(H.nonZeros() - 1 - k)], H.valuePtr()[k]) << k;

  // gradient_into: the free entries of the full gradient.
  Eigen::VectorXd g;
  reduced.gradient_into(q, g);
  EXPECT_TRUE(g == reduced.to_reduced(total.gradient(p.q)));

  // A term added to the full objective: the reduced pattern follows.
  const std::uint64_t version = reduced.hessian_pattern_version();
  const Eigen::Index before = H.nonZeros();
  total.add(second, 3.0);
  EXPECT_NE(reduced.hessian_pattern_version(), version);
  reduced.hessian_into(q, Tangent::CONFIGURED, H);
  EXPECT_GT(H.nonZeros(), before);
  EXPECT_TRUE(exactly_equal(H, free_block(total.hessian(p.q), mask)));
  EXPECT_TRUE(solve::same_pattern(reduced.hessian_pattern(), H));
  std::vector<double> grown(static_cast<std::size_t>(H.nonZeros()), 0.0);
  reduced.add_hessian_values(q, Tangent::CONFIGURED, 1.0, identity_slots(H.nonZeros()), grown);
  for (Eigen::Index k = 0; k < H.nonZeros(); ++k)
    EXPECT_EQ(grown[static_cast<std::size_t>(k)], H.valuePtr()[k]) << k;
}

/// E(q) = ¼ Σ_i q_i⁴ + ¼ Σ_i (q_{i+1} − q_i)⁴: implements only value, gradient and hessian (tridiagonal, inserted
/// entry by entry, so hessian(0) holds explicit zeros), so every in-place form is the Objective default.
class PlainChain final : public solve::Objective {
public:
  [[nodiscard]] Eigen::Index size() const override { return 5; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override {
    double e = 0.25 * q.array().pow(4).sum();
    for (Eigen::Index i = 0; i + 1 < q.size(); ++i)
      e += 0.25 * std::pow(q[i + 1] - q[i], 4);
    return e;
  }
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
    Eigen::VectorXd g = q.array().cube();
    for (Eigen::Index i = 0; i + 1 < q.size(); ++i) {
      const double d3 = std::pow(q[i + 1] - q[i], 3);
      g[i] -= d3;
      g[i + 1] += d3;
    }
    return g;
  }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override {
    const Eigen::Index n = size();
    const auto link = [&](Eigen::Index i) { return 3.0 * std::pow(q[i + 1] - q[i], 2); }; // link i: q_i, q_{i+1}
    Eigen::SparseMatrix<double> H(n, n);
    H.reserve(Eigen::VectorXi::Constant(n, 3));
    for (Eigen::Index c = 0; c < n; ++c) {
      if (c > 0)
        H.insert(c - 1, c) = -link(c - 1);
      H.insert(c, c) = 3.0 * q[c] * q[c] + (c > 0 ? link(c - 1) : 0.0) + (c + 1 < n ? link(c) : 0.0);
      if (c + 1 < n)
        H.insert(c + 1, c) = -link(c);
    }
    return H; // not compressed: the defaults must compress
  }
};

TEST(HessianAssemblyObjectiveDefaults, AgreeWithHessian) {
  const PlainChain chain;
  const Eigen::VectorXd q = (Eigen::VectorXd(5) << 0.3, -1.2, 0.7, 2.0, -0.4).finished();
  const Eigen::SparseMatrix<double> H = compressed(chain.hessian(q));

  const Eigen::SparseMatrix<double> pattern = chain.hessian_pattern();
  EXPECT_TRUE(pattern.isCompressed());
  EXPECT_TRUE(solve::same_pattern(pattern, H));
  EXPECT_TRUE(all_zero(pattern));
  EXPECT_EQ(pattern.nonZeros(), 13); // tridiagonal 5×5, the zero diagonal of hessian(0) kept
  EXPECT_EQ(chain.hessian_pattern_version(), 0u);

  for (const Tangent tangent : {Tangent::CONFIGURED, Tangent::PROJECTED}) {
    std::vector<double> values(static_cast<std::size_t>(H.nonZeros()), 1.0);
    chain.add_hessian_values(q, tangent, 2.0, identity_slots(H.nonZeros()), values);
    for (Eigen::Index k = 0; k < H.nonZeros(); ++k)
      EXPECT_EQ(values[static_cast<std::size_t>(k)], 1.0 + 2.0 * H.valuePtr()[k]) << k;
    Eigen::SparseMatrix<double> into(2, 2);
    into.setIdentity();
    chain.hessian_into(q, tangent, into);
    EXPECT_TRUE(exactly_equal(into, H));
  }
  std::vector<std::int32_t> dropped = identity_slots(H.nonZeros());
  dropped[4] = -1;
  std::vector<double> values(static_cast<std::size_t>(H.nonZeros()), 0.0);
  chain.add_hessian_values(q, Tangent::CONFIGURED, 1.0, dropped, values);
  EXPECT_EQ(values[4], 0.0);
  EXPECT_EQ(values[5], H.valuePtr()[5]);
  // A slot list for another pattern is refused.
  EXPECT_THROW(chain.add_hessian_values(q, Tangent::CONFIGURED, 1.0, identity_slots(12), values), InternalError);

  Eigen::VectorXd g;
  chain.gradient_into(q, g);
  EXPECT_TRUE(g == chain.gradient(q));
}

} // namespace
} // namespace framesim
