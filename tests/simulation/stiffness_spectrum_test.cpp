// Stability of the default discretisation: no zero-energy modes in the stiffness spectrum. The generalised eigenproblem
// K x = ω² M x of the clamped cantilever (examples/cantilever.json, K the elastic Hessian at rest, M the consistent
// mass, free DOFs only) must have no mode below the first bending mode, and that mode must match beam theory.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "framesim/energy/mass_matrix.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "support/paths.hpp"

namespace framesim::simulation {
namespace {

/// The lowest natural frequencies (Hz) of the cantilever example with `overrides`, with the samples' energy (the
/// relaxed stiffness does not depend on the samples these tests compare).
std::vector<double> frequencies(std::vector<std::string> overrides, int count) {
  overrides.insert(overrides.begin(), "elasticity.relaxation=false");
  const scenefile::Scene scene =
      scenefile::load_scene(testing::source_dir() / "examples" / "cantilever.json", overrides);
  const model::Precomputation pre = pipeline::precompute(scene);
  const Simulation sim(scene, pre);
  const Eigen::MatrixXd K(sim.elastic().hessian(sim.q()));
  const kinematics::LinearMap map(sim.model().frame_type(), sim.model().rest_positions(),
                                  sim.model().mass_points().points, kinematics::MapOrder::POINT);
  const Eigen::MatrixXd M(energy::mass_matrix(map, sim.model().mass_points().masses));
  std::vector<Eigen::Index> free;
  for (std::size_t i = 0; i < sim.fixed_dofs().size(); ++i)
    if (!sim.fixed_dofs()[i])
      free.push_back(static_cast<Eigen::Index>(i));
  const auto n = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd Kf(n, n), Mf(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) {
      Kf(a, b) = K(free[static_cast<std::size_t>(a)], free[static_cast<std::size_t>(b)]);
      Mf(a, b) = M(free[static_cast<std::size_t>(a)], free[static_cast<std::size_t>(b)]);
    }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(Kf, Mf, Eigen::EigenvaluesOnly);
  EXPECT_EQ(solver.info(), Eigen::Success);
  std::vector<double> f;
  for (int i = 0; i < count; ++i)
    f.push_back(std::sqrt(std::max(0.0, solver.eigenvalues()[i])) / (2.0 * std::numbers::pi));
  return f;
}

/// Euler–Bernoulli first bending frequency of the example's beam: (1.8751²/2π) √(EI / (ρ A L⁴)), 0.511 Hz.
double euler_bernoulli() {
  const double L = 2.0, a = 0.4, E = 1e6, rho = 1000.0;
  const double I = std::pow(a, 4) / 12.0, A = a * a;
  return 1.8751 * 1.8751 / (2.0 * std::numbers::pi) * std::sqrt(E * I / (rho * A * std::pow(L, 4)));
}

TEST(StiffnessSpectrum, DefaultModelHasNoModeBelowTheFirstBendingMode) {
  // Measured with 10 frames (300 free DOFs): 0.505, 0.505, 2.81 Hz (Euler–Bernoulli 0.511 Hz; shear and rotary
  // inertia lower it by about 1%). A zero-energy mode would show as a frequency near 0.
  const double f1 = euler_bernoulli();
  const std::vector<double> f = frequencies({"frames.count=10"}, 3);
  std::cout << "[spectrum] default, 10 frames: " << f[0] << ", " << f[1] << ", " << f[2] << " Hz (Euler–Bernoulli "
            << f1 << " Hz)\n";
  EXPECT_NEAR(f[0] / f1, 1.0, 0.03);
  EXPECT_NEAR(f[1] / f[0], 1.0, 0.01); // bending about y and z: the square section's two equal modes
  EXPECT_GT(f[2], 3.0 * f[0]);         // then torsion / second bending, far above
}

TEST(StiffnessSpectrum, RegionSamplesSoftenTheBendingModeAsFramesAreAdded) {
  // Why REGION samples are no longer the default (docs/design/004-locking-study.md, 2026-12-16): one cubature per
  // region of equal influence has no zero-energy mode, but its first bending frequency falls below the voxel
  // samples' as frames are added (measured 0.492 Hz with 10 frames, 0.429 Hz with 20, against 0.505 / 0.503 Hz),
  // i.e. the model grows too soft (15% in the 20-frame static tip deflection).
  const double voxel = frequencies({"frames.count=20"}, 1)[0];
  const double region = frequencies({"frames.count=20", "samples.mode=region"}, 1)[0];
  std::cout << "[spectrum] 20 frames, first bending: voxel samples " << voxel << " Hz, region samples " << region
            << " Hz\n";
  EXPECT_GT(region, 0.5 * voxel); // no mechanism
  EXPECT_LT(region, 0.9 * voxel); // but soft
  EXPECT_NEAR(voxel / euler_bernoulli(), 1.0, 0.03);
}

} // namespace
} // namespace framesim::simulation
