// Truncated influences (quadrature/influence_truncation.hpp): the reach of an influence, which ones a threshold
// or a cap drops, the partition of unity and its derivatives kept on real elastons with smoothed gradients, the
// order by weight, rigid samples and inactive options left alone, and bad options refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/influence_truncation.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim::quadrature {
namespace {

using shape_functions::Influence;

Influence influence(int frame, double w, const Eigen::Vector3d& g, double h = 0.0) {
  Influence f;
  f.frame = frame;
  f.weight = w;
  f.gradient = g;
  f.hessian = h * Eigen::Matrix3d::Identity();
  return f;
}

/// One voxel of edge 0.02 m (r = 0.01 m) with four influences: two big weights, a small one and a face frame
/// (w = 0) with a gradient; Σw = 1 and Σ∇w = 0.
Sample four_influences() {
  Sample s;
  s.volume = 8e-6;
  s.moments.second = (s.volume / 12.0) * 4e-4 * Eigen::Matrix3d::Identity(); // tr / V = 3 · 0.02² / 12 = 1e-4
  s.influences = {influence(4, 0.6, {-10, 0, 0}, 2.0), influence(1, 0.38, {6, 1, 0}, -1.0),
                  influence(7, 0.02, {1, -3, 0}, -1.0), influence(2, 0.0, {3, 2, 0})};
  return s;
}

Samples one(const Sample& s) {
  Samples out;
  out.samples = {s};
  return out;
}

TEST(InfluenceReach, IsTheWeightPlusTheGradientAndHessianOverTheRadiusOfGyration) {
  const Sample s = four_influences();
  // r = √(tr(second) / V) = √(3 · 0.02² / 12) = 0.01 m; ‖2 I‖_F = 2√3.
  EXPECT_NEAR(influence_reach(s, s.influences[0]), 0.6 + 0.01 * 10.0 + 0.5 * 1e-4 * 2.0 * std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(influence_reach(s, s.influences[3]), 0.01 * std::sqrt(13.0), 1e-15);
}

TEST(InfluenceTruncation, ThresholdDropsTheSmallReachesAndSpreadsThemByWeight) {
  // Reaches: 0.7, ~0.44, ~0.052, ~0.036: a threshold of 0.05 drops the face frame only, 0.1 also frame 7.
  InfluenceTruncation t;
  t.threshold = 0.1;
  Samples samples = one(four_influences());
  const TruncationReport r = truncate_influences(t, samples);
  const Sample& s = samples.samples[0];
  ASSERT_EQ(s.influences.size(), 2u);
  EXPECT_EQ(s.influences[0].frame, 4);
  EXPECT_EQ(s.influences[1].frame, 1);
  EXPECT_EQ(r.influences_before, 4u);
  EXPECT_EQ(r.influences_after, 2u);
  EXPECT_EQ(r.samples_changed, 1u);
  EXPECT_NEAR(r.largest_dropped_reach, 0.02 + 0.01 * std::sqrt(10.0) + 0.5e-4 * std::sqrt(3.0), 1e-15);
  // The dropped weight 0.02, gradient (4, -1, 0) and Hessian -1·I go to the kept ones in the ratio 0.6 : 0.38.
  const double c0 = 0.6 / 0.98, c1 = 0.38 / 0.98;
  EXPECT_NEAR(s.influences[0].weight, 0.6 + c0 * 0.02, 1e-15);
  EXPECT_NEAR(s.influences[1].weight, 0.38 + c1 * 0.02, 1e-15);
  EXPECT_LT((s.influences[0].gradient - (Eigen::Vector3d(-10, 0, 0) + c0 * Eigen::Vector3d(4, -1, 0))).norm(), 1e-14);
  EXPECT_LT((s.influences[1].gradient - (Eigen::Vector3d(6, 1, 0) + c1 * Eigen::Vector3d(4, -1, 0))).norm(), 1e-14);
  EXPECT_LT((s.influences[0].hessian - (2.0 - c0) * Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(s.influences[0].weight + s.influences[1].weight, 1.0, 1e-15);
  EXPECT_LT((s.influences[0].gradient + s.influences[1].gradient).norm(), 1e-14);
  EXPECT_LT((s.influences[0].hessian + s.influences[1].hessian).norm(), 1e-14);
}

TEST(InfluenceTruncation, CapKeepsTheLargestReachesAndTheLargestWeight) {
  InfluenceTruncation t;
  t.max_influences = 3;
  Samples samples = one(four_influences());
  (void)truncate_influences(t, samples);
  ASSERT_EQ(samples.samples[0].influences.size(), 3u); // the face frame (least reach) goes
  EXPECT_EQ(samples.samples[0].influences[2].frame, 7);

  // With steep gradients the largest reach (frame 1, 4.29) is not the largest weight (frame 4): a cap of 1 keeps
  // both; a cap of 3 also keeps the face frame (reach 4.0, w = 0), which takes no share of the dropped weight and
  // stays last.
  Sample s = four_influences();
  s.influences[1].gradient = {-391, 1, 0};
  s.influences[3].gradient = {400, 2, 0};
  t.max_influences = 1;
  samples = one(s);
  (void)truncate_influences(t, samples);
  ASSERT_EQ(samples.samples[0].influences.size(), 2u);
  EXPECT_EQ(samples.samples[0].influences[0].frame, 4);
  EXPECT_EQ(samples.samples[0].influences[1].frame, 1);
  t.max_influences = 3;
  samples = one(s);
  (void)truncate_influences(t, samples);
  const auto& list = samples.samples[0].influences;
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[2].frame, 2);
  EXPECT_EQ(list[2].weight, 0.0);
  EXPECT_LT((list[0].gradient + list[1].gradient + list[2].gradient).norm(), 1e-12);
}

TEST(InfluenceTruncation, InactiveOptionsAndRigidSamplesLeaveTheListsAsTheyAre) {
  const Sample original = four_influences();
  Samples samples = one(original);
  const TruncationReport r = truncate_influences(InfluenceTruncation{}, samples);
  EXPECT_EQ(r.influences_after, 4u);
  EXPECT_EQ(r.samples_changed, 0u);
  ASSERT_EQ(samples.samples[0].influences.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(samples.samples[0].influences[i].weight, original.influences[i].weight);
    EXPECT_EQ(samples.samples[0].influences[i].gradient, original.influences[i].gradient);
  }
  Sample rigid = original;
  rigid.rigid_frame = 4;
  samples = one(rigid);
  InfluenceTruncation t;
  t.max_influences = 1;
  EXPECT_EQ(truncate_influences(t, samples).samples_changed, 0u);
  EXPECT_EQ(samples.samples[0].influences.size(), 4u);
}

TEST(InfluenceTruncation, BadOptionsAreRefused) {
  Samples samples = one(four_influences());
  InfluenceTruncation t;
  t.threshold = 1.0;
  EXPECT_THROW((void)truncate_influences(t, samples), InputError);
  t.threshold = -0.1;
  EXPECT_THROW((void)truncate_influences(t, samples), InputError);
  t.threshold = std::nan("");
  EXPECT_THROW((void)truncate_influences(t, samples), InputError);
  t = {};
  t.max_influences = -1;
  EXPECT_THROW((void)truncate_influences(t, samples), InputError);
  SampleOptions options;
  options.truncation.max_influences = -2;
  options.where = "scene.json: /samples";
  try {
    validate(options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: /samples: max_influences = -2"), std::string::npos) << e.what();
  }
}

class TruncatedElastons : public ::testing::TestWithParam<std::tuple<int, double, int>> {};

TEST_P(TruncatedElastons, KeepThePartitionOfUnityTheOrderAndTheSelectionRule) {
  const auto [seed, threshold, cap] = GetParam();
  const testing::RandomScene scene = testing::random_scene(static_cast<std::uint64_t>(seed));
  shape_functions::ShapeFunctionOptions shape_options;
  shape_options.hessians = true;
  const shape_functions::ShapeFunctions sf =
      shape_functions::build_shape_functions(scene.material, scene.frames, shape_options);
  SampleOptions options;
  options.mode = SampleMode::ELASTON;
  options.target_count = 60;
  const Samples full = build_samples(scene.material, sf, options);
  options.truncation.threshold = threshold;
  options.truncation.max_influences = cap;
  const Samples cut = build_samples(scene.material, sf, options);
  ASSERT_EQ(cut.size(), full.size());
  std::size_t before = 0, after = 0;
  for (std::size_t k = 0; k < cut.size(); ++k) {
    const Sample& a = full.samples[k];
    const Sample& b = cut.samples[k];
    before += a.influences.size();
    after += b.influences.size();
    double w = 0.0, scale = 0.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < b.influences.size(); ++i) {
      w += b.influences[i].weight;
      g += b.influences[i].gradient;
      h += b.influences[i].hessian;
      scale = std::max(scale, b.influences[i].gradient.norm() + b.influences[i].hessian.norm());
      if (i > 0) {
        EXPECT_GE(b.influences[i - 1].weight, b.influences[i].weight);
      }
    }
    EXPECT_NEAR(w, 1.0, 1e-12);
    EXPECT_LT(g.norm() + h.norm(), 1e-12 * std::max(1.0, scale) * 10.0) << "sample " << k;
    if (cap > 0) {
      EXPECT_LE(b.influences.size(), static_cast<std::size_t>(std::max(cap, 2)));
    }
    // Every influence dropped had less reach than the threshold, or every kept one but the largest weight had as
    // much reach as it and the cap was full.
    double least_kept = INFINITY;
    for (std::size_t i = 1; i < b.influences.size(); ++i)
      for (const Influence& f : a.influences)
        if (f.frame == b.influences[i].frame)
          least_kept = std::min(least_kept, influence_reach(a, f));
    for (const Influence& f : a.influences) {
      const bool kept =
          std::any_of(b.influences.begin(), b.influences.end(), [&](const Influence& x) { return x.frame == f.frame; });
      if (kept)
        continue;
      const double reach = influence_reach(a, f);
      EXPECT_TRUE(reach < threshold ||
                  (cap > 0 && b.influences.size() >= static_cast<std::size_t>(cap) && reach <= least_kept))
          << "sample " << k << " frame " << f.frame << " reach " << reach;
    }
  }
  EXPECT_LT(after, before) << "the options drop something on this scene";
}

std::string case_name(const ::testing::TestParamInfo<std::tuple<int, double, int>>& info) {
  const int seed = std::get<0>(info.param), cap = std::get<2>(info.param);
  return "seed" + std::to_string(seed) + (std::get<1>(info.param) > 0 ? "_threshold" : "") +
         (cap > 0 ? "_cap" + std::to_string(cap) : "");
}

INSTANTIATE_TEST_SUITE_P(Sample, TruncatedElastons,
                         ::testing::Values(std::make_tuple(3, 0.05, 0), std::make_tuple(3, 0.0, 3),
                                           std::make_tuple(11, 0.05, 3), std::make_tuple(11, 0.0, 4)),
                         case_name);

} // namespace
} // namespace framesim::quadrature
