// One rotation per sample (energy/sample_parts.hpp with CorotatedPartsEnergy): the per-point corotational law when
// every sample has one point, the linear energy's Hessian at rest, rigid invariance at any angle, derivatives against
// finite differences, the block pattern of the samples' frames, and the scene key that selects it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "energy/energy_test_scenes.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/corotated_parts_energy.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/sample_parts.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using constitutive::LawKind;
using kinematics::FrameType;

/// Samples whose cubature has 6 distinct points.
testing::RandomSamples cubature_samples(std::uint64_t seed) {
  return testing::samples_with_second_moments(seed, 10, 5, 3);
}

energy::ElasticEnergyOptions options(LawKind law, bool cubature) {
  energy::ElasticEnergyOptions o;
  o.law = law;
  o.moment_integration = cubature;
  return o;
}

struct Warped {
  energy::ElasticEnergy points;       ///< the law at every integration point
  energy::CorotatedPartsEnergy parts; ///< one rotation per sample
  Eigen::VectorXd rest;
};

Warped warped(FrameType type, const testing::RandomSamples& scene, bool cubature) {
  energy::ElasticEnergy points(type, scene.frames, scene.samples, options(LawKind::COROTATIONAL, cubature));
  const Eigen::VectorXd rest = kinematics::rest_dofs(type, scene.frames);
  energy::CorotatedPartsEnergy parts(type, rest, energy::sample_parts(points, scene.frames, scene.samples), false);
  return {std::move(points), std::move(parts), rest};
}

constexpr std::uint64_t SEEDS[] = {1, 2, 3};

TEST(SampleParts, OnePointSamplesGiveThePerPointCorotationalLaw) {
  // With one point per sample, R_s is that point's own polar rotation: ψ_lin(sym(R_sᵀ F) − I) is the corotational
  // density itself, at any deformation.
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    for (std::uint64_t seed : SEEDS) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed);
      const testing::RandomSamples scene = testing::random_samples(seed, 10, 5, 3);
      const Warped w = warped(type, scene, false);
      Eigen::VectorXd q = testing::affine_motion(type, scene.frames, testing::random_rotation(seed), {0.2, 0.0, -0.1});
      q += testing::random_state(seed, type, scene.frames, 0.05) - w.rest;
      const double expected = w.points.value(q);
      ASSERT_GT(expected, 0.0);
      EXPECT_NEAR(w.parts.value(q), expected, 1e-11 * expected);
      EXPECT_LT(testing::relative_error(w.parts.gradient(q), w.points.gradient(q)), 1e-10);
    }
}

TEST(SampleParts, HessianAtRestIsTheLinearEnergys) {
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    for (std::uint64_t seed : SEEDS) {
      const testing::RandomSamples scene = cubature_samples(seed);
      const Warped w = warped(type, scene, true);
      const energy::ElasticEnergy linear(type, scene.frames, scene.samples, options(LawKind::LINEAR, true));
      const Eigen::MatrixXd expected = Eigen::MatrixXd(linear.hessian(w.rest));
      EXPECT_LT(testing::relative_error(Eigen::MatrixXd(w.parts.hessian(w.rest)), expected), 1e-12);
      EXPECT_EQ(w.parts.value(w.rest), 0.0);
      EXPECT_EQ(w.parts.gradient(w.rest).norm(), 0.0);
    }
}

TEST(SampleParts, RigidMotionsOfAnySizeCostNothing) {
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    for (std::uint64_t seed : SEEDS) {
      const testing::RandomSamples scene = cubature_samples(seed);
      const Warped w = warped(type, scene, true);
      // A reference energy: a 1% stretch.
      const double scale = w.parts.value(testing::affine_motion(
          type, scene.frames, Eigen::Matrix3d(Eigen::Vector3d(1.01, 1, 1).asDiagonal()), Eigen::Vector3d::Zero()));
      ASSERT_GT(scale, 0.0);
      for (const double angle : {0.5, 2.0, 3.1}) {
        const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
        const Eigen::VectorXd q = testing::affine_motion(type, scene.frames, R, Eigen::Vector3d(3.0, -2.0, 1.0));
        EXPECT_LT(std::abs(w.parts.value(q)), 1e-10 * scale) << "angle " << angle;
        EXPECT_LT(w.parts.gradient(q).norm(), 1e-8 * std::sqrt(scale)) << "angle " << angle;
      }
    }
}

TEST(SampleParts, GradientAndHessianMatchFiniteDifferences) {
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    for (std::uint64_t seed : SEEDS) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed);
      const testing::RandomSamples scene = cubature_samples(seed);
      const Warped w = warped(type, scene, true);
      Eigen::VectorXd q =
          testing::affine_motion(type, scene.frames, testing::random_rotation(seed), Eigen::Vector3d::Zero());
      q += testing::random_state(seed, type, scene.frames, 0.03) - w.rest;
      const Eigen::VectorXd g = w.parts.gradient(q);
      EXPECT_LT(testing::relative_error(g, testing::finite_difference_gradient(
                                               [&](const Eigen::VectorXd& x) { return w.parts.value(x); }, q)),
                1e-6);
      const Eigen::MatrixXd H = Eigen::MatrixXd(w.parts.hessian(q));
      EXPECT_LT(testing::relative_error(H, testing::finite_difference_jacobian(
                                               [&](const Eigen::VectorXd& x) { return w.parts.gradient(x); }, q)),
                1e-6);
      EXPECT_LT(testing::relative_error(H, H.transpose()), 1e-13);
      // Matrix-free products, of the exact and of the projected (Gauss–Newton) Hessian.
      for (const solve::Tangent tangent : {solve::Tangent::CONFIGURED, solve::Tangent::PROJECTED}) {
        const Eigen::SparseMatrix<double> A = [&] {
          Eigen::SparseMatrix<double> P = w.parts.hessian_pattern();
          std::vector<std::int32_t> slots(static_cast<std::size_t>(P.nonZeros()));
          for (std::size_t k = 0; k < slots.size(); ++k)
            slots[k] = static_cast<std::int32_t>(k);
          w.parts.add_hessian_values(q, tangent, 1.0, slots,
                                     std::span<double>(P.valuePtr(), static_cast<std::size_t>(P.nonZeros())));
          return P;
        }();
        const Eigen::VectorXd v = testing::random_state(seed + 40, type, scene.frames, 1.0) - w.rest;
        Eigen::VectorXd out = Eigen::VectorXd::Zero(q.size());
        w.parts.add_hessian_times(q, tangent, 1.0, v, out);
        EXPECT_LT(testing::relative_error(out, A * v), 1e-12);
      }
    }
}

TEST(SampleParts, PatternIsThePairsOfFramesThatShareASample) {
  const FrameType type = FrameType::AFFINE;
  const testing::RandomSamples scene = testing::random_samples(4, 3, 6, 2); // 3 samples, 2 of 6 frames each
  const Warped w = warped(type, scene, false);
  const Eigen::SparseMatrix<double> pattern = w.parts.hessian_pattern();
  const Eigen::SparseMatrix<double> expected = w.points.hessian_pattern();
  // The same frame pairs as the per-point assembly's (pairs sharing a sample, and every diagonal block).
  ASSERT_EQ(pattern.nonZeros(), expected.nonZeros());
  ASSERT_LT(pattern.nonZeros(), pattern.rows() * pattern.cols());
  for (Eigen::Index c = 0; c <= pattern.outerSize(); ++c)
    ASSERT_EQ(pattern.outerIndexPtr()[c], expected.outerIndexPtr()[c]);
  for (Eigen::Index k = 0; k < pattern.nonZeros(); ++k)
    ASSERT_EQ(pattern.innerIndexPtr()[k], expected.innerIndexPtr()[k]);
  // Assembling through slots gives hessian(): the values land where the pattern says.
  Eigen::VectorXd q = testing::random_state(5, type, scene.frames, 0.05);
  const Eigen::SparseMatrix<double> H = w.parts.hessian(q);
  std::vector<std::int32_t> slots(static_cast<std::size_t>(pattern.nonZeros()));
  for (std::size_t k = 0; k < slots.size(); ++k)
    slots[k] = static_cast<std::int32_t>(k);
  std::vector<double> values(slots.size(), 0.0);
  w.parts.add_hessian_values(q, solve::Tangent::CONFIGURED, 2.0, slots, values);
  ASSERT_EQ(H.nonZeros(), pattern.nonZeros());
  for (std::size_t k = 0; k < slots.size(); ++k)
    EXPECT_NEAR(values[k], 2.0 * H.valuePtr()[k], 1e-14 * H.norm());
}

nlohmann::json elaston_beam() {
  return nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.05, "bounds": {"min": [0, 0, 0], "max": [0.6, 0.1, 0.1]}},
    "materials": [{"name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.6, 0.1, 0.1], "material": "gel"}],
    "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.05, 0.1, 0.1]}}],
    "frames": {"count": 3},
    "samples": {"mode": "elaston", "target": 12},
    "elasticity": {"law": "corotational", "relaxation": false},
    "loads": [{"type": "force", "region": {"min": [0.55, 0, 0], "max": [0.6, 0.1, 0.1]}, "force": [0, 0, -40]}],
    "analysis": {"type": "static", "steps": 2}
  })");
}

/// The tip's displacement of the elaston beam bent by a large end load, with the rotation at every point or per
/// sample, and the stats of that run.
Eigen::Vector3d tip_displacement(const std::string& rotation) {
  nlohmann::json doc = elaston_beam();
  doc["elasticity"]["rotation"] = rotation;
  const scenefile::Scene scene = scenefile::parse_scene(doc.dump(), "beam.json");
  const model::Precomputation pre = pipeline::precompute(scene);
  simulation::Simulation sim(scene, pre);
  for (int step = 0; step < 2; ++step)
    EXPECT_TRUE(sim.step().ok()) << rotation << " step " << step;
  const std::vector<Eigen::Vector3d> tip = {Eigen::Vector3d(0.575, 0.05, 0.05)};
  return sim.displacements_at(sim.q(), tip, [](std::size_t) { return std::string("tip"); })[0];
}

TEST(SamplePartsScene, OneRotationPerSampleBendsTheBeamAsThePerPointLaw) {
  // The two differ only by the rotation's variation across each elaston: second order in the curvature times the
  // elaston's size. The beam turns by about 0.3 rad at its tip.
  const Eigen::Vector3d point = tip_displacement("point");
  const Eigen::Vector3d sample = tip_displacement("sample");
  ASSERT_GT(std::abs(point.z()), 0.1);
  EXPECT_GT((sample - point).norm(), 1e-6 * point.norm()) << "the scene's rotation key took no effect";
  EXPECT_LT((sample - point).norm(), 0.02 * point.norm())
      << "point " << point.transpose() << ", sample " << sample.transpose();
}

TEST(SamplePartsScene, RotationKeyIsReadAndChecked) {
  for (const auto& [text, expected] : std::vector<std::pair<std::string, scenefile::ElasticitySpec::Rotation>>{
           {"sample", scenefile::ElasticitySpec::Rotation::SAMPLE},
           {"point", scenefile::ElasticitySpec::Rotation::POINT}}) {
    nlohmann::json doc = elaston_beam();
    doc["elasticity"]["rotation"] = text;
    EXPECT_EQ(scenefile::parse_scene(doc.dump(), "beam.json").simulation.elasticity.rotation, expected);
  }
  nlohmann::json bad = elaston_beam();
  bad["elasticity"]["rotation"] = "centre";
  try {
    (void)scenefile::parse_scene(bad.dump(), "beam.json");
    FAIL() << "accepted rotation \"centre\"";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/elasticity/rotation"), std::string::npos) << e.what();
  }
  nlohmann::json linear = elaston_beam();
  linear["elasticity"]["law"] = "linear";
  linear["elasticity"]["rotation"] = "sample";
  try {
    (void)scenefile::parse_scene(linear.dump(), "beam.json");
    FAIL() << "accepted rotation \"sample\" with the linear law";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corotational"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(scenefile::parse_scene(elaston_beam().dump(), "beam.json").simulation.elasticity.rotation_per_sample());
}

} // namespace
} // namespace framesim
