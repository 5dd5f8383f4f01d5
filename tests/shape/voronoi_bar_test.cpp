// The 1D exactness of material-aware Voronoi weights (Faure et al. 2011: "shape functions linear with respect to
// compliance distance: exact stiffness and displacement in 1D").
#include <gtest/gtest.h>

#include <cmath>

#include "framesim/shape/build_shape_functions.hpp"
#include "framesim/shape/voronoi_weights.hpp"
#include "shape/shape_test_scenes.hpp"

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
  std::vector<sampling::Frame> frames;
  shape::ShapeFunctions sf;
};

BarCase build(int ny, int nz, distance::Metric metric) {
  BarCase c;
  c.material = testing::bar(NX, ny, nz, H, segment_E, segment_label);
  c.frames = {testing::column_frame(c.material, 0), testing::column_frame(c.material, NX - 1)};
  shape::ShapeFunctionOptions options;
  options.metric = metric;
  c.sf = shape::build_shape_functions(c.material, c.frames, options);
  return c;
}

// Compliance distance (E_ref = max E) from the centre of column 0 to the centre of column i: the trapezoid rule
// between centres is exact for piecewise-constant E per voxel.
double compliance_to(int i) {
  double c = 0.0;
  for (int j = 0; j < i; ++j)
    c += H * 0.5 * (1e7 / segment_E(j) + 1e7 / segment_E(j + 1));
  return c;
}

class VoronoiBar : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(VoronoiBar, ComplianceWeightsAreLinearInComplianceDistance) {
  const auto [ny, nz] = GetParam();
  const BarCase c = build(ny, nz, distance::Metric::COMPLIANCE);
  const double total = compliance_to(NX - 1);
  double max_nonlinearity_in_x = 0.0;
  for (std::int64_t v = 0; v < c.material.grid.voxel_count(); ++v) {
    const int i = c.material.grid.coords(v).x();
    const double expected = compliance_to(i) / total; // weight of the right frame
    EXPECT_NEAR(c.sf.weight_of(v, 1), expected, 1e-10) << "column " << i;
    EXPECT_NEAR(c.sf.weight_of(v, 0), 1.0 - expected, 1e-10) << "column " << i;
    max_nonlinearity_in_x = std::max(max_nonlinearity_in_x, std::abs(c.sf.weight_of(v, 1) - i / double(NX - 1)));
  }
  // Measurably not linear in x: the soft first segment takes most of the compliance.
  EXPECT_GT(max_nonlinearity_in_x, 0.2);
}

TEST_P(VoronoiBar, EuclideanWeightsAreLinearInX) {
  const auto [ny, nz] = GetParam();
  const BarCase c = build(ny, nz, distance::Metric::EUCLIDEAN);
  for (std::int64_t v = 0; v < c.material.grid.voxel_count(); ++v) {
    const int i = c.material.grid.coords(v).x();
    EXPECT_NEAR(c.sf.weight_of(v, 1), i / double(NX - 1), 1e-10) << "column " << i;
  }
}

TEST_P(VoronoiBar, FittedGradientsMatchExactSlopesInEverySegmentAndAtInterfaces) {
  const auto [ny, nz] = GetParam();
  const BarCase c = build(ny, nz, distance::Metric::COMPLIANCE);
  const double total = compliance_to(NX - 1);
  for (std::int64_t v = 0; v < c.material.grid.voxel_count(); ++v) {
    const int i = c.material.grid.coords(v).x();
    if (i == 0 || i == NX - 1)
      continue; // the frames' own voxels carry one frame only (interpolation property)
    const double slope = (1e7 / segment_E(i)) / total; // d/dx of the right frame's weight, 1/m
    const int s1 = c.sf.find(v, 1);
    const int s0 = c.sf.find(v, 0);
    ASSERT_GE(s1, 0);
    ASSERT_GE(s0, 0);
    const Eigen::Vector3d g1 = c.sf.gradients[c.sf.slot(v, s1)];
    const Eigen::Vector3d g0 = c.sf.gradients[c.sf.slot(v, s0)];
    EXPECT_NEAR(g1.x(), slope, 1e-8 * slope) << "column " << i;
    EXPECT_NEAR(g0.x(), -slope, 1e-8 * slope) << "column " << i;
    EXPECT_NEAR(g1.y(), 0.0, 1e-8 * slope);
    EXPECT_NEAR(g1.z(), 0.0, 1e-8 * slope);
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
  const double stiff_slope = 1.0 / compliance_to(NX - 1);
  EXPECT_NEAR(fitted, stiff_slope, 1e-8 * stiff_slope);
  EXPECT_GT(centred, 20.0 * stiff_slope);
}

INSTANTIATE_TEST_SUITE_P(Sections, VoronoiBar, ::testing::Values(std::pair{1, 1}, std::pair{2, 2}, std::pair{3, 2}));

TEST(VoronoiWeight, FormulaValuesAtFrameBorderAndNeighbour) {
  EXPECT_EQ(shape::voronoi_weight(0.0, 1.0, true), 1.0);
  EXPECT_DOUBLE_EQ(shape::voronoi_weight(1.0, 0.0, true), 0.5);   // on the border, from inside
  EXPECT_DOUBLE_EQ(shape::voronoi_weight(1.0, 0.0, false), 0.5);  // on the border, from outside
  EXPECT_DOUBLE_EQ(shape::voronoi_weight(2.0, 1.0, false), 0.0);  // as far beyond as the frame is before
  EXPECT_DOUBLE_EQ(shape::voronoi_weight(1.5, 0.5, false), 0.25); // half way
  EXPECT_DOUBLE_EQ(shape::voronoi_weight(0.5, 0.5, true), 0.75);
  EXPECT_EQ(shape::voronoi_weight(3.0, 2.0, false), 0.0);
}

} // namespace
} // namespace framesim
