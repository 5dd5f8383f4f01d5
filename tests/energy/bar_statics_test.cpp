// THE integration test of the energy stage: a 1D bar with piecewise E, two frames on the end columns, compliance
// Voronoi weights, voxel samples, linear law; frame 0 clamped, an axial point force on the right end; static
// solve by Newton through ReducedObjective. The displacement of every voxel centre is compared with
//  (a) the exact Ritz solution of the same discrete model written as a 1D scalar problem (target 1e-6), and
//  (b) the continuum answer u(x) = f/A ∫_{x0}^{x} dx/E (documented deviation: the voxel quadrature also strains
//      the two end half-voxels that lie beyond the frames' centres).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <Eigen/Dense>

#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/energy/point_force_energy.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/kinematics/rest_dofs.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape/build_shape_functions.hpp"
#include "framesim/solve/newton.hpp"
#include "shape/shape_test_scenes.hpp"

namespace framesim {
namespace {

constexpr int NX = 40;
constexpr double H = 0.01;
constexpr double FORCE = 0.01; // newtons, along +x

double segment_E(int i) {
  return i < 13 ? 1e5 : (i < 27 ? 1e7 : 1e6);
}
int segment_label(int i) {
  return i < 13 ? 0 : (i < 27 ? 1 : 2);
}

/// Compliance ∫ dx/E from the centre of column 0 to the centre of column i (the voxel-centre trapezoid rule,
/// exact for E constant per voxel), s/Pa·m.
double compliance_to(int i) {
  double c = 0.0;
  for (int j = 0; j < i; ++j)
    c += H * 0.5 * (1.0 / segment_E(j) + 1.0 / segment_E(j + 1));
  return c;
}

struct BarSolution {
  std::vector<double> u;          ///< #columns axial displacement of the voxel centres, metres
  std::vector<double> transverse; ///< #columns |(u_y, u_z)|, metres
  solve::SolveReport report;
};

BarSolution solve_bar() {
  material::MaterialImage m = testing::bar(NX, 1, 1, H, segment_E, segment_label);
  for (double& nu : m.poisson_ratio)
    nu = 0.0;
  const std::vector<sampling::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, NX - 1)};
  const shape::ShapeFunctions sf = shape::build_shape_functions(m, frames, {});
  const quadrature::Samples samples = quadrature::build_samples(m, sf, {});
  const auto type = kinematics::FrameType::AFFINE;
  auto elastic = std::make_shared<energy::ElasticEnergy>(
      type, sf.frame_positions, samples.samples, energy::ElasticEnergyOptions{constitutive::LawKind::LINEAR, false});
  const std::int64_t last = m.grid.index(Eigen::Vector3i(NX - 1, 0, 0));
  const kinematics::PointInfluences tip{m.grid.centre(last), sf.at(last)};
  auto load = std::make_shared<energy::LinearEnergy>(
      energy::point_force_energy(type, sf.frame_positions, tip, Eigen::Vector3d(FORCE, 0.0, 0.0)));
  energy::TotalEnergy total(elastic->dof_count());
  total.add(elastic);
  total.add(load);
  const Eigen::VectorXd rest = kinematics::rest_dofs(type, sf.frame_positions);
  const std::vector<std::int32_t> clamped = {0};
  const energy::ReducedObjective reduced(total, energy::fixed_frame_mask(type, 2, clamped), rest);
  Eigen::VectorXd q = reduced.to_reduced(rest);
  solve::NewtonOptions options;
  options.gradient_tolerance = 1e-12;
  BarSolution out;
  out.report = solve::newton(reduced, q, options);
  const energy::MassPoints points = energy::mass_points(m, sf);
  const kinematics::LinearMap map(type, sf.frame_positions, points.points, kinematics::MapOrder::POINT);
  const std::vector<Eigen::Vector3d> x = map.points(reduced.to_full(q));
  out.u.assign(NX, 0.0);
  out.transverse.assign(NX, 0.0);
  for (std::size_t p = 0; p < x.size(); ++p) {
    const int i = m.grid.coords(points.voxels[p]).x();
    const Eigen::Vector3d d = x[p] - points.points[p].rest_position;
    out.u[static_cast<std::size_t>(i)] = d.x();
    out.transverse[static_cast<std::size_t>(i)] = d.tail<2>().norm();
  }
  return out;
}

/// The same model as a scalar 1D Ritz problem. Axial displacement u(x) = w1(x)·(δ + a (x − c1)) with w1 = C(x)/C_N
/// (the Voronoi weight, linear in compliance), δ = t1x − c1x, a = A1(0,0) − 1 (frame 0 clamped; with ν = 0 the
/// other DOFs decouple). Voxel strain ε_v = δ g_v + a (w1_v + (x_v − c1) g_v), g_v = (1/E_v)/C_N the weight's
/// slope inside voxel v (the fits are one-sided at interfaces), except in the two end columns, which are the
/// frames' sources (w constant, g = 0). Energy ½ Σ_v A h E_v ε_v² − f δ, minimised over (δ, a).
std::vector<double> ritz_solution() {
  const double area = H * H;
  const double CN = compliance_to(NX - 1);
  const double c1 = (NX - 0.5) * H;
  Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
  for (int v = 0; v < NX; ++v) {
    const double x = (v + 0.5) * H;
    const double w1 = compliance_to(v) / CN;
    // The end columns are the frames' sources: the weights are constant there, so their slope is zero.
    const double g = (v == 0 || v == NX - 1) ? 0.0 : 1.0 / (segment_E(v) * CN);
    const Eigen::Vector2d b(g, w1 + (x - c1) * g);
    K += area * H * segment_E(v) * b * b.transpose();
  }
  const Eigen::Vector2d da = K.ldlt().solve(Eigen::Vector2d(FORCE, 0.0));
  std::vector<double> u(NX);
  for (int v = 0; v < NX; ++v) {
    const double x = (v + 0.5) * H;
    u[static_cast<std::size_t>(v)] = compliance_to(v) / CN * (da[0] + da[1] * (x - c1));
  }
  return u;
}

TEST(EnergyBar, PiecewiseStiffBarMatchesTheDiscreteRitzSolutionAndTheContinuum) {
  const BarSolution bar = solve_bar();
  ASSERT_TRUE(bar.report.converged()) << bar.report.summary();
  const std::vector<double> ritz = ritz_solution();
  const double area = H * H;
  double max_ritz = 0.0, max_continuum = 0.0;
  for (int i = 1; i < NX; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double continuum = FORCE / area * compliance_to(i);
    max_ritz = std::max(max_ritz, std::abs(bar.u[k] - ritz[k]) / std::abs(ritz[k]));
    max_continuum = std::max(max_continuum, std::abs(bar.u[k] - continuum) / continuum);
    EXPECT_NEAR(bar.u[k], ritz[k], 1e-6 * std::abs(ritz[k])) << "column " << i;
    EXPECT_LT(bar.transverse[k], 1e-12 * std::abs(ritz[NX - 1])) << "column " << i;
  }
  const double tip = bar.u[NX - 1];
  EXPECT_NEAR(bar.u[0], 0.0, 1e-15); // the clamped frame's own column
  std::cout << "[bar] " << bar.report.summary() << "\n[bar] tip u = " << tip
            << " m, continuum f/A·C = " << FORCE / area * compliance_to(NX - 1)
            << " m\n[bar] max relative deviation from the discrete Ritz solution " << max_ritz
            << "\n[bar] max relative deviation from the continuum u(x) = f/A ∫dx/E: " << max_continuum << "\n";
  // Documented model error against the continuum: the source columns carry no strain (g = 0), so the voxel
  // quadrature misses the compliance of the two half voxels between each frame centre and the first interior
  // voxel, ½h(1/E_0 + 1/E_N) out of C_N (3.8% here), and the model is softer by about that much (the A-mode of
  // frame 1 adds a little). It must stay below that bound plus a margin and must be softer, never stiffer.
  const double half_voxels = 0.5 * H * (1.0 / segment_E(0) + 1.0 / segment_E(NX - 1)) / compliance_to(NX - 1);
  std::cout << "[bar] predicted half-voxel compliance deficit " << half_voxels << "\n";
  EXPECT_LT(max_continuum, 1.2 * half_voxels / (1.0 - half_voxels));
  EXPECT_GT(tip, FORCE / area * compliance_to(NX - 1));
}

} // namespace
} // namespace framesim
