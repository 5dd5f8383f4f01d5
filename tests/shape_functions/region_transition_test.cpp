// Region-transition Voronoi weights (shape/region_transition.hpp): a clamp's region frame reaches only
// ShapeFunctionOptions::region_transition voxels beyond its region, the free frames span the rest.
#include <gtest/gtest.h>

#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/shape_functions/region_transition.hpp"
#include "shape_test_scenes.hpp"

namespace framesim {
namespace {

constexpr int NX = 24, NY = 6, NZ = 6;
constexpr double H = 0.05;

/// A 1.2 × 0.3 × 0.3 m beam clamped on column 0 (a REGION frame) with point frames on the axis every 4 columns:
/// the configuration where the plain weights let the clamp own the section's corners far into the beam.
struct Beam {
  material::MaterialImage material = testing::bar(
      NX, NY, NZ, H, [](int) { return 1e6; }, [](int) { return 0; });
  std::vector<placement::Frame> frames;
  Beam() {
    frames.push_back(testing::column_frame(material, 0));
    for (int i = 2; i < NX; i += 4)
      frames.push_back(testing::voxel_frame(material, material.grid.index(Eigen::Vector3i(i, NY / 2, NZ / 2))));
  }
};

shape_functions::ShapeFunctions weights(const Beam& beam, double transition) {
  shape_functions::ShapeFunctionOptions options;
  options.region_transition = transition;
  return shape_functions::build_shape_functions(beam.material, beam.frames, options);
}

/// Largest column index i where the clamp frame (frame 0) still has weight.
int clamp_reach(const Beam& beam, const shape_functions::ShapeFunctions& sf) {
  int reach = -1;
  for (std::int64_t v = 0; v < beam.material.grid.voxel_count(); ++v)
    if (sf.find(v, 0) >= 0 && sf.weight_of(v, 0) > 0.0)
      reach = std::max(reach, beam.material.grid.coords(v).x());
  return reach;
}

TEST(RegionTransition, WeightIsALinearRampOverTheTransition) {
  EXPECT_EQ(shape_functions::region_transition_weight(0.0, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(shape_functions::region_transition_weight(0.025, 0.1), 0.75);
  EXPECT_DOUBLE_EQ(shape_functions::region_transition_weight(0.05, 0.1), 0.5);
  EXPECT_EQ(shape_functions::region_transition_weight(0.1, 0.1), 0.0);
  EXPECT_EQ(shape_functions::region_transition_weight(0.3, 0.1), 0.0);
}

TEST(RegionTransition, ClampReachesOnlyTheTransitionLayer) {
  const Beam beam;
  const shape_functions::ShapeFunctions plain = weights(beam, 0.0);
  const shape_functions::ShapeFunctions ramp = weights(beam, 2.0);
  // The plain weights: the clamp's distance grows from its whole face, a point frame's from one voxel, so the
  // clamp owns the corners of the section well past the first point frame (column 2).
  EXPECT_GE(clamp_reach(beam, plain), 5);
  // Two voxels: column 1 (distance ½h from the face, ψ = 0.75) and column 2 (1.5h, ψ = 0.25), nothing beyond.
  EXPECT_EQ(clamp_reach(beam, ramp), 2);
  const geometry::VoxelGrid& g = beam.material.grid;
  for (std::int64_t v = 0; v < g.voxel_count(); ++v) {
    double sum = 0.0;
    for (int s = 0; s < ramp.influences; ++s)
      sum += ramp.weights[ramp.slot(v, s)];
    ASSERT_NEAR(sum, 1.0, 1e-12) << "voxel " << v;
    const Eigen::Vector3i ijk = g.coords(v);
    if (ijk.x() == 0) {
      EXPECT_EQ(ramp.weight_of(v, 0), 1.0); // the rigid region
    } else if (ijk.x() == 1) {
      EXPECT_NEAR(ramp.weight_of(v, 0), 0.75, 1e-12) << ijk.transpose();
    } else if (ijk.x() == 2 && !(ijk.y() == NY / 2 && ijk.z() == NZ / 2)) {
      EXPECT_NEAR(ramp.weight_of(v, 0), 0.25, 1e-12) << ijk.transpose();
    }
  }
  // The weights still interpolate: a point frame's own voxel belongs to it alone, next to the clamp included.
  const std::int64_t first = g.index(Eigen::Vector3i(2, NY / 2, NZ / 2));
  EXPECT_EQ(ramp.weight_of(first, 1), 1.0);
  EXPECT_EQ(ramp.weight_of(first, 0), 0.0);
}

TEST(RegionTransition, DerivativesKeepThePartitionOfUnity) {
  const Beam beam;
  const shape_functions::ShapeFunctions sf = weights(beam, 2.0);
  for (std::int64_t v = 0; v < beam.material.grid.voxel_count(); ++v) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int s = 0; s < sf.influences; ++s)
      sum += sf.gradients[sf.slot(v, s)];
    ASSERT_LT(sum.norm(), 1e-9) << "voxel " << v;
    if (beam.material.grid.coords(v).x() == 0) {
      for (int s = 0; s < sf.influences; ++s)
        ASSERT_EQ(sf.gradients[sf.slot(v, s)].norm(), 0.0); // rigid region: ∇w = 0
    }
  }
}

TEST(RegionTransition, OnlyRegionFramesKeepThePlainWeights) {
  // Two grips and nothing between them (the 1D bar of the validation suite): there are no free frames to span the
  // bar, so the plain Voronoi weights stay, bit for bit.
  const material::MaterialImage m = testing::bar(
      12, 2, 2, 0.01, [](int i) { return i < 6 ? 1e5 : 1e7; }, [](int i) { return i < 6 ? 0 : 1; });
  const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, 11)};
  shape_functions::ShapeFunctionOptions off;
  off.region_transition = 0.0;
  const shape_functions::ShapeFunctions a = shape_functions::build_shape_functions(m, frames, off);
  const shape_functions::ShapeFunctions b = shape_functions::build_shape_functions(m, frames, {});
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.weights, b.weights);
}

TEST(RegionTransition, NegativeOrNonFiniteTransitionIsAnInputError) {
  const Beam beam;
  for (const double bad : {-1.0, std::nan("")}) {
    shape_functions::ShapeFunctionOptions options;
    options.region_transition = bad;
    try {
      (void)shape_functions::build_shape_functions(beam.material, beam.frames, options);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("region_transition"), std::string::npos) << e.what();
    }
  }
}

} // namespace
} // namespace framesim
