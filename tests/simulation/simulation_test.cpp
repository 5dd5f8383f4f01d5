// The assembled Simulation: prescribed rigid motions are reproduced exactly, fixed frames, ramped static
// load steps, implicit Euler stays bounded and dissipates with Rayleigh damping, drag springs pull.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/energy/linear_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "support/built_scene.hpp"

namespace framesim::simulation {
namespace {

/// A small block 0.4 × 0.1 × 0.1 m of one material, voxel 0.025 m (16 × 4 × 4), `frames` automatic frames.
/// Frame type: affine unless asked (several tests read the affine DOF layout).
nlohmann::json block(int frames, const std::string& law, const std::string& frame_type = "affine") {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.025, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1]}},
    "materials": [{"name": "m", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "m"}]
  })");
  doc["frames"] = {{"count", frames}};
  doc["elasticity"] = {{"law", law}};
  doc["model"] = {{"frame_type", frame_type}};
  return doc;
}

nlohmann::json region(double x0, double x1) {
  return {{"min", {x0, 0.0, 0.0}}, {"max", {x1, 0.1, 0.1}}};
}

using testing::Built;

std::unique_ptr<Built> build(const nlohmann::json& doc) {
  return testing::build(doc, "simulation_test.json");
}

class SimulationRigidMotion : public ::testing::TestWithParam<std::string> {};

TEST_P(SimulationRigidMotion, OfBothEndsMovesEveryPointRigidly) {
  // Both end layers follow the same rigid motion (translation + 90° about an oblique axis): the exact solution is
  // that rigid motion everywhere, with zero elastic energy, for a nonlinear law, with either frame type.
  nlohmann::json doc = block(4, "stable_neo_hookean", GetParam());
  nlohmann::json motion = {{"type", "motion"},
                           {"translation", {0.05, -0.02, 0.1}},
                           {"rotation", {{"axis", {1.0, 1.0, 0.0}}, {"origin", {0.2, 0.05, 0.05}}, {"angle", 90.0}}},
                           {"ramp", 3.0}};
  motion["region"] = region(0.0, 0.025);
  doc["boundary_conditions"].push_back(motion);
  motion["region"] = region(0.375, 0.4);
  doc["boundary_conditions"].push_back(motion);
  doc["analysis"] = {{"type", "static"}, {"steps", 3}};
  const auto b = build(doc);
  Simulation sim(b->scene, b->pre);
  for (int s = 0; s < 3; ++s) {
    const StepReport r = sim.step();
    ASSERT_TRUE(r.ok()) << r.solve.summary();
  }
  EXPECT_DOUBLE_EQ(sim.time(), 3.0);
  // Zero up to round-off of the stiffened rigid regions (E·10⁶ over 4e-4 m³ each): 1e-10 of E·V.
  EXPECT_LT(sim.elastic().value(sim.q()), 1e-10 * 1e5 * 0.4 * 0.1 * 0.1);
  const auto& bc = b->scene.simulation.boundary_conditions[0];
  const auto x = kinematics::LinearMap(sim.model().frame_type(), sim.model().rest_positions(),
                                       sim.model().mass_points().points, kinematics::MapOrder::POINT)
                     .points(sim.q());
  double worst = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p)
    worst = std::max(worst, (x[p] - bc.position(sim.model().mass_points().points[p].rest_position, 3.0)).norm());
  EXPECT_LT(worst, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(FrameTypes, SimulationRigidMotion, ::testing::Values("affine", "quadratic"));

TEST(Simulation, FixedFramesKeepTheirRestDofsAndLoadsRamp) {
  nlohmann::json doc = block(4, "linear");
  doc["frames"]["user"] = {{{"name", "root"}, {"region", region(0.0, 0.025)}}};
  doc["boundary_conditions"] = {{{"type", "fixed_frames"}, {"frames", {"root"}}}};
  doc["loads"] = {{{"type", "force"}, {"region", region(0.375, 0.4)}, {"force", {0, 0, -0.01}}, {"ramp", 4.0}}};
  doc["analysis"] = {{"type", "static"}, {"steps", 4}};
  const auto b = build(doc);
  Simulation sim(b->scene, b->pre);
  EXPECT_EQ(sim.free_dof_count(), sim.dof_count() - 12);
  std::vector<double> tip;
  for (int s = 0; s < 4; ++s) {
    ASSERT_TRUE(sim.step().ok());
    EXPECT_EQ(sim.q().head<12>(),
              kinematics::rest_dofs(sim.model().frame_type(), sim.model().rest_positions()).head<12>());
    tip.push_back(sim.q()[12 * 4 + 2] - sim.model().rest_positions()[4].z()); // some frame's z translation
  }
  // Linear law: the response is proportional to the ramp factor 1/4, 2/4, 3/4, 1.
  for (int s = 0; s < 4; ++s)
    EXPECT_NEAR(tip[static_cast<std::size_t>(s)], tip[3] * (s + 1) / 4.0, 1e-9 * std::abs(tip[3]));
}

/// Total mechanical energy of a swinging block: kinetic + elastic − work of gravity.
double mechanical_energy(const Simulation& sim) {
  return sim.kinetic_energy() + sim.elastic().value(sim.q()) + sim.load_energy(sim.q());
}

TEST(Simulation, ImplicitEulerStaysBoundedOver1000LargeStepsAndDissipates) {
  // h = 0.05 s is far beyond the explicit stability limit of this block (its first bending period is ~0.1 s and
  // the voxel-scale modes are much faster): backward Euler must stay bounded and never gain energy.
  nlohmann::json doc = block(3, "corotational");
  doc["grid"]["voxel_size"] = 0.05;
  doc["boundary_conditions"] = {{{"type", "clamp"}, {"region", region(0.0, 0.05)}}};
  doc["loads"] = {{{"type", "gravity"}, {"acceleration", {0, 0, -9.81}}}};
  doc["analysis"] = {{"type", "dynamic"}, {"steps", 1000}, {"time_step", 0.05}};
  const auto b = build(doc);
  Simulation sim(b->scene, b->pre);
  double previous = mechanical_energy(sim);
  double lowest_z = 0.0;
  for (int s = 0; s < 1000; ++s) {
    const StepReport r = sim.step();
    ASSERT_TRUE(r.ok()) << "step " << s + 1 << ": " << r.solve.summary();
    const double e = mechanical_energy(sim);
    // Backward Euler is dissipative: the energy never grows (up to the Newton tolerance).
    EXPECT_LE(e, previous + 1e-9 * std::abs(previous) + 1e-12) << "step " << s + 1;
    previous = e;
    ASSERT_TRUE(sim.q().allFinite());
    lowest_z = std::min(lowest_z, sim.q().minCoeff());
  }
  EXPECT_LT(sim.velocity().norm(), 1e-3); // settled
  EXPECT_GT(lowest_z, -1.0);              // bounded: the free end hangs a few mm, not metres
}

TEST(Simulation, RayleighDampingSettlesFaster) {
  const auto kinetic_after = [](double alpha) {
    nlohmann::json doc = block(3, "linear");
    doc["grid"]["voxel_size"] = 0.05;
    doc["boundary_conditions"] = {{{"type", "clamp"}, {"region", region(0.0, 0.05)}}};
    doc["loads"] = {{{"type", "gravity"}, {"acceleration", {0, 0, -9.81}}}};
    doc["analysis"] = {{"type", "dynamic"}, {"steps", 40}, {"time_step", 0.005}, {"damping", {{"mass", alpha}}}};
    const auto b = build(doc);
    Simulation sim(b->scene, b->pre);
    double e = 0.0;
    for (int s = 0; s < 40; ++s) {
      EXPECT_TRUE(sim.step().ok());
      if (s >= 20)
        e += sim.kinetic_energy();
    }
    return e;
  };
  const double undamped = kinetic_after(0.0);
  const double damped = kinetic_after(20.0);
  EXPECT_GT(undamped, 0.0);
  EXPECT_LT(damped, 0.5 * undamped);
}

/// A clamped block swinging under gravity, `steps` steps of h = 0.005 s with `analysis` keys added.
std::unique_ptr<Built> swinging(const std::string& law, const nlohmann::json& analysis, int max_iterations) {
  nlohmann::json doc = block(3, law);
  doc["grid"]["voxel_size"] = 0.05;
  doc["boundary_conditions"] = {{{"type", "clamp"}, {"region", region(0.0, 0.05)}}};
  doc["loads"] = {{{"type", "gravity"}, {"acceleration", {0, 0, -9.81}}}};
  doc["analysis"] = {{"type", "dynamic"}, {"steps", 20}, {"time_step", 0.005}};
  doc["analysis"].update(analysis);
  doc["solver"] = {{"max_iterations", max_iterations}, {"gradient_tolerance", 1e-12}};
  return build(doc);
}

TEST(Simulation, OneCappedIterationIsExactForALinearLawFromEitherStart) {
  // With the linear law the implicit Euler objective is quadratic: one full Newton step from q_n (the linearly
  // implicit Euler step of Baraff & Witkin) or from x̃ lands on the converged step.
  const auto converged = swinging("linear", nlohmann::json::object(), 50);
  const auto previous = swinging("linear", {{"start", "previous"}, {"accept_iteration_cap", true}}, 1);
  const auto inertial = swinging("linear", {{"accept_iteration_cap", true}}, 1);
  Simulation a(converged->scene, converged->pre), b(previous->scene, previous->pre), c(inertial->scene, inertial->pre);
  for (int s = 0; s < 20; ++s) {
    ASSERT_TRUE(a.step().ok());
    const StepReport rb = b.step(), rc = c.step();
    ASSERT_TRUE(rb.ok()) << rb.solve.summary();
    ASSERT_TRUE(rc.ok()) << rc.solve.summary();
  }
  EXPECT_EQ(b.step_index(), 20);
  const double scale = (a.q() - kinematics::rest_dofs(a.model().frame_type(), a.model().rest_positions())).norm();
  ASSERT_GT(scale, 1e-5); // it has moved
  EXPECT_LT((b.q() - a.q()).norm(), 1e-7 * scale);
  EXPECT_LT((c.q() - a.q()).norm(), 1e-7 * scale);
  EXPECT_LT((b.velocity() - a.velocity()).norm(), 1e-6 * a.velocity().norm());
}

TEST(Simulation, CappedStepsAreRejectedUnlessAcceptedAndFollowTheConvergedMotion) {
  // A nonlinear law: one iteration per step is no longer the converged step, but with a small h it follows it
  // closely; without accept_iteration_cap the capped solve is not a step.
  const auto rejected = swinging("corotational", {{"start", "previous"}}, 1);
  Simulation r(rejected->scene, rejected->pre);
  const Eigen::VectorXd q0 = r.q();
  const StepReport report = r.step();
  EXPECT_FALSE(report.ok());
  EXPECT_EQ(report.solve.status, solve::SolveStatus::MAX_ITERATIONS);
  EXPECT_EQ(r.step_index(), 0);
  EXPECT_EQ(r.q(), q0);

  const auto converged = swinging("corotational", nlohmann::json::object(), 50);
  const auto capped = swinging("corotational", {{"start", "previous"}, {"accept_iteration_cap", true}}, 1);
  Simulation a(converged->scene, converged->pre), b(capped->scene, capped->pre);
  for (int s = 0; s < 20; ++s) {
    ASSERT_TRUE(a.step().ok());
    const StepReport rb = b.step();
    ASSERT_TRUE(rb.ok()) << rb.solve.summary();
    EXPECT_EQ(rb.solve.iterations, 1);
  }
  EXPECT_EQ(b.step_index(), 20);
  EXPECT_DOUBLE_EQ(b.time(), a.time());
  const Eigen::VectorXd rest = kinematics::rest_dofs(a.model().frame_type(), a.model().rest_positions());
  const double scale = (a.q() - rest).norm();
  ASSERT_GT(scale, 1e-5);
  EXPECT_GT((b.q() - a.q()).norm(), 0.0) << "a nonlinear law: one iteration is not the converged step";
  EXPECT_LT((b.q() - a.q()).norm(), 0.05 * scale);
}

TEST(Simulation, DragSpringPullsThePointTowardsItsTarget) {
  nlohmann::json doc = block(4, "corotational");
  doc["boundary_conditions"] = {{{"type", "clamp"}, {"region", region(0.0, 0.025)}}};
  const auto b = build(doc);
  Simulation sim(b->scene, b->pre);
  const Eigen::Vector3d grabbed(0.39, 0.05, 0.05);
  const Eigen::Vector3d target = grabbed + Eigen::Vector3d(0.0, 0.0, 0.02);
  const std::size_t k = sim.add_drag_spring(grabbed, target, 10.0);
  ASSERT_TRUE(sim.step().ok());
  const Eigen::Vector3d x = sim.drag_spring(k).point(sim.q());
  EXPECT_GT(x.z() - grabbed.z(), 1e-4);         // pulled up
  EXPECT_LT(x.z() - grabbed.z(), 0.02 + 1e-12); // not beyond the target
  EXPECT_THROW(sim.add_drag_spring(Eigen::Vector3d(5, 5, 5), target, 1.0), InputError);
}

TEST(Simulation, UnknownFrameAndEmptyRegionsAreInputErrors) {
  nlohmann::json doc = block(2, "linear");
  doc["boundary_conditions"] = {{{"type", "fixed_frames"}, {"frames", {"auto_7"}}}};
  auto b = build(doc);
  EXPECT_THROW(Simulation(b->scene, b->pre), InputError);
  doc["boundary_conditions"] = {{{"type", "clamp"}, {"method", "penalty"}, {"region", region(2.0, 3.0)}}};
  b = build(doc);
  EXPECT_THROW(Simulation(b->scene, b->pre), InputError);
  doc["boundary_conditions"] = nlohmann::json::array();
  doc["loads"] = {{{"type", "traction"}, {"region", region(0.1, 0.2)}, {"face", "+x"}, {"traction", {1, 0, 0}}}};
  b = build(doc);
  EXPECT_THROW(Simulation(b->scene, b->pre), InputError);
}

TEST(Simulation, LoadsApplyTheirTotalForce) {
  // Σ_i ∂x/∂t_i = I (partition of unity), so the translation parts of a load's generalised force add up to the
  // total force it applies: traction × face area, the region force, m·g, the point force.
  nlohmann::json doc = block(4, "linear");
  doc["boundary_conditions"] = {{{"type", "clamp"}, {"region", region(0.0, 0.025)}}};
  doc["loads"] = {
      {{"type", "traction"}, {"region", region(0.39, 0.41)}, {"face", "+x"}, {"traction", {100.0, 0.0, -50.0}}},
      {{"type", "force"}, {"region", region(0.2, 0.3)}, {"force", {0.0, 2.0, 0.0}}, {"distribute", "mass"}},
      {{"type", "gravity"}, {"acceleration", {0.0, 0.0, -9.81}}},
      {{"type", "point_force"}, {"point", {0.3, 0.05, 0.05}}, {"force", {1.0, 1.0, 1.0}}}};
  const auto b = build(doc);
  Simulation sim(b->scene, b->pre);
  const double mass = 1000.0 * 0.4 * 0.1 * 0.1;
  const std::vector<Eigen::Vector3d> expected = {
      Eigen::Vector3d(100.0, 0.0, -50.0) * 0.01, Eigen::Vector3d(0.0, 2.0, 0.0),
      Eigen::Vector3d(0.0, 0.0, -9.81 * mass), Eigen::Vector3d(1.0, 1.0, 1.0)};
  const int n = kinematics::dof_count(sim.model().frame_type());
  for (std::size_t l = 0; l < expected.size(); ++l) {
    const Eigen::VectorXd f = -sim.total_energy().term(l + 1).gradient(sim.q()); // term 0 is the elastic energy
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < sim.model().rest_positions().size(); ++i)
      total += f.segment<3>(static_cast<Eigen::Index>(i) * n);
    EXPECT_LT((total - expected[l]).norm(), 1e-12 * (1.0 + expected[l].norm()))
        << "load " << l << ": " << total.transpose();
  }
}

TEST(Simulation, PenaltyClampDriftIsInverselyProportionalToItsStiffness) {
  // A penalty clamp holds the mass points of the box by springs: under gravity they drift by force / stiffness,
  // so 100× softer springs drift 100× more (linear law, the rest of the model barely changes).
  const auto drift = [](double penalty) {
    nlohmann::json doc = block(4, "linear");
    doc["boundary_conditions"] = {
        {{"type", "clamp"}, {"region", region(0.0, 0.025)}, {"method", "penalty"}, {"penalty", penalty}}};
    doc["loads"] = {{{"type", "gravity"}, {"acceleration", {0, 0, -9.81}}}};
    const auto b = build(doc);
    Simulation sim(b->scene, b->pre);
    EXPECT_TRUE(sim.step().ok());
    EXPECT_EQ(sim.free_dof_count(), sim.dof_count()); // nothing is eliminated
    return sim.max_penalty_violation();
  };
  const double stiff = drift(1e10);
  const double soft = drift(1e8);
  EXPECT_GT(stiff, 0.0);
  EXPECT_LT(stiff, 1e-5);
  EXPECT_NEAR(soft / stiff, 100.0, 10.0);
}

} // namespace
} // namespace framesim::simulation
