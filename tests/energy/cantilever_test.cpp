// The cantilever of the locking study (docs/design/004-locking-study.md; bench/cantilever_locking_bench.cpp), at the
// study's coarse size: L = 2 m, 0.4 × 0.4 m, E = 1e6 Pa, ν = 0, clamped on an extra rigid voxel layer x ∈ [−h, 0]
// (a REGION user frame, all its DOFs fixed), 1 N along −z spread over the tip voxel layer, linear law, static.
// With smoothed gradients (the default, docs/design/006-smoothed-gradients.md) the recommended configuration
// (quadratic frames, region samples + moment-matching cubature, k = 4, quadratic fits) must give the Timoshenko tip
// deflection within 5% with 20 frames; voxel samples (the exactly integrated model) must converge monotonically
// from the stiff side.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/region_force_energy.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/solve/newton.hpp"

namespace framesim {
namespace {

constexpr double LENGTH = 2.0, WIDTH = 0.4, YOUNG = 1e6, LOAD = 1.0, H = 0.05;

/// Timoshenko: PL³/(3EI) + PL/(κGA) with ν = 0: κ = 5/6, G = E/2; 1.28e-3 m.
/// At `length` from the clamp: the tip layer's voxel centres carry the load and are measured, so the tests use
/// length = LENGTH − H/2 (1.2336e-3 m; the reference FEM gives 1.2330e-3 m at that point).
double timoshenko(double length = LENGTH) {
  const double I = std::pow(WIDTH, 4) / 12.0, A = WIDTH * WIDTH;
  return LOAD * std::pow(length, 3) / (3.0 * YOUNG * I) + LOAD * length / (5.0 / 6.0 * 0.5 * YOUNG * A);
}

struct Tip {
  double deflection = 0.0; ///< mean −z displacement of the tip layer's voxel centres, metres
  bool converged = false;
};

Tip cantilever(int frame_count, quadrature::SampleMode mode, bool moment_integration,
               kinematics::FrameType type = kinematics::FrameType::AFFINE) {
  const int nx = static_cast<int>(std::lround(LENGTH / H)) + 1, ny = static_cast<int>(std::lround(WIDTH / H));
  geometry::VoxelGrid grid;
  grid.dims = {nx, ny, ny};
  grid.spacing = Eigen::Vector3d::Constant(H);
  grid.origin = Eigen::Vector3d(-H, -0.5 * WIDTH, -0.5 * WIDTH);
  material::MaterialImage m = material::MaterialImage::empty(grid);
  for (std::size_t v = 0; v < static_cast<std::size_t>(grid.voxel_count()); ++v) {
    m.inside[v] = 1;
    m.youngs_modulus[v] = YOUNG;
    m.poisson_ratio[v] = 0.0;
    m.density[v] = 1000.0;
    m.label[v] = 0;
  }
  placement::FrameSource root;
  root.kind = placement::FrameSource::Kind::REGION;
  root.box = Eigen::AlignedBox3d(Eigen::Vector3d(-H, -1.0, -1.0), Eigen::Vector3d(0.0, 1.0, 1.0));
  placement::PlacementOptions placement;
  placement.count = frame_count - 1;
  const placement::FramePlacement frames = placement::place_frames(m, std::span(&root, 1), placement);
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames.frames, {});
  quadrature::SampleOptions so;
  so.mode = mode;
  const quadrature::Samples samples = quadrature::build_samples(m, sf, so);
  energy::ElasticEnergyOptions eo;
  eo.law = constitutive::LawKind::LINEAR;
  eo.moment_integration = moment_integration;
  auto elastic = std::make_shared<energy::ElasticEnergy>(type, sf.frame_positions, samples.samples, eo);
  const energy::MassPoints points = energy::mass_points(m, sf);
  const kinematics::LinearMap map(type, sf.frame_positions, points.points, kinematics::MapOrder::POINT);
  const Eigen::AlignedBox3d tip_box(Eigen::Vector3d(LENGTH - H, -1.0, -1.0), Eigen::Vector3d(LENGTH + 1.0, 1.0, 1.0));
  auto load = std::make_shared<energy::LinearEnergy>(
      energy::region_force_energy(map, points.volumes, tip_box, Eigen::Vector3d(0.0, 0.0, -LOAD)));
  energy::TotalEnergy total(elastic->dof_count());
  total.add(elastic);
  total.add(load);
  const Eigen::VectorXd rest = kinematics::rest_dofs(type, sf.frame_positions);
  const std::vector<std::int32_t> clamped = {0};
  const energy::ReducedObjective reduced(total, energy::fixed_frame_mask(type, sf.frame_count(), clamped), rest);
  Eigen::VectorXd q = reduced.to_reduced(rest);
  solve::NewtonOptions newton;
  newton.gradient_tolerance = 1e-10;
  Tip tip;
  tip.converged = solve::newton(reduced, q, newton).converged();
  const std::vector<Eigen::Vector3d> x = map.points(reduced.to_full(q));
  double sum = 0.0;
  int n = 0;
  for (std::size_t p = 0; p < x.size(); ++p)
    if (points.points[p].rest_position.x() >= LENGTH - H) {
      sum += x[p].z() - points.points[p].rest_position.z();
      ++n;
    }
  tip.deflection = -sum / n;
  return tip;
}

TEST(EnergyCantilever, QuadraticFramesWithVoxelSamplesMatchTimoshenko) {
  // The default configuration (docs/design/004-locking-study.md, 2026-12-16): quadratic frames, Voronoi weights in
  // which the clamp's region frame reaches two voxels into the beam (shape_functions::region_transition_weights), voxel
  // samples with smoothed gradients and one point each. Measured MEASURED.
  EXPECT_NEAR(timoshenko(), 1.28e-3, 1e-9);
  const double reference = timoshenko(LENGTH - 0.5 * H);
  const auto quadratic = kinematics::FrameType::QUADRATIC;
  const Tip t10 = cantilever(10, quadrature::SampleMode::VOXEL, false, quadratic);
  const Tip t20 = cantilever(20, quadrature::SampleMode::VOXEL, false, quadratic);
  const Tip t40 = cantilever(40, quadrature::SampleMode::VOXEL, false, quadratic);
  ASSERT_TRUE(t10.converged && t20.converged && t40.converged);
  std::cout << "[cantilever] Timoshenko " << reference << " m; quadratic frames, voxel samples: 10 / 20 / 40 frames "
            << 100.0 * (t10.deflection / reference - 1.0) << "% / " << 100.0 * (t20.deflection / reference - 1.0)
            << "% / " << 100.0 * (t40.deflection / reference - 1.0) << "%\n";
  EXPECT_NEAR(t10.deflection / reference, 1.0, 0.025);
  EXPECT_NEAR(t20.deflection / reference, 1.0, 0.02);
  EXPECT_NEAR(t40.deflection / reference, 1.0, 0.01);
  EXPECT_LT(t10.deflection, t40.deflection); // more frames, softer
}

TEST(EnergyCantilever, VoxelSamplesConvergeMonotonicallyFromTheStiffSide) {
  // Smoothed gradients make the voxel-sample model a consistently integrated Ritz model: its deflection can only
  // grow towards the exact answer as frames are added, and never exceed it (with fitted gradients it was +50% at
  // 40 frames). Measured (affine frames) −43.0% / −32.9% / −16.8% for 10 / 20 / 40 frames: locking, which is what
  // the quadratic frames above relieve.
  const double reference = timoshenko();
  double previous = 0.0;
  for (const int n : {10, 20, 40}) {
    const Tip t = cantilever(n, quadrature::SampleMode::VOXEL, false);
    ASSERT_TRUE(t.converged) << n << " frames";
    std::cout << "[cantilever] affine frames, voxel samples, " << n << " frames: " << t.deflection << " m ("
              << 100.0 * (t.deflection / reference - 1.0) << "%)\n";
    EXPECT_GT(t.deflection, previous) << n << " frames";
    EXPECT_LT(t.deflection, reference) << n << " frames";
    previous = t.deflection;
  }
}

} // namespace
} // namespace framesim
