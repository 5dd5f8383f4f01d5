// The 1D exactness of material-aware Voronoi weights (Faure et al. 2011: "shape functions linear with respect to
// compliance distance: exact stiffness and displacement in 1D"), with the frames sourced on the end columns as
// rigid regions (the default) and without (ShapeFunctionOptions::rigid_regions = false).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/shape_functions/voronoi_weights.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

constexpr int NX = 60;
constexpr double H = 0.01;

// Three segments with E ratio 100 between the softest and the stiffest.
double segment_E(int i) {
  return i < 20 ? 1e5 : (i < 40 ? 1e7 : 1e6);
}
int segment_label(int i) {
  return i < 20 ? 0 : (i < 40 ? 1 : 2);
}

struct BarCase {
  material::MaterialImage material;
  std::vector<placement::Frame> frames;
  shape_functions::ShapeFunctions sf;
};

BarCase build(int ny, int nz, distance::Metric metric, bool rigid_regions = true, bool hessians = false) {
  BarCase c;
  c.material = testing::bar(NX, ny, nz, H, segment_E, segment_label);
  c.frames = {testing::column_frame(c.material, 0), testing::column_frame(c.material, NX - 1)};
  shape_functions::ShapeFunctionOptions options;
  options.metric = metric;
  options.rigid_regions = rigid_regions;
  options.hessians = hessians;
  c.sf = shape_functions::build_shape_functions(c.material, c.frames, options);
  return c;
}

// Compliance distance (E_ref = max E) from the centre of column 0 to the centre of column i: the trapezoid rule
// between centres is exact for piecewise-constant E per voxel. The metric when the end columns are not rigid.
double compliance_to(int i) {
  double c = 0.0;
  for (int j = 0; j < i; ++j)
    c += H * 0.5 * (1e7 / segment_E(j) + 1e7 / segment_E(j + 1));
  return c;
}

// C'': compliance distance between the inner faces of the two end columns (x = H and x = (NX − 1)·H).
double inner_compliance() {
  double c = 0.0;
  for (int j = 1; j < NX - 1; ++j)
    c += H * 1e7 / segment_E(j);
  return c;
}

// Compliance distance from the inner face of column 0 to the centre of column i, for the rigid end columns: 0 on
// column 0, C'' on column NX − 1 (each end column is a rigid body, at the distance of its inner face).
double compliance_from_face(int i) {
  if (i == 0)
    return 0.0;
  if (i == NX - 1)
    return inner_compliance();
  double c = 0.5 * H * 1e7 / segment_E(1);
  for (int j = 1; j < i; ++j)
    c += H * 0.5 * (1e7 / segment_E(j) + 1e7 / segment_E(j + 1));
  return c;
}

bool end_column(int i) {
  return i == 0 || i == NX - 1;
}

class VoronoiBar : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(VoronoiBar, ComplianceWeightsAreLinearInComplianceBetweenTheRegionsInnerFaces) {
  // Region frames are rigid: the weights are exactly linear in the compliance measured from the inner face of
  // the left column to that of the right one, w = 1 and ∇w = 0 on the seed columns. Round-off only: the rigid
  // voxels' slowness is 1e-12 of the stiffest, which shifts the weights by ~1e-12·H/C'' ≈ 1e-17.
  const auto [ny, nz] = GetParam();
  const BarCase c = build(ny, nz, distance::Metric::COMPLIANCE);
  const double total = inner_compliance();
  double max_nonlinearity_in_x = 0.0;
  double max_error = 0.0;
  for (std::int64_t v = 0; v < c.material.grid.voxel_count(); ++v) {
    const int i = c.material.grid.coords(v).x();
    const double expected = compliance_from_face(i) / total; // weight of the right frame
    EXPECT_NEAR(c.sf.weight_of(v, 1), expected, 1e-12) << "column " << i;
    EXPECT_NEAR(c.sf.weight_of(v, 0), 1.0 - expected, 1e-12) << "column " << i;
    max_error = std::max(max_error, std::abs(c.sf.weight_of(v, 1) - expected));
    max_nonlinearity_in_x = std::max(max_nonlinearity_in_x, std::abs(c.sf.weight_of(v, 1) - i / double(NX - 1)));
    if (end_column(i)) {
      ASSERT_EQ(c.sf.count(v), 1) << "column " << i;
      EXPECT_EQ(c.sf.weights[c.sf.slot(v, 0)], 1.0);
      EXPECT_EQ(c.sf.gradients[c.sf.slot(v, 0)], Eigen::Vector3d::Zero());
    }
  }
  std::cout << "[voronoi bar " << ny << "x" << nz << "] max |w - C(x)/C''| = " << max_error << "\n";
  // Measurably not linear in x: the soft first segment takes most of the compliance.
  EXPECT_GT(max_nonlinearity_in_x, 0.2);
}

TEST_P(VoronoiBar, EuclideanWeightsAreLinearInXBetweenTheInnerFaces) {
  const auto [ny, nz] = GetParam();
  const BarCase c = build(ny, nz, distance::Metric::EUCLIDEAN);
  for (std::int64_t v = 0; v < c.material.grid.voxel_count(); ++v) {
    const int i = c.material.grid.coords(v).x();
    const double expected = i == 0 ? 0.0 : (i == NX - 1 ? 1.0 : (i - 0.5) / double(NX - 2));
    EXPECT_NEAR(c.sf.weight_of(v, 1), expected, 1e-12) << "column " << i;
  }
}

TEST_P(VoronoiBar, FittedGradientsMatchExactSlopesInEverySegmentAndAtInterfaces) {
  // Including the columns next to the rigid ends: their fit skips the rigid neighbours (a kink of the weights,
  // constant inside the region), so it is one-sided and exact there too.
  const auto [ny, nz] = GetParam();
  for (const bool hessians : {false, true}) {
    const BarCase c = build(ny, nz, distance::Metric::COMPLIANCE, true, hessians);
    const double total = inner_compliance();
    for (std::int64_t v = 0; v < c.material.grid.voxel_count(); ++v) {
      const int i = c.material.grid.coords(v).x();
      if (end_column(i)) {
        EXPECT_EQ(c.sf.gradients[c.sf.slot(v, 0)], Eigen::Vector3d::Zero()) << "column " << i;
        if (hessians) {
          EXPECT_EQ(c.sf.hessians[c.sf.slot(v, 0)], Eigen::Matrix3d::Zero()) << "column " << i;
        }
        continue;
      }
      const double slope = (1e7 / segment_E(i)) / total; // d/dx of the right frame's weight, 1/m
      const int s1 = c.sf.find(v, 1);
      const int s0 = c.sf.find(v, 0);
      ASSERT_GE(s1, 0);
      ASSERT_GE(s0, 0);
      const Eigen::Vector3d g1 = c.sf.gradients[c.sf.slot(v, s1)];
      const Eigen::Vector3d g0 = c.sf.gradients[c.sf.slot(v, s0)];
      EXPECT_NEAR(g1.x(), slope, 1e-8 * slope) << "column " << i << " hessians " << hessians;
      EXPECT_NEAR(g0.x(), -slope, 1e-8 * slope) << "column " << i << " hessians " << hessians;
      EXPECT_NEAR(g1.y(), 0.0, 1e-8 * slope);
      EXPECT_NEAR(g1.z(), 0.0, 1e-8 * slope);
    }
  }
}

TEST_P(VoronoiBar, StiffSideOfAnInterfaceGetsItsOwnSlopeNotTheSoftOne) {
  // At the first voxel of the stiff segment, a centred difference straddles the interface and hands the stiff
  // voxel a slope 25x its true one (the soft side is 100x more compliant); our fit must be one-sided there.
  const auto [ny, nz] = GetParam();
  const BarCase c = build(ny, nz, distance::Metric::COMPLIANCE);
  const std::int64_t v = c.material.grid.index({20, 0, 0});
  const std::int64_t left = c.material.grid.index({19, 0, 0});
  const std::int64_t right = c.material.grid.index({21, 0, 0});
  const double centred = (c.sf.weight_of(right, 1) - c.sf.weight_of(left, 1)) / (2 * H);
  const double fitted = c.sf.gradients[c.sf.slot(v, c.sf.find(v, 1))].x();
  const double stiff_slope = 1.0 / inner_compliance();
  EXPECT_NEAR(fitted, stiff_slope, 1e-8 * stiff_slope);
  EXPECT_GT(centred, 20.0 * stiff_slope);
}

TEST_P(VoronoiBar, RigidRegionsOffMeasuresFromTheSeedCentres) {
  // ShapeFunctionOptions::rigid_regions = false keeps the earlier model: the seed columns keep their own
  // compliance, so the weights are linear in the compliance between the seed columns' centres, and the fits of
  // columns 1 and NX − 2 may use the seed columns (weight and slope continue into them).
  const auto [ny, nz] = GetParam();
  const BarCase c = build(ny, nz, distance::Metric::COMPLIANCE, false);
  const double total = compliance_to(NX - 1);
  for (std::int64_t v = 0; v < c.material.grid.voxel_count(); ++v) {
    const int i = c.material.grid.coords(v).x();
    EXPECT_NEAR(c.sf.weight_of(v, 1), compliance_to(i) / total, 1e-12) << "column " << i;
    if (end_column(i))
      continue;
    const double slope = (1e7 / segment_E(i)) / total;
    EXPECT_NEAR(c.sf.gradients[c.sf.slot(v, c.sf.find(v, 1))].x(), slope, 1e-8 * slope) << "column " << i;
  }
  // And it differs measurably from the rigid model: column 1 is half a soft voxel further from frame 0.
  const BarCase rigid = build(ny, nz, distance::Metric::COMPLIANCE);
  const std::int64_t v1 = c.material.grid.index({1, 0, 0});
  EXPECT_GT(c.sf.weight_of(v1, 1) - rigid.sf.weight_of(v1, 1), 0.1 * compliance_to(1) / total);
}

TEST_P(VoronoiBar, PointSourcedFramesAreNotRigid) {
  // The same seed columns marked POINT (as automatic or point frames are) keep their material's compliance
  // even with rigid_regions on: only REGION sources are rigid.
  const auto [ny, nz] = GetParam();
  BarCase c;
  c.material = testing::bar(NX, ny, nz, H, segment_E, segment_label);
  c.frames = {testing::column_frame(c.material, 0), testing::column_frame(c.material, NX - 1)};
  for (placement::Frame& f : c.frames)
    f.source = placement::FrameSource::Kind::POINT;
  c.sf = shape_functions::build_shape_functions(c.material, c.frames, {});
  const double total = compliance_to(NX - 1);
  for (std::int64_t v = 0; v < c.material.grid.voxel_count(); ++v) {
    const int i = c.material.grid.coords(v).x();
    EXPECT_NEAR(c.sf.weight_of(v, 1), compliance_to(i) / total, 1e-12) << "column " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Sections, VoronoiBar, ::testing::Values(std::pair{1, 1}, std::pair{2, 2}, std::pair{3, 2}));

TEST(VoronoiWeight, FormulaValuesAtFrameBorderAndNeighbour) {
  EXPECT_EQ(shape_functions::voronoi_weight(0.0, 1.0, true), 1.0);
  EXPECT_DOUBLE_EQ(shape_functions::voronoi_weight(1.0, 0.0, true), 0.5);   // on the border, from inside
  EXPECT_DOUBLE_EQ(shape_functions::voronoi_weight(1.0, 0.0, false), 0.5);  // on the border, from outside
  EXPECT_DOUBLE_EQ(shape_functions::voronoi_weight(2.0, 1.0, false), 0.0);  // as far beyond as the frame is before
  EXPECT_DOUBLE_EQ(shape_functions::voronoi_weight(1.5, 0.5, false), 0.25); // half way
  EXPECT_DOUBLE_EQ(shape_functions::voronoi_weight(0.5, 0.5, true), 0.75);
  EXPECT_EQ(shape_functions::voronoi_weight(3.0, 2.0, false), 0.0);
}

} // namespace
} // namespace framesim

namespace framesim {
namespace {

// A frame whose cell runs farther from it than twice the distance to its border: on a bar soft for x < 8 (E 1e5) and
// stiff beyond (1e6), with frames at columns 7 and 15, frame 7's cell is all of the soft half behind it while its
// border with frame 15 lies within a voxel of it. Every voxel of the cell is within reach of its own frame and has
// a weight, with the region frame on column 0 as with the plain weights.
TEST(VoronoiWeights, ACellFarBehindItsFrameKeepsItsWeights) {
  const material::MaterialImage m = testing::bar(
      16, 3, 2, 0.01, [](int i) { return i < 8 ? 1e5 : 1e6; }, [](int) { return 0; });
  for (const double transition : {0.0, 2.0}) {
    SCOPED_TRACE(::testing::Message() << "region transition " << transition);
    std::vector<placement::Frame> frames = {testing::column_frame(m, 0),
                                            testing::voxel_frame(m, m.grid.index({7, 1, 0})),
                                            testing::voxel_frame(m, m.grid.index({15, 2, 1}))};
    shape_functions::ShapeFunctionOptions options;
    options.region_transition = transition;
    distance::DistanceField cells;
    const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, options, &cells);
    for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
      double sum = 0.0;
      for (int s = 0; s < sf.influences; ++s)
        if (sf.frames[sf.slot(v, s)] >= 0)
          sum += sf.weights[sf.slot(v, s)];
      EXPECT_NEAR(sum, 1.0, 1e-12) << "voxel " << m.grid.coords(v).transpose();
    }
  }
}

} // namespace
} // namespace framesim
