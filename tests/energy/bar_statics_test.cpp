// THE integration test of the energy stage: a 1D bar with piecewise E, ν = 0, two frames sourced on the end
// columns (REGION frames: rigid for the shape functions), compliance Voronoi weights, linear law; frame 0
// clamped, an axial point force on the right end; static solve by Newton through ReducedObjective. The
// displacement of every voxel centre is compared with
//  (a) the exact Ritz solution of the same discrete model written as a 1D scalar problem (target 1e-6), and
//  (b) the continuum answer u(x) = f/A ∫ dx/E measured from the clamped region's inner face (the end columns
//      are rigid bodies; the right one moves with the right inner face): 1e-6 with the default model (smoothed
//      gradients, rigid regions stiffened in the energy, ElasticEnergyOptions::rigid_stiffening).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <Eigen/Dense>

#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/solve/newton.hpp"
#include "shape_functions/shape_test_scenes.hpp"
#include "support/point_force_energy.hpp"

namespace framesim {
namespace {

constexpr int NX = 40;
constexpr double H = 0.01;
constexpr double FORCE = 0.01; // newtons, along +x
constexpr double AREA = H * H;
constexpr double REGION_TOLERANCE = 1e-3; // region samples against the continuum (RegionSamplesOfTheRigidEndBar...)

double segment_E(int i) {
  return i < 13 ? 1e5 : (i < 27 ? 1e7 : 1e6);
}
int segment_label(int i) {
  return i < 13 ? 0 : (i < 27 ? 1 : 2);
}

/// Compliance ∫ dx/E from the centre of column 0 to the centre of column i (the voxel-centre trapezoid rule,
/// exact for E constant per voxel), s/Pa·m: the metric of frames whose end columns are not rigid.
double compliance_to(int i) {
  double c = 0.0;
  for (int j = 0; j < i; ++j)
    c += H * 0.5 * (1.0 / segment_E(j) + 1.0 / segment_E(j + 1));
  return c;
}

/// C'' = compliance between the two regions' inner faces (x = H and x = (NX − 1)·H) = Σ over the interior
/// columns of H/E, s/Pa·m.
double inner_compliance() {
  double c = 0.0;
  for (int j = 1; j < NX - 1; ++j)
    c += H / segment_E(j);
  return c;
}

/// Compliance ∫ dx/E from the inner face of column 0 (x = H) to the centre of column i; 0 for i = 0 and C'' for
/// i = NX − 1 (the end columns are rigid: they move with their inner faces). The metric of rigid end regions.
double compliance_from_face(int i) {
  if (i == 0)
    return 0.0;
  if (i == NX - 1)
    return inner_compliance();
  double c = 0.5 * H / segment_E(1);
  for (int j = 1; j < i; ++j)
    c += H * 0.5 * (1.0 / segment_E(j) + 1.0 / segment_E(j + 1));
  return c;
}

struct BarSolution {
  std::vector<double> u;          ///< #columns axial displacement of the voxel centres, metres
  std::vector<double> transverse; ///< #columns |(u_y, u_z)|, metres
  solve::SolveReport report;
};

/// @param rigid_stiffening  ElasticEnergyOptions::rigid_stiffening: multiplies E of the samples in the two end
///                          columns (the frames' rigid regions); 1 = the regions are rigid in the weights only
/// @param gradients         SampleOptions::gradients
BarSolution solve_bar(quadrature::SampleMode mode, bool rigid_regions, double rigid_stiffening = 1e6,
                      quadrature::GradientMode gradients = quadrature::GradientMode::SMOOTHED) {
  material::MaterialImage m = testing::bar(NX, 1, 1, H, segment_E, segment_label);
  for (double& nu : m.poisson_ratio)
    nu = 0.0;
  const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, NX - 1)};
  shape_functions::ShapeFunctionOptions shape_options;
  shape_options.rigid_regions = rigid_regions;
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, shape_options);
  quadrature::SampleOptions sample_options;
  sample_options.mode = mode;
  sample_options.gradients = gradients;
  const quadrature::Samples samples = quadrature::build_samples(m, sf, sample_options);
  for (const quadrature::Sample& sample : samples.samples) {
    const int column = m.grid.coords(sample.voxel).x();
    EXPECT_EQ(sample.rigid_frame, rigid_regions && column == 0 ? 0 : (rigid_regions && column == NX - 1 ? 1 : -1));
  }
  const auto type = kinematics::FrameType::AFFINE;
  energy::ElasticEnergyOptions elastic_options;
  elastic_options.law = constitutive::LawKind::LINEAR;
  elastic_options.rigid_stiffening = rigid_stiffening;
  auto elastic = std::make_shared<energy::ElasticEnergy>(type, sf.frame_positions, samples.samples, elastic_options);
  const std::int64_t last = m.grid.index(Eigen::Vector3i(NX - 1, 0, 0));
  const kinematics::PointInfluences tip{m.grid.centre(last), sf.at(last)};
  auto load = std::make_shared<energy::LinearEnergy>(
      testing::point_force_energy(type, sf.frame_positions, tip, Eigen::Vector3d(FORCE, 0.0, 0.0)));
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

/// Options of the scalar Ritz model.
struct RitzOptions {
  double end_factor = 1.0; ///< multiplies E in the two end columns (rigid_energy_factor of solve_bar)
  bool gauss = false;      ///< integrate each voxel exactly (3-point Gauss) instead of at its centre
};

/// The voxel-sample model as a scalar 1D Ritz problem. Axial displacement u(x) = w1(x)·(δ + a (x − c1)) with
/// w1 = C(x)/C_N (the Voronoi weight, linear in the compliance C(x) of `metric` from frame 0's source, C_N its
/// value at frame 1's), δ = t1x − c1x, a = A1(0,0) − 1 (frame 0 clamped; with ν = 0 the other DOFs decouple).
/// Strain ε = δ g_v + a (w1 + (x − c1) g_v), g_v = (1/E_v)/C_N the weight's slope inside voxel v (the fits are
/// one-sided at interfaces), except in the two end columns, which are the frames' sources (w constant, g = 0,
/// so ε = a·w1 there). Energy ½ ∫ A E ε² − f δ, minimised over (δ, a); ∫ by the voxel centre (the voxel samples)
/// or exactly (ε is linear in x inside a voxel).
std::vector<double> ritz_solution(double (*metric)(int), const RitzOptions& options = {}) {
  const double CN = metric(NX - 1);
  const double c1 = (NX - 0.5) * H;
  const double GAUSS_X[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double GAUSS_W[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0}; // on [−½, ½] voxels: Σ = 1
  Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
  for (int v = 0; v < NX; ++v) {
    const double xv = (v + 0.5) * H;
    const bool end = v == 0 || v == NX - 1;
    const double E = segment_E(v) * (end ? options.end_factor : 1.0);
    const double g = end ? 0.0 : 1.0 / (segment_E(v) * CN);
    for (int p = 0; p < (options.gauss ? 3 : 1); ++p) {
      const double x = options.gauss ? xv + 0.5 * H * GAUSS_X[p] : xv;
      const double weight = options.gauss ? GAUSS_W[p] : 1.0;
      const double w1 = metric(v) / CN + (x - xv) * g;
      const Eigen::Vector2d b(g, w1 + (x - c1) * g);
      K += weight * AREA * H * E * b * b.transpose();
    }
  }
  const Eigen::Vector2d da = K.ldlt().solve(Eigen::Vector2d(FORCE, 0.0));
  std::vector<double> u(NX);
  for (int v = 0; v < NX; ++v) {
    const double x = (v + 0.5) * H;
    u[static_cast<std::size_t>(v)] = metric(v) / CN * (da[0] + da[1] * (x - c1));
  }
  return u;
}

struct Deviation {
  double max_ritz = 0.0;      ///< max over columns of |u − u_ritz| / |u_ritz|
  double max_continuum = 0.0; ///< max over columns of |u − u_exact| / u_exact
  double tip = 0.0;           ///< (u_tip − u_exact(tip)) / u_exact(tip), signed
};

Deviation deviation(const BarSolution& bar, const std::vector<double>& ritz, double (*metric)(int)) {
  Deviation d;
  for (int i = 1; i < NX; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double continuum = FORCE / AREA * metric(i);
    if (!ritz.empty())
      d.max_ritz = std::max(d.max_ritz, std::abs(bar.u[k] - ritz[k]) / std::abs(ritz[k]));
    d.max_continuum = std::max(d.max_continuum, std::abs(bar.u[k] - continuum) / continuum);
  }
  const double tip = FORCE / AREA * metric(NX - 1);
  d.tip = (bar.u[NX - 1] - tip) / tip;
  return d;
}

TEST(EnergyBar, CompliancesOfTheTwoMetricsAreConsistent) {
  // From the centre of column NX − 2 to the inner face, and the two end half voxels between the metrics.
  EXPECT_NEAR(compliance_from_face(NX - 2) + 0.5 * H / segment_E(NX - 2), inner_compliance(),
              1e-14 * inner_compliance());
  EXPECT_NEAR(compliance_to(NX - 1) - inner_compliance(), 0.5 * H * (1.0 / segment_E(0) + 1.0 / segment_E(NX - 1)),
              1e-14 * inner_compliance());
}

TEST(EnergyBar, PiecewiseStiffBarWithRigidEndRegionsMatchesTheContinuum) {
  // The default model: rigid regions in the weights (ShapeFunctionOptions::rigid_regions), smoothed gradients, and
  // the regions' samples stiffened (ElasticEnergyOptions::rigid_stiffening = 1e6). In 1D the smoothed gradients
  // equal the one-sided fits (both exact: w is linear in the compliance), and the stiffening suppresses the loaded
  // frame's A-mode, so the bar is u = f/A ∫dx/E from the clamped region's inner face at every voxel centre.
  const BarSolution bar = solve_bar(quadrature::SampleMode::VOXEL, true);
  ASSERT_TRUE(bar.report.converged()) << bar.report.summary();
  RitzOptions ritz_options;
  ritz_options.end_factor = 1e6;
  const std::vector<double> ritz = ritz_solution(compliance_from_face, ritz_options);
  for (int i = 1; i < NX; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(bar.u[k], ritz[k], 1e-6 * std::abs(ritz[k])) << "column " << i;
    EXPECT_NEAR(bar.u[k], FORCE / AREA * compliance_from_face(i), 1e-6 * FORCE / AREA * compliance_from_face(i))
        << "column " << i;
    EXPECT_LT(bar.transverse[k], 1e-12 * std::abs(ritz[NX - 1])) << "column " << i;
  }
  EXPECT_NEAR(bar.u[0], 0.0, 1e-15); // the clamped frame's own column
  const Deviation d = deviation(bar, ritz, compliance_from_face);
  std::cout << "[bar] voxel samples, rigid regions, smoothed gradients, rigid stiffening 1e6: " << bar.report.summary()
            << "\n[bar] tip u = " << bar.u[NX - 1] << " m, continuum f/A·C'' = " << FORCE / AREA * inner_compliance()
            << " m, tip deviation " << d.tip << "\n[bar] max relative deviation from the discrete Ritz solution "
            << d.max_ritz << "\n[bar] max relative deviation from the continuum u(x) = f/A ∫dx/E from the inner face "
            << d.max_continuum << "\n";
  EXPECT_LT(d.max_continuum, 1e-6);
}

TEST(EnergyBar, FittedGradientsGiveTheSameBar) {
  // In 1D the fits are one-sided at the interfaces, hence exact, and agree with the smoothed gradients.
  const BarSolution smoothed = solve_bar(quadrature::SampleMode::VOXEL, true);
  const BarSolution fitted = solve_bar(quadrature::SampleMode::VOXEL, true, 1e6, quadrature::GradientMode::FITTED);
  ASSERT_TRUE(smoothed.report.converged() && fitted.report.converged());
  for (int i = 1; i < NX; ++i)
    EXPECT_NEAR(fitted.u[static_cast<std::size_t>(i)], smoothed.u[static_cast<std::size_t>(i)],
                1e-9 * smoothed.u[NX - 1])
        << "column " << i;
}

TEST(EnergyBar, WithoutRigidStiffeningTheLoadedRegionStretches) {
  // rigid_stiffening = 1: the regions are rigid in the weights only. Measured: tip 1.48e-5 too soft, max 1.11e-3
  // over the voxel centres, at column 1 (6.8e-4 of the tip displacement in absolute terms). The loaded frame's
  // A-mode stretches its own region, whose samples keep the material's E (F = A_1 there), and it couples to the
  // translation, K_δa = ∫ A E g (w1 + (x − c1) g) = −A h / (2 C'') ≠ 0 (the load sits at c1, half a voxel beyond the
  // inner face). The small spurious a (≈ 3.9e-7) softens the tip by K_δa² / (K_δδ K_aa) and adds a·(x − c1)·w1
  // everywhere, relatively largest near the clamp. Not quadrature (ExactIntegrationLeavesTheSameDeviation).
  const BarSolution bar = solve_bar(quadrature::SampleMode::VOXEL, true, 1.0);
  ASSERT_TRUE(bar.report.converged()) << bar.report.summary();
  const std::vector<double> ritz = ritz_solution(compliance_from_face);
  for (int i = 1; i < NX; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(bar.u[k], ritz[k], 1e-6 * std::abs(ritz[k])) << "column " << i;
  }
  const Deviation d = deviation(bar, ritz, compliance_from_face);
  std::cout << "[bar] voxel samples, rigid regions, no rigid stiffening: tip deviation " << d.tip
            << ", max continuum deviation " << d.max_continuum << "\n";
  EXPECT_GT(d.tip, 0.0); // the coupling can only soften the tip: δ = f / (K_δδ − K_δa² / K_aa)
  EXPECT_LT(d.tip, 3e-5);
  EXPECT_GT(d.max_continuum, 1e-4);
  EXPECT_LT(d.max_continuum, 1.5e-3);
}

TEST(EnergyBar, ExactIntegrationLeavesTheSameDeviation) {
  // The voxel-centre rule against exact integration of the same Ritz model without stiffening (ε is linear inside
  // a voxel, ε² quadratic: 3-point Gauss is exact): the tip deviations agree to 3e-10 (1.47695e-5 and 1.47692e-5),
  // so a better cubature of the voxel samples cannot remove the 1.48e-5; rigid stiffening does.
  const std::vector<double> midpoint = ritz_solution(compliance_from_face);
  RitzOptions exact_options;
  exact_options.gauss = true;
  const std::vector<double> exact = ritz_solution(compliance_from_face, exact_options);
  const double tip = FORCE / AREA * inner_compliance();
  const double midpoint_tip = midpoint[NX - 1] / tip - 1.0;
  const double exact_tip = exact[NX - 1] / tip - 1.0;
  std::cout << "[bar] Ritz tip deviation: voxel centres " << midpoint_tip << ", exact integration " << exact_tip
            << "\n";
  EXPECT_GT(exact_tip, 1e-5);
  EXPECT_NEAR(exact_tip, midpoint_tip, 1e-9);
}

TEST(EnergyBar, RegionSamplesOfTheRigidEndBarMatchTheContinuum) {
  // One sample per material segment (plus one per end column), one point each: the weights are affine over each
  // segment and the smoothed gradient of a segment is its exact slope (the compliance-weighted face values are
  // exact), so the constant strain of a segment is exact too. REGION_TOLERANCE is the measured deviation with a margin.
  const BarSolution bar = solve_bar(quadrature::SampleMode::REGION, true);
  ASSERT_TRUE(bar.report.converged()) << bar.report.summary();
  const Deviation d = deviation(bar, {}, compliance_from_face);
  std::cout << "[bar] region samples, rigid regions, smoothed gradients, rigid stiffening: " << bar.report.summary()
            << "\n[bar] tip deviation " << d.tip << ", max relative deviation from the continuum " << d.max_continuum
            << "\n";
  EXPECT_NEAR(bar.u[0], 0.0, 1e-15);
  for (int i = 1; i < NX; ++i)
    EXPECT_LT(bar.transverse[static_cast<std::size_t>(i)], 1e-12 * std::abs(bar.u[NX - 1])) << "column " << i;
  EXPECT_LT(d.max_continuum, REGION_TOLERANCE);
}

TEST(EnergyBar, RigidRegionsOffLeaveTheHalfVoxelDeficit) {
  // The earlier model (ShapeFunctionOptions::rigid_regions = false): the end columns keep their material's
  // compliance in the metric, so the weights are linear in the compliance between the frames' centres; the
  // source columns still carry no strain (one frame, g = 0), so the voxel quadrature misses the compliance
  // ½h(1/E_0 + 1/E_N) of the two half voxels beyond the inner faces, out of C_N (3.8% here), and the model is
  // softer than u = f/A ∫dx/E from the centre of column 0 by about that much (the A-mode adds a little).
  // Fitted gradients: the smoothed ones would give the source columns a strain (their faces see the neighbours'
  // weights), a different model from the one this test documents.
  const BarSolution bar = solve_bar(quadrature::SampleMode::VOXEL, false, 1e6, quadrature::GradientMode::FITTED);
  ASSERT_TRUE(bar.report.converged()) << bar.report.summary();
  const std::vector<double> ritz = ritz_solution(compliance_to);
  for (int i = 1; i < NX; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(bar.u[k], ritz[k], 1e-6 * std::abs(ritz[k])) << "column " << i;
  }
  const Deviation d = deviation(bar, ritz, compliance_to);
  const double half_voxels = 0.5 * H * (1.0 / segment_E(0) + 1.0 / segment_E(NX - 1)) / compliance_to(NX - 1);
  std::cout << "[bar] voxel samples, rigid regions off: tip deviation " << d.tip << ", max continuum deviation "
            << d.max_continuum << " (half-voxel deficit " << half_voxels << ")\n";
  EXPECT_LT(d.max_continuum, 1.2 * half_voxels / (1.0 - half_voxels));
  EXPECT_GT(d.tip, 0.9 * half_voxels); // far from the rigid-region model's 1.5e-5
}

} // namespace
} // namespace framesim
