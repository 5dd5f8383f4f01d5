// The reference FEM through the shared energy stack: 20-node hexahedra as NODE "frames", Gauss points as samples.
// Rest state exact, finite-difference derivatives, the patch test (an affine field is reproduced exactly for any
// hyperelastic law, also with subdivided voxels), and rigid motions of a scene model with prescribed regions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/fem/fem_discretization.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/solve/newton.hpp"
#include "shape_functions/shape_test_scenes.hpp"
#include "support/built_scene.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

constexpr auto NODE = kinematics::FrameType::NODE;

material::MaterialImage block(int nx, int ny, int nz, double h = 0.1) {
  return testing::bar(
      nx, ny, nz, h, [](int i) { return 1e5 * (1.0 + 0.5 * i); }, [](int) { return 0; });
}

struct FemModel {
  fem::HexMesh mesh;
  quadrature::Samples samples;
  std::shared_ptr<energy::ElasticEnergy> elastic;
  Eigen::VectorXd rest;
};

FemModel fem_model(const material::MaterialImage& m, int subdivision, constitutive::LawKind law, int gauss = 3) {
  FemModel f;
  f.mesh = fem::build_hex_mesh(m, subdivision);
  f.samples = fem::gauss_samples(f.mesh, m, gauss);
  energy::ElasticEnergyOptions options;
  options.law = law;
  options.moment_integration = false;
  f.elastic = std::make_shared<energy::ElasticEnergy>(NODE, f.mesh.nodes, f.samples.samples, options);
  f.rest = kinematics::rest_dofs(NODE, f.mesh.nodes);
  return f;
}

TEST(FemMechanics, RestStateIsExactlyUndeformed) {
  for (int s : {1, 2}) {
    const material::MaterialImage m = block(3, 2, 2);
    const FemModel f = fem_model(m, s, constitutive::LawKind::STABLE_NEO_HOOKEAN);
    EXPECT_EQ(f.elastic->dof_count(), static_cast<Eigen::Index>(3 * f.mesh.nodes.size()));
    for (const Eigen::Matrix3d& F : f.elastic->map().deformation_gradients(f.rest))
      EXPECT_LT((F - Eigen::Matrix3d::Identity()).norm(), 1e-12) << "subdivision " << s;
    EXPECT_NEAR(f.elastic->value(f.rest), 0.0, 1e-12);
    // Gradient scale: E · h² (N).
    EXPECT_LT(f.elastic->gradient(f.rest).cwiseAbs().maxCoeff(), 1e-9 * 1e5 * 0.01) << "subdivision " << s;
  }
}

TEST(FemMechanics, GradientAndHessianMatchFiniteDifferences) {
  const material::MaterialImage m = block(2, 1, 1);
  for (const auto law : {constitutive::LawKind::STABLE_NEO_HOOKEAN, constitutive::LawKind::COROTATIONAL,
                         constitutive::LawKind::ST_VENANT_KIRCHHOFF}) {
    const FemModel f = fem_model(m, 1, law);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> noise(-0.01, 0.01);
    Eigen::VectorXd q = f.rest;
    for (Eigen::Index i = 0; i < q.size(); ++i)
      q[i] += noise(rng);
    const Eigen::VectorXd g = f.elastic->gradient(q);
    const Eigen::VectorXd g_fd =
        testing::finite_difference_gradient([&](const Eigen::VectorXd& x) { return f.elastic->value(x); }, q, 1e-6);
    EXPECT_LT(testing::relative_error(g, g_fd), 1e-6) << constitutive::to_string(law);
    const Eigen::MatrixXd H = Eigen::MatrixXd(f.elastic->hessian(q));
    const Eigen::MatrixXd H_fd =
        testing::finite_difference_jacobian([&](const Eigen::VectorXd& x) { return f.elastic->gradient(x); }, q, 1e-6);
    EXPECT_LT(testing::relative_error(H, H_fd), 1e-6) << constitutive::to_string(law);
  }
}

/// Nodes on the outer boundary of the block [0, nx·h] × [0, ny·h] × [0, nz·h].
std::vector<std::uint8_t> boundary_mask(const fem::HexMesh& mesh, const Eigen::Vector3d& size) {
  std::vector<std::uint8_t> fixed(3 * mesh.nodes.size(), 0);
  for (std::size_t a = 0; a < mesh.nodes.size(); ++a) {
    const Eigen::Vector3d& p = mesh.nodes[a];
    bool on = false;
    for (int d = 0; d < 3; ++d)
      on = on || std::abs(p[d]) < 1e-12 || std::abs(p[d] - size[d]) < 1e-12;
    for (int d = 0; d < 3 && on; ++d)
      fixed[3 * a + static_cast<std::size_t>(d)] = 1;
  }
  return fixed;
}

class FemPatchTest : public ::testing::TestWithParam<std::tuple<constitutive::LawKind, int>> {};

TEST_P(FemPatchTest, ReproducesAnAffineFieldExactly) {
  // Boundary nodes follow x = (I + G) p + c; a homogeneous body in a constant F is in equilibrium for any law, so
  // the interior nodes must land on the same affine field and every Gauss point must see F = I + G.
  const auto [law, subdivision] = GetParam();
  material::MaterialImage m = testing::bar(
      3, 3, 3, 0.1, [](int) { return 2e5; }, [](int) { return 0; });
  const FemModel f = fem_model(m, subdivision, law);
  Eigen::Matrix3d G;
  G << 0.05, 0.02, -0.01, //
      0.00, -0.03, 0.04,  //
      0.01, 0.02, 0.06;
  const Eigen::Vector3d c(0.01, -0.02, 0.03);
  const auto exact = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return p + G * p + c; };
  Eigen::VectorXd start = f.rest;
  for (std::size_t a = 0; a < f.mesh.nodes.size(); ++a)
    start.segment<3>(3 * static_cast<Eigen::Index>(a)) = exact(f.mesh.nodes[a]);
  const std::vector<std::uint8_t> fixed = boundary_mask(f.mesh, Eigen::Vector3d::Constant(0.3));
  std::size_t interior = 0;
  for (std::size_t a = 0; a < f.mesh.nodes.size(); ++a)
    interior += fixed[3 * a] == 0;
  ASSERT_GT(interior, 0U);
  energy::TotalEnergy total(f.elastic->dof_count());
  total.add(f.elastic);
  const energy::ReducedObjective reduced(total, fixed, start);
  Eigen::VectorXd q = reduced.to_reduced(f.rest); // interior nodes start at rest: far from the answer
  solve::NewtonOptions options;
  options.gradient_tolerance = 1e-11;
  const solve::SolveReport report = solve::newton(reduced, q, options);
  ASSERT_TRUE(report.converged()) << report.summary();
  const Eigen::VectorXd x = reduced.to_full(q);
  double worst = 0.0;
  for (std::size_t a = 0; a < f.mesh.nodes.size(); ++a)
    worst = std::max(worst, (x.segment<3>(3 * static_cast<Eigen::Index>(a)) - exact(f.mesh.nodes[a])).norm());
  EXPECT_LT(worst, 1e-10);
  for (const Eigen::Matrix3d& F : f.elastic->map().deformation_gradients(x))
    EXPECT_LT((F - Eigen::Matrix3d::Identity() - G).norm(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(LawsAndSubdivisions, FemPatchTest,
                         ::testing::Combine(::testing::Values(constitutive::LawKind::LINEAR,
                                                              constitutive::LawKind::STABLE_NEO_HOOKEAN,
                                                              constitutive::LawKind::COROTATIONAL),
                                            ::testing::Values(1, 2)));

TEST(FemMechanics, TwoPointGaussRuleHasNoZeroEnergyModeOnAMesh) {
  // Reduced (2×2×2) integration of the 20-node hexahedron: a single element has spurious modes, a clamped mesh of
  // several must not. The clamped stiffness matrix must be positive definite.
  const material::MaterialImage m = block(4, 2, 2);
  const FemModel f = fem_model(m, 1, constitutive::LawKind::LINEAR, 2);
  std::vector<std::uint8_t> fixed(3 * f.mesh.nodes.size(), 0);
  for (std::size_t a = 0; a < f.mesh.nodes.size(); ++a)
    if (std::abs(f.mesh.nodes[a].x()) < 1e-12)
      for (int d = 0; d < 3; ++d)
        fixed[3 * a + static_cast<std::size_t>(d)] = 1;
  energy::TotalEnergy total(f.elastic->dof_count());
  total.add(f.elastic);
  const energy::ReducedObjective reduced(total, fixed, f.rest);
  const Eigen::MatrixXd K = Eigen::MatrixXd(reduced.hessian(reduced.to_reduced(f.rest)));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-8 * eig.eigenvalues().maxCoeff());
}

// --- through the scene: model.kind = "fem" -------------------------------------------------------------------

nlohmann::json fem_block_scene() {
  return nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.05, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1]}},
    "materials": [{"name": "m", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "m"}],
    "frames": {"count": 2},
    "model": {"kind": "fem"},
    "elasticity": {"law": "stable_neo_hookean"}
  })");
}

using testing::Built;

std::unique_ptr<Built> build(const nlohmann::json& doc) {
  return testing::build(doc, "fem_test.json", /*frames=*/false);
}

TEST(FemScene, RigidMotionOfBothEndsIsReproducedExactly) {
  nlohmann::json doc = fem_block_scene();
  const nlohmann::json motion = {
      {"type", "motion"},
      {"translation", {0.05, -0.02, 0.1}},
      {"rotation", {{"axis", {1.0, 1.0, 0.0}}, {"origin", {0.2, 0.05, 0.05}}, {"angle", 90.0}}},
      {"ramp", 3.0}};
  nlohmann::json left = motion, right = motion;
  left["region"] = {{"min", {0.0, 0.0, 0.0}}, {"max", {0.05, 0.1, 0.1}}};
  right["region"] = {{"min", {0.35, 0.0, 0.0}}, {"max", {0.4, 0.1, 0.1}}};
  doc["boundary_conditions"] = {left, right};
  doc["analysis"] = {{"steps", 3}};
  const auto b = build(doc);
  simulation::Simulation sim(b->scene, b->pre);
  ASSERT_NE(sim.model().hex_mesh(), nullptr);
  EXPECT_EQ(sim.model().frame_type(), NODE);
  for (int s = 0; s < 3; ++s)
    ASSERT_TRUE(sim.step().ok());
  const scenefile::BoundaryConditionSpec& bc = b->scene.simulation.boundary_conditions[0];
  double worst = 0.0;
  const auto x = sim.q();
  for (std::size_t a = 0; a < sim.model().rest_positions().size(); ++a)
    worst = std::max(worst, (x.segment<3>(3 * static_cast<Eigen::Index>(a)) -
                             bc.position(sim.model().rest_positions()[a], sim.time()))
                                .norm());
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT(sim.elastic().value(sim.q()), 1e-10);
}

TEST(FemScene, GravityOnAClampedBlockBalancesTheReaction) {
  // Total gravity load = total mass · g: the generalised force Σ_a f_a of the consistent load vector.
  nlohmann::json doc = fem_block_scene();
  doc["loads"] = {{{"type", "gravity"}, {"acceleration", {0.0, 0.0, -9.81}}}};
  doc["boundary_conditions"] = {{{"type", "clamp"}, {"region", {{"min", {0, 0, 0}}, {"max", {0.05, 0.1, 0.1}}}}}};
  const auto b = build(doc);
  simulation::Simulation sim(b->scene, b->pre);
  const Eigen::VectorXd rest = sim.q();
  const Eigen::VectorXd g = sim.total_energy().gradient(rest) - sim.elastic().gradient(rest);
  double fz = 0.0;
  for (Eigen::Index a = 0; a < g.size() / 3; ++a)
    fz -= g[3 * a + 2];
  EXPECT_NEAR(fz, -9.81 * 1000.0 * 0.4 * 0.1 * 0.1, 1e-9);
  const simulation::StepReport report = sim.step();
  ASSERT_TRUE(report.ok()) << report.solve.summary();
  EXPECT_LT(sim.q()[3 * 0 + 2], 1e-12); // something sagged and nothing went up at a clamped node
}

TEST(FemScene, TractionOnAFlatRegionAtAnInexactCoordinateLoadsTheFace) {
  // The end face sits at −0.05 + 41 · 0.05, which is not exactly 2.0 in floating point; a region with min = max =
  // 2.0 must still select it, and the consistent loads must sum to traction × area.
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.05, "bounds": {"min": [-0.05, 0, 0], "max": [2.0, 0.05, 0.05]}},
    "materials": [{"name": "m", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [-0.05, 0, 0], "max": [2.0, 0.05, 0.05], "material": "m"}],
    "frames": {"count": 2},
    "model": {"kind": "fem"},
    "loads": [{"type": "traction", "region": {"min": [2.0, 0, 0], "max": [2.0, 0.05, 0.05]}, "face": "+x",
               "traction": [0, 0, -40]}]
  })");
  const auto b = build(doc);
  simulation::Simulation sim(b->scene, b->pre);
  const Eigen::VectorXd rest = sim.q();
  const Eigen::VectorXd g = sim.total_energy().gradient(rest) - sim.elastic().gradient(rest);
  double fz = 0.0;
  for (Eigen::Index a = 0; a < g.size() / 3; ++a)
    fz -= g[3 * a + 2];
  EXPECT_NEAR(fz, -40.0 * 0.05 * 0.05, 1e-12);
}

TEST(FemScene, LumpedMassIsRejectedWithTheKey) {
  nlohmann::json doc = fem_block_scene();
  doc["analysis"] = {{"type", "dynamic"}, {"time_step", 0.01}, {"mass", "lumped"}};
  const auto b = build(doc);
  try {
    simulation::Simulation sim(b->scene, b->pre);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/analysis/mass"), std::string::npos) << e.what();
  }
}

TEST(FemScene, SubdivisionKeyNeedsTheFemKind) {
  nlohmann::json doc = fem_block_scene();
  doc["model"] = {{"subdivision", 2}};
  EXPECT_THROW(scenefile::parse_scene(doc.dump(), "fem_test.json"), InputError);
  doc["model"] = {{"kind", "fem"}, {"subdivision", 5}};
  EXPECT_THROW(scenefile::parse_scene(doc.dump(), "fem_test.json"), InputError);
}

} // namespace
} // namespace framesim
