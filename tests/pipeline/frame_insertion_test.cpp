// Error-driven frame insertion (pipeline/frame_insertion.hpp) and its residual indicator
// (pipeline/error_indicator.hpp): "frames": {"placement": "error_insertion"}.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/error_indicator.hpp"
#include "framesim/pipeline/frame_insertion.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "support/paths.hpp"

namespace framesim::pipeline {
namespace {

scenefile::Scene cantilever(const std::vector<std::string>& overrides) {
  return scenefile::load_scene(testing::source_dir() / "examples" / "cantilever.json", overrides);
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FrameInsertion, ScheduleGrowsGeometricallyToTheCount) {
  EXPECT_EQ(insertion_schedule(cantilever({"frames.count=20", "frames.placement=error_insertion"})),
            (std::vector<int>{5, 8, 12, 18, 20}));
  EXPECT_EQ(insertion_schedule(cantilever(
                {"frames.count=20", "frames.placement=error_insertion", "frames.insertion={\"growth\": 2}"})),
            (std::vector<int>{5, 10, 20}));
  EXPECT_EQ(insertion_schedule(
                cantilever({"frames.count=3", "frames.placement=error_insertion", "frames.insertion={\"start\": 3}"})),
            (std::vector<int>{3}));
  EXPECT_EQ(insertion_schedule(cantilever({"frames.count=2", "frames.placement=error_insertion"})),
            (std::vector<int>{1, 2}));
}

/// Per voxel, the squared size h_c² of its shape-function cell.
std::vector<double> cell_size_squared(const model::Precomputation& pre) {
  const geometry::VoxelGrid& grid = pre.material.grid;
  std::vector<double> cell_volume(pre.placement.frames.size(), 0.0);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (pre.material.inside[static_cast<std::size_t>(v)])
      cell_volume[static_cast<std::size_t>(pre.voronoi.label[static_cast<std::size_t>(v)])] += grid.voxel_volume();
  std::vector<double> out(static_cast<std::size_t>(grid.voxel_count()), 0.0);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (pre.material.inside[static_cast<std::size_t>(v)])
      out[static_cast<std::size_t>(v)] =
          std::pow(cell_volume[static_cast<std::size_t>(pre.voronoi.label[static_cast<std::size_t>(v)])], 2.0 / 3.0);
  return out;
}

// The indicator is the finite-volume equilibrium residual with zero traction on free faces: zero at rest, and
// under a homogeneous uniaxial stress (every frame moved by one affine stretch, ν = 0, so P = E ε e_x e_xᵀ) zero
// in the interior and on the faces parallel to the stress, r = −E ε / h e_x on the free end face x = L (the
// clamped end is excluded and its neighbours see it one-sided), so η² = h_c² V (E ε / h)² / E there.
TEST(FrameInsertion, IndicatorIsTheEquilibriumResidualOfAHomogeneousStress) {
  const scenefile::Scene scene = cantilever({"frames.count=6", "model.frame_type=affine", "loads=[]"});
  const model::Precomputation pre = pipeline::precompute(scene);
  simulation::Simulation simulation(scene, pre);
  for (const double eta : residual_indicator(simulation))
    ASSERT_LT(eta, 1e-20); // F = I up to round-off; the end faces below carry ≈ 5e-3 J

  const double strain = 1e-3;
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) += strain;
  const auto positions = simulation.model().rest_positions();
  Eigen::VectorXd q = kinematics::rest_dofs(simulation.model().frame_type(), positions);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    q.segment<3>(static_cast<Eigen::Index>(12 * i)) = F * positions[i];
    for (int r = 0; r < 3; ++r)
      q.segment<3>(static_cast<Eigen::Index>(12 * i + 3 + 3 * r)) = F.row(r).transpose();
  }
  simulation.set_state(q, Eigen::VectorXd::Zero(q.size()));
  const std::vector<double> eta = residual_indicator(simulation);
  const std::vector<std::uint8_t> excluded = indicator_excluded_voxels(simulation);
  const std::vector<double> h2 = cell_size_squared(pre);
  const geometry::VoxelGrid& grid = pre.material.grid;
  const double h = grid.spacing.x();
  int end_voxels = 0, excluded_voxels = 0;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const auto i = static_cast<std::size_t>(v);
    if (!pre.material.inside[i] || excluded[i]) {
      excluded_voxels += pre.material.inside[i] != 0;
      ASSERT_EQ(eta[i], 0.0) << "voxel " << v;
      continue;
    }
    if (grid.coords(v).x() != grid.dims.x() - 1) {
      // Round-off of differences of P ≈ 1e3 Pa: far below the end face's value.
      ASSERT_LT(eta[i], 1e-12) << "interior or side voxel " << v << " at " << grid.centre(v).transpose();
      continue;
    }
    ++end_voxels;
    const double E = pre.material.youngs_modulus[i];
    const double r = E * strain / h;
    const double expected = h2[i] * grid.voxel_volume() * r * r / E;
    ASSERT_NEAR(eta[i], expected, 1e-9 * expected) << "voxel " << v;
  }
  EXPECT_EQ(end_voxels, grid.dims.y() * grid.dims.z());
  EXPECT_EQ(excluded_voxels, grid.dims.y() * grid.dims.z()); // the clamp layer
}

// With gravity and nothing held, the rest state's residual is the body force: η² = h_c² V (ρ g)² / E.
TEST(FrameInsertion, IndicatorOfTheRestStateUnderGravityIsTheBodyForce) {
  const scenefile::Scene scene = cantilever(
      {"frames.count=6", "loads=[{\"type\": \"gravity\", \"acceleration\": [0, 0, -9.81]}]", "boundary_conditions=[]"});
  const model::Precomputation pre = pipeline::precompute(scene);
  const simulation::Simulation simulation(scene, pre);
  const std::vector<double> eta = residual_indicator(simulation);
  const std::vector<double> h2 = cell_size_squared(pre);
  const geometry::VoxelGrid& grid = pre.material.grid;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const auto i = static_cast<std::size_t>(v);
    if (!pre.material.inside[i])
      continue;
    const double rho_g = pre.material.density[i] * 9.81;
    const double expected = h2[i] * grid.voxel_volume() * rho_g * rho_g / pre.material.youngs_modulus[i];
    ASSERT_NEAR(eta[i], expected, 1e-9 * expected) << "voxel " << v; // P at rest is round-off
  }
}

TEST(FrameInsertion, InsertsInTheWorstCellsOnTheirWorseHalf) {
  const scenefile::Scene scene = cantilever({"frames.count=4"});
  const model::Precomputation pre = pipeline::precompute(scene);
  const geometry::VoxelGrid& grid = pre.material.grid;
  const auto& frames = pre.placement.frames;
  const auto& labels = pre.voronoi.label;
  // An indicator living only where x > 1.5 m: the cells reaching there are the only candidates, and each new
  // frame lands on the indicator's side of its cell's frame.
  std::vector<double> indicator(static_cast<std::size_t>(grid.voxel_count()), 0.0);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (pre.material.inside[static_cast<std::size_t>(v)] && grid.centre(v).x() > 1.5)
      indicator[static_cast<std::size_t>(v)] = grid.centre(v).x();
  std::vector<double> score(frames.size(), 0.0);
  for (std::size_t v = 0; v < indicator.size(); ++v)
    if (labels[v] >= 0)
      score[static_cast<std::size_t>(labels[v])] += indicator[v];
  const auto positive = std::count_if(score.begin(), score.end(), [](double s) { return s > 0.0; });
  ASSERT_GE(positive, 1);
  const std::vector<std::int64_t> added = insertion_voxels(pre.material, labels, frames, indicator, 3);
  ASSERT_EQ(static_cast<long>(added.size()), std::min<long>(3, positive));
  const auto worst = static_cast<std::size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  EXPECT_EQ(labels[static_cast<std::size_t>(added.front())], static_cast<std::int32_t>(worst));
  for (const std::int64_t v : added) {
    const auto cell = static_cast<std::size_t>(labels[static_cast<std::size_t>(v)]);
    EXPECT_GT(score[cell], 0.0);
    EXPECT_GT(grid.centre(v).x(), frames[cell].rest_position.x()) << "voxel " << v;
    for (const placement::Frame& f : frames)
      EXPECT_EQ(std::count(f.seed_voxels.begin(), f.seed_voxels.end(), v), 0) << "voxel " << v << " is taken";
  }
  EXPECT_EQ(std::set<std::int64_t>(added.begin(), added.end()).size(), added.size());
  // Nothing to refine: nothing inserted.
  EXPECT_TRUE(insertion_voxels(pre.material, labels, frames, std::vector<double>(indicator.size(), 0.0), 3).empty());
}

// The whole loop on the cantilever: earlier frames stay where they were put, the count is reached, and every
// round lowers the indicator's total.
TEST(FrameInsertion, RoundsKeepEarlierFramesAndLowerTheIndicator) {
  const scenefile::Scene scene =
      cantilever({"frames.count=8", "frames.placement=error_insertion", "frames.insertion={\"start\": 4}"});
  ASSERT_TRUE(scene.insertion.enabled);
  const model::Precomputation final_pre = precompute(scene);
  ASSERT_EQ(final_pre.placement.frames.size(), scene.user_frames.size() + 8);

  scenefile::Scene first = scene;
  first.insertion.enabled = false;
  first.placement.count = 4;
  const model::Precomputation first_pre = pipeline::precompute(first);
  for (std::size_t i = 0; i < first_pre.placement.frames.size(); ++i) {
    EXPECT_EQ(first_pre.placement.frames[i].rest_position, final_pre.placement.frames[i].rest_position) << i;
    EXPECT_EQ(first_pre.placement.frames[i].name, final_pre.placement.frames[i].name) << i;
  }
  for (std::size_t i = first_pre.placement.frames.size(); i < final_pre.placement.frames.size(); ++i)
    EXPECT_EQ(final_pre.placement.frames[i].name, "auto_" + std::to_string(i - scene.user_frames.size()));

  auto total_indicator = [](const scenefile::Scene& s, const model::Precomputation& p) {
    simulation::Simulation simulation(s, p);
    solve_pilot(simulation, "test solve");
    const std::vector<double> eta = residual_indicator(simulation);
    return std::accumulate(eta.begin(), eta.end(), 0.0);
  };
  const double before = total_indicator(first, first_pre);
  const double after = total_indicator(scene, final_pre);
  std::cout << "[insertion] indicator 4 frames " << before << " J, 8 frames " << after << " J\n";
  EXPECT_LT(after, 0.7 * before);
}

TEST(FrameInsertion, BadInputIsAnInputError) {
  EXPECT_NE(error_of([] {
              (void)precompute(cantilever({"frames.placement=error_insertion", "analysis.type=dynamic"}));
            }).find("needs a static analysis"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              (void)cantilever({"frames.insertion={\"start\": 2}"});
            }).find("\"insertion\" needs \"placement\": \"error_insertion\""),
            std::string::npos);
  EXPECT_NE(error_of([] {
              (void)cantilever({"frames.placement=error_insertion", "frames.insertion={\"growth\": 3}"});
            }).find("growth must be in (1, 2]"),
            std::string::npos);
  EXPECT_NE(
      error_of([] {
        (void)cantilever({"frames.count=4", "frames.placement=error_insertion", "frames.insertion={\"start\": 5}"});
      }).find("start must be <= count = 4"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              (void)cantilever({"frames.placement=error_insertion", "frames.insertion={\"begin\": 5}"});
            }).find("begin"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              (void)cantilever({"frames.placement=error_insertion", "frames.density=strain_energy"});
            }).find("exclude each other"),
            std::string::npos);
}

} // namespace
} // namespace framesim::pipeline
