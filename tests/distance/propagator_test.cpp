/// Propagator behaviour shared by Dijkstra and fast marching: 1D exactness, Voronoi labels, cut-off, reuse,
/// extension, obstacles, outside seeds.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "distance/material_blocks.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "support/distance_fields.hpp"

namespace framesim::distance {
namespace {

using framesim::testing::compliance_distance;
using framesim::testing::geodesic_distance;
using framesim::testing::grid_of;
using framesim::testing::homogeneous_block;
using framesim::testing::material_of;

class PropagatorMethods : public ::testing::TestWithParam<Method> {};

/// Piecewise E along x of the bar: 1e6 Pa for x < 20 voxels, 1e4 Pa for 20 <= x < 40, 3e5 Pa beyond.
double bar_modulus(double x_in_voxels) {
  return x_in_voxels < 20 ? 1e6 : x_in_voxels < 40 ? 1e4 : 3e5;
}

/// ∫ E_ref / E(x) dx from the centre of voxel 0 to the centre of voxel i along x (metres), integrating the
/// piecewise-constant E exactly over the intervals between its breakpoints (E_ref = 1e6 Pa).
double analytic_bar_compliance(int i, double h) {
  const double a = 0.5, b = i + 0.5; // in voxels
  double sum = 0.0;
  const double breaks[] = {a, 20.0, 40.0, b};
  for (int piece = 0; piece < 3; ++piece) {
    const double lo = std::max(a, breaks[piece]);
    const double hi = std::min(b, breaks[piece + 1]);
    if (hi > lo)
      sum += (hi - lo) * h * 1e6 / bar_modulus(0.5 * (lo + hi));
  }
  return sum;
}

TEST_P(PropagatorMethods, BarComplianceFromAFaceIsTheAnalyticIntegral) {
  // Anisotropic spacing: only h_x enters the distance along the bar.
  const Eigen::Vector3d spacing(0.01, 0.004, 0.007);
  for (const int cross : {1, 2}) {
    const geometry::VoxelGrid grid = grid_of({60, cross, cross}, spacing);
    const material::MaterialImage m =
        material_of(grid, [](const Eigen::Vector3i& c) { return bar_modulus(c.x() + 0.5); });
    std::vector<Seed> seeds;
    for (int k = 0; k < cross; ++k)
      for (int j = 0; j < cross; ++j)
        seeds.push_back({grid.index({0, j, k}), 0.0, 0});
    const DistanceField field = compliance_distance(m, seeds, GetParam());
    for (int k = 0; k < cross; ++k)
      for (int j = 0; j < cross; ++j)
        for (int i = 0; i < 60; ++i) {
          const double expected = analytic_bar_compliance(i, spacing.x());
          const double got = field.distance[static_cast<std::size_t>(grid.index({i, j, k}))];
          EXPECT_NEAR(got, expected, 1e-12 * std::max(expected, 1e-300)) << "voxel " << i << "," << j << "," << k;
        }
  }
}

TEST_P(PropagatorMethods, VoronoiLabelsFollowTheNearerSeed) {
  const geometry::VoxelGrid grid = grid_of({24, 12, 10}, {0.01, 0.012, 0.009});
  // Two materials so the cells are not simply the bisector plane.
  const material::MaterialImage m = material_of(grid, [](const Eigen::Vector3i& c) { return c.x() < 10 ? 1e6 : 2e5; });
  const Slowness s = slowness(m, Metric::COMPLIANCE);
  const Seed a{grid.index({3, 4, 5}), 0.0, 7};
  const Seed b{grid.index({19, 8, 2}), 0.0, 9};
  const DistanceField da = propagate(grid, s.values, std::span(&a, 1), GetParam());
  const DistanceField db = propagate(grid, s.values, std::span(&b, 1), GetParam());
  const std::vector<Seed> both{a, b};
  const DistanceField dab = propagate(grid, s.values, both, GetParam());
  // Dijkstra's union is exactly the minimum. Fast marching's is not quite: near the cell border a voxel's
  // update mixes upwind neighbours of both fronts, which lowers it by less than one metric step h·s.
  const bool exact = GetParam() == Method::DIJKSTRA;
  const double step = grid.spacing.maxCoeff() * *std::max_element(s.values.begin(), s.values.end());
  const double tolerance = exact ? 1e-9 : step;
  int checked = 0;
  for (std::size_t v = 0; v < dab.distance.size(); ++v) {
    const double nearest = std::min(da.distance[v], db.distance[v]);
    if (exact) {
      EXPECT_DOUBLE_EQ(dab.distance[v], nearest) << v;
    } else {
      EXPECT_LE(dab.distance[v], nearest * (1 + 1e-12)) << v;
      EXPECT_GE(dab.distance[v], nearest - step) << v;
    }
    if (std::abs(da.distance[v] - db.distance[v]) > tolerance) {
      EXPECT_EQ(dab.label[v], da.distance[v] < db.distance[v] ? 7 : 9) << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, static_cast<int>(dab.distance.size()) * 3 / 4);
}

TEST_P(PropagatorMethods, MaxDistanceLeavesFarVoxelsUnreached) {
  const geometry::VoxelGrid grid = grid_of({20, 20, 20}, Eigen::Vector3d::Constant(0.1));
  const material::MaterialImage m = homogeneous_block(grid);
  const Slowness s = slowness(m, Metric::EUCLIDEAN);
  const Seed seed{grid.index({10, 10, 10}), 0.0, 3};
  const double cutoff = 0.45;
  Propagator full(grid, s.values, GetParam());
  full.run(std::span(&seed, 1));
  Propagator cut(grid, s.values, GetParam());
  cut.run(std::span(&seed, 1), cutoff);
  std::size_t within = 0;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    if (full.distance(v) <= cutoff) {
      ++within;
      EXPECT_EQ(cut.distance(v), full.distance(v)) << v;
      EXPECT_EQ(cut.label(v), 3);
    } else {
      EXPECT_EQ(cut.distance(v), INFINITE_DISTANCE) << v;
      EXPECT_EQ(cut.label(v), -1);
    }
  }
  EXPECT_EQ(cut.reached().size(), within);
  EXPECT_LT(within, static_cast<std::size_t>(grid.voxel_count()) / 4);
}

TEST_P(PropagatorMethods, RunAfterRunEqualsAFreshPropagator) {
  const geometry::VoxelGrid grid = grid_of({16, 14, 12}, {0.01, 0.02, 0.015});
  const material::MaterialImage m = material_of(grid, [](const Eigen::Vector3i& c) { return c.y() < 7 ? 1e5 : 3e6; });
  const Slowness s = slowness(m, Metric::COMPLIANCE);
  Propagator reused(grid, s.values, GetParam());
  const std::vector<Seed> first{{grid.index({1, 1, 1}), 0.0, 0}, {grid.index({14, 12, 10}), 0.0, 1}};
  reused.run(first);
  reused.run(first, 0.01); // a small local run in between
  const std::vector<Seed> second{{grid.index({8, 3, 6}), 0.25, 5}};
  reused.run(second);
  Propagator fresh(grid, s.values, GetParam());
  fresh.run(second);
  EXPECT_EQ(reused.distances(), fresh.distances());
  EXPECT_EQ(reused.labels(), fresh.labels());
  EXPECT_EQ(reused.reached().size(), static_cast<std::size_t>(grid.voxel_count()));
  EXPECT_EQ(reused.distance(grid.index({8, 3, 6})), 0.25); // a seed keeps its initial distance
}

TEST_P(PropagatorMethods, ExtendEqualsAFreshRunWithAllSeeds) {
  const geometry::VoxelGrid grid = grid_of({18, 16, 14}, {0.01, 0.011, 0.013});
  const material::MaterialImage m =
      material_of(grid, [](const Eigen::Vector3i& c) { return c.x() + c.z() < 14 ? 1e6 : 5e4; });
  const Slowness s = slowness(m, Metric::COMPLIANCE);
  const std::vector<Seed> all{{grid.index({2, 2, 2}), 0.0, 0},
                              {grid.index({15, 13, 3}), 0.0, 1},
                              {grid.index({9, 4, 12}), 0.0, 2},
                              {grid.index({4, 14, 9}), 0.0, 3}};
  Propagator incremental(grid, s.values, GetParam());
  incremental.run(std::span(all).first(1));
  for (std::size_t n = 1; n < all.size(); ++n)
    incremental.extend(std::span(all).subspan(n, 1));
  Propagator fresh(grid, s.values, GetParam());
  fresh.run(all);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const double d = fresh.distance(v);
    EXPECT_NEAR(incremental.distance(v), d, 1e-12 * d) << v;
  }
  // Labels agree wherever the nearest seed is unambiguous.
  std::array<DistanceField, 4> single;
  for (std::size_t n = 0; n < all.size(); ++n)
    single[n] = propagate(grid, s.values, std::span(&all[n], 1), GetParam());
  for (std::size_t v = 0; v < static_cast<std::size_t>(grid.voxel_count()); ++v) {
    std::array<double, 4> sorted{};
    for (std::size_t n = 0; n < 4; ++n)
      sorted[n] = single[n].distance[v];
    std::sort(sorted.begin(), sorted.end());
    if (sorted[1] - sorted[0] > 1e-9) {
      EXPECT_EQ(incremental.label(static_cast<std::int64_t>(v)), fresh.label(static_cast<std::int64_t>(v))) << v;
    }
  }
}

TEST_P(PropagatorMethods, PathsGoAroundAGapAndNeverEnterOutsideVoxels) {
  // A U-shaped plate: a slot x in [12, 18), y in [0, 22) is cut out of a 30x30x3 block.
  const geometry::VoxelGrid grid = grid_of({30, 30, 3}, Eigen::Vector3d::Constant(0.01));
  auto in_slot = [](const Eigen::Vector3i& c) { return c.x() >= 12 && c.x() < 18 && c.y() < 22; };
  const material::MaterialImage m = material_of(grid, [&](const Eigen::Vector3i& c) { return in_slot(c) ? 0.0 : 1e6; });
  const Seed seed{grid.index({5, 2, 1}), 0.0, 0};
  const DistanceField field = geodesic_distance(m, std::span(&seed, 1), GetParam());
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    if (m.inside[static_cast<std::size_t>(v)] == 0) {
      EXPECT_EQ(field.distance[static_cast<std::size_t>(v)], INFINITE_DISTANCE);
      EXPECT_EQ(field.label[static_cast<std::size_t>(v)], -1);
    } else {
      EXPECT_LT(field.distance[static_cast<std::size_t>(v)], INFINITE_DISTANCE);
    }
  }
  const std::int64_t target = grid.index({24, 2, 1});
  const double straight = (grid.centre(target) - grid.centre(seed.voxel)).norm();
  // Every path must pass the slot's end, through a centre in column x = 12 and one in x = 17 with y >= 22
  // (in voxels): the polyline through (12, 22) and (17, 22) is a lower bound, through (11, 22) and
  // (18, 22) an admissible path.
  auto via = [&](int x1, int x2) {
    const Eigen::Vector3d c1 = grid.centre(Eigen::Vector3i(x1, 22, 1));
    const Eigen::Vector3d c2 = grid.centre(Eigen::Vector3i(x2, 22, 1));
    return (c1 - grid.centre(seed.voxel)).norm() + (c2 - c1).norm() + (grid.centre(target) - c2).norm();
  };
  const double d = field.distance[static_cast<std::size_t>(target)];
  EXPECT_GT(d, 2.0 * straight);
  EXPECT_GT(d, 0.99 * via(12, 17));
  EXPECT_LT(d, 1.15 * via(11, 18));
}

TEST_P(PropagatorMethods, SeedsOnOutsideVoxelsAreIgnored) {
  const geometry::VoxelGrid grid = grid_of({8, 8, 8});
  const material::MaterialImage m = material_of(grid, [](const Eigen::Vector3i& c) { return c.x() < 4 ? 1.0 : 0.0; });
  const Slowness s = slowness(m, Metric::EUCLIDEAN);
  const Seed inside{grid.index({1, 1, 1}), 0.0, 0};
  const Seed outside{grid.index({6, 6, 6}), 0.0, 1};
  const std::vector<Seed> both{outside, inside};
  const DistanceField with_outside = propagate(grid, s.values, both, GetParam());
  const DistanceField only_inside = propagate(grid, s.values, std::span(&inside, 1), GetParam());
  EXPECT_EQ(with_outside.distance, only_inside.distance);
  EXPECT_EQ(with_outside.label, only_inside.label);
  const DistanceField nothing = propagate(grid, s.values, std::span(&outside, 1), GetParam());
  for (const double d : nothing.distance)
    EXPECT_EQ(d, INFINITE_DISTANCE);
}

TEST_P(PropagatorMethods, SmallestSeedDistanceWinsOnASharedVoxel) {
  const geometry::VoxelGrid grid = grid_of({5, 1, 1});
  const material::MaterialImage m = homogeneous_block(grid);
  const Slowness s = slowness(m, Metric::EUCLIDEAN);
  const std::vector<Seed> seeds{{2, 3.0, 0}, {2, 1.0, 1}, {2, 2.0, 2}};
  const DistanceField field = propagate(grid, s.values, seeds, GetParam());
  EXPECT_EQ(field.distance, (std::vector<double>{3.0, 2.0, 1.0, 2.0, 3.0}));
  EXPECT_EQ(field.label, (std::vector<std::int32_t>{1, 1, 1, 1, 1}));
}

INSTANTIATE_TEST_SUITE_P(Distance, PropagatorMethods, ::testing::Values(Method::DIJKSTRA, Method::FAST_MARCHING),
                         [](const ::testing::TestParamInfo<Method>& param_info) {
                           return param_info.param == Method::DIJKSTRA ? std::string("Dijkstra")
                                                                       : std::string("FastMarching");
                         });

} // namespace
} // namespace framesim::distance
