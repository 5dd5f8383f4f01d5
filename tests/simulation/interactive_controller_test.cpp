// The interactive controller (what the viewer changes between steps) and the Simulation step parameters under it:
// exact scalings for the linear law, a time-step change, damping switched on mid-run equal to damping from the
// start, the iteration cap, one re-used grab spring, and values out of range rejected where they are set.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/interactive_controller.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::simulation {
namespace {

struct Built {
  scenefile::Scene scene;
  model::Precomputation pre;
};

/// A beam 0.4 × 0.1 × 0.1 m clamped at x = 0 under gravity, 3 automatic frames, voxel 0.05 m.
std::unique_ptr<Built> beam(const std::string& law, const nlohmann::json& analysis) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.05, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1]}},
    "materials": [{"name": "m", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "m"}],
    "frames": {"count": 3},
    "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.05, 0.1, 0.1]}}],
    "loads": [{"type": "gravity", "acceleration": [0, 0, -9.81]}],
    "solver": {"gradient_tolerance": 1e-12}
  })");
  doc["elasticity"] = {{"law", law}};
  doc["analysis"] = analysis;
  auto b = std::make_unique<Built>();
  b->scene = scenefile::parse_scene(doc.dump(), "interactive_controller_test.json");
  b->pre = pipeline::precompute(b->scene);
  return b;
}

Eigen::VectorXd displacement(const Simulation& sim) {
  return sim.q() - kinematics::rest_dofs(sim.model().frame_type(), sim.model().rest_positions());
}

/// The static displacement of the linear beam with `settings` changed from the scene's.
Eigen::VectorXd static_displacement(double stiffness_scale, double gravity_scale) {
  const auto b = beam("linear", {{"type", "static"}});
  Simulation sim(b->scene, b->pre);
  InteractiveController controller(sim);
  LiveSettings live = controller.live_settings();
  live.stiffness_scale = stiffness_scale;
  live.gravity_scale = gravity_scale;
  controller.set_live_settings(live);
  const StepReport r = sim.step();
  EXPECT_TRUE(r.ok()) << r.solve.summary();
  return displacement(sim);
}

TEST(InteractiveController, StiffnessAndGravityScalesAreExactForTheLinearLaw) {
  // Linear elasticity: K u = s_g f / s_k, so u scales with s_g / s_k exactly (to the solver's round-off).
  const Eigen::VectorXd u = static_displacement(1.0, 1.0);
  ASSERT_GT(u.norm(), 1e-6);
  EXPECT_LT((static_displacement(2.0, 1.0) - 0.5 * u).norm(), 1e-8 * u.norm());
  EXPECT_LT((static_displacement(1.0, 0.5) - 0.5 * u).norm(), 1e-8 * u.norm());
  EXPECT_LT((static_displacement(4.0, -2.0) + 0.5 * u).norm(), 1e-8 * u.norm()) << "gravity reversed";
  EXPECT_LT(static_displacement(1.0, 0.0).norm(), 1e-12) << "no gravity, no motion";
}

TEST(InteractiveController, UnchangedSettingsChangeNothing) {
  const auto b = beam("corotational", {{"type", "dynamic"}, {"time_step", 0.01}});
  Simulation a(b->scene, b->pre), c(b->scene, b->pre);
  InteractiveController controller(c);
  controller.set_live_settings(controller.live_settings());
  for (int s = 0; s < 5; ++s) {
    ASSERT_TRUE(a.step().ok());
    ASSERT_TRUE(c.step().ok());
  }
  EXPECT_EQ(a.q(), c.q());
  EXPECT_EQ(a.time(), c.time());
}

TEST(InteractiveController, ATimeStepChangeTakesEffectAtTheNextStep) {
  const auto b = beam("corotational", {{"type", "dynamic"}, {"time_step", 0.01}});
  const auto fine = beam("corotational", {{"type", "dynamic"}, {"time_step", 0.002}});
  Simulation sim(b->scene, b->pre), reference(fine->scene, fine->pre);
  for (int s = 0; s < 3; ++s)
    ASSERT_TRUE(sim.step().ok());
  EXPECT_DOUBLE_EQ(sim.time(), 0.03);
  InteractiveController controller(sim);
  LiveSettings live = controller.live_settings();
  EXPECT_EQ(live.time_step, 0.01) << "starts at the scene's";
  live.time_step = 0.002;
  controller.set_live_settings(live);
  // From the same state, the changed simulation and one built with h = 0.002 take the same step.
  reference.set_state(sim.q(), sim.velocity());
  ASSERT_TRUE(sim.step().ok());
  ASSERT_TRUE(reference.step().ok());
  EXPECT_DOUBLE_EQ(sim.time(), 0.032);
  EXPECT_LT((sim.q() - reference.q()).norm(), 1e-10 * sim.q().norm());
}

TEST(InteractiveController, NewtonIterationsIsTheSceneRealTimeMode) {
  // Live newton_iterations = 1 takes the same steps as a scene with max_iterations 1, start "previous" and
  // accept_iteration_cap.
  const auto live_scene = beam("corotational", {{"type", "dynamic"}, {"time_step", 0.01}});
  auto doc_scene =
      beam("corotational",
           {{"type", "dynamic"}, {"time_step", 0.01}, {"start", "previous"}, {"accept_iteration_cap", true}});
  doc_scene->scene.simulation.solver.max_iterations = 1;
  Simulation live(live_scene->scene, live_scene->pre), scene(doc_scene->scene, doc_scene->pre);
  InteractiveController controller(live);
  LiveSettings settings = controller.live_settings();
  settings.newton_iterations = 1;
  controller.set_live_settings(settings);
  for (int s = 0; s < 5; ++s) {
    const StepReport a = live.step(), b = scene.step();
    ASSERT_TRUE(a.ok()) << a.solve.summary();
    ASSERT_TRUE(b.ok()) << b.solve.summary();
    EXPECT_EQ(a.solve.iterations, 1);
  }
  EXPECT_EQ(live.q(), scene.q());
  settings.newton_iterations = 101;
  EXPECT_THROW(controller.set_live_settings(settings), InputError);
  EXPECT_EQ(live.newton_iteration_cap(), 1) << "a rejected change leaves the cap";
}

TEST(InteractiveController, ResetReturnsToTheStartAndRepeatsTheRun) {
  const auto b = beam("corotational", {{"type", "dynamic"}, {"time_step", 0.01}});
  Simulation sim(b->scene, b->pre);
  const Eigen::VectorXd start = sim.q();
  for (int s = 0; s < 4; ++s)
    ASSERT_TRUE(sim.step().ok());
  const Eigen::VectorXd after = sim.q();
  sim.reset();
  EXPECT_EQ(sim.q(), start);
  EXPECT_EQ(sim.velocity().norm(), 0.0);
  EXPECT_EQ(sim.time(), 0.0);
  EXPECT_EQ(sim.step_index(), 0);
  for (int s = 0; s < 4; ++s)
    ASSERT_TRUE(sim.step().ok());
  EXPECT_EQ(sim.q(), after) << "the same run again, bit for bit";
}

TEST(InteractiveController, MassDampingSwitchedOnMidRunEqualsDampingFromTheStart) {
  const auto plain = beam("linear", {{"type", "dynamic"}, {"time_step", 0.005}});
  const auto damped = beam("linear", {{"type", "dynamic"}, {"time_step", 0.005}, {"damping", {{"mass", 20.0}}}});
  Simulation live(plain->scene, plain->pre), scene(damped->scene, damped->pre), undamped(plain->scene, plain->pre);
  EXPECT_EQ(InteractiveController(scene).live_settings().mass_damping, 20.0);
  InteractiveController controller(live);
  LiveSettings settings = controller.live_settings();
  settings.mass_damping = 20.0;
  controller.set_live_settings(settings);
  double kinetic_live = 0.0, kinetic_undamped = 0.0;
  for (int s = 0; s < 40; ++s) {
    ASSERT_TRUE(live.step().ok());
    ASSERT_TRUE(scene.step().ok());
    ASSERT_TRUE(undamped.step().ok());
    if (s >= 20) {
      kinetic_live += live.kinetic_energy();
      kinetic_undamped += undamped.kinetic_energy();
    }
  }
  EXPECT_LT((live.q() - scene.q()).norm(), 1e-12 * live.q().norm());
  EXPECT_LT(kinetic_live, 0.5 * kinetic_undamped);
}

TEST(InteractiveController, OneGrabSpringIsReusedAndReleased) {
  const auto b = beam("corotational", {{"type", "static"}});
  Simulation sim_(b->scene, b->pre), hanging_(b->scene, b->pre);
  InteractiveController sim(sim_), hanging(hanging_);
  const Eigen::Vector3d tip(0.39, 0.05, 0.05);
  hanging.grab(tip, tip, 0.0); // a spring of stiffness 0: only measures the tip
  const StepReport first = hanging_.step();
  ASSERT_TRUE(first.ok()) << first.solve.summary(); // gravity alone
  const double sagged = hanging.grab_spring().point(hanging_.q()).z();
  EXPECT_LT(sagged, tip.z() - 1e-3);
  const std::size_t terms = sim_.total_energy().term_count();
  EXPECT_FALSE(sim.grabbing());
  sim.grab(tip, tip + Eigen::Vector3d(0.0, 0.0, 0.05), 2000.0);
  EXPECT_TRUE(sim.grabbing());
  EXPECT_EQ(sim_.total_energy().term_count(), terms + 1);
  ASSERT_TRUE(sim_.step().ok());
  const double pulled = sim.grab_spring().point(sim_.q()).z();
  EXPECT_GT(pulled, sagged + 1e-3) << "the tip follows the mouse up against gravity";

  sim.move_grab(tip + Eigen::Vector3d(0.0, 0.0, 0.1));
  ASSERT_TRUE(sim_.step().ok());
  EXPECT_GT(sim.grab_spring().point(sim_.q()).z(), pulled) << "a farther target pulls farther";

  const Eigen::Vector3d middle(0.2, 0.05, 0.05);
  sim.grab(middle, middle + Eigen::Vector3d(0.0, 0.05, 0.0), 2000.0);
  EXPECT_EQ(sim_.total_energy().term_count(), terms + 1) << "the second grab replaces the first spring";
  EXPECT_EQ(sim.grab_spring().target(), middle + Eigen::Vector3d(0.0, 0.05, 0.0));
  ASSERT_TRUE(sim_.step().ok());
  EXPECT_GT(sim.grab_spring().point(sim_.q()).y(), middle.y() + 1e-4);

  sim.release();
  EXPECT_FALSE(sim.grabbing());
  sim.move_grab(Eigen::Vector3d(9, 9, 9)); // ignored when not grabbing
  EXPECT_EQ(sim.grab_spring().target(), middle + Eigen::Vector3d(0.0, 0.05, 0.0));
  ASSERT_TRUE(sim_.step().ok());
  EXPECT_LT((sim_.q() - hanging_.q()).norm(), 1e-6 * displacement(hanging_).norm()) << "released: gravity alone";
  sim.set_grab_stiffness(10.0);
  EXPECT_EQ(sim.grab_spring().stiffness(), 10.0);
}

TEST(InteractiveController, BadValuesAreInputErrors) {
  const auto b = beam("corotational", {{"type", "dynamic"}});
  Simulation simulation(b->scene, b->pre);
  InteractiveController sim(simulation);
  const auto message = [&](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto with = [&](auto change) {
    LiveSettings s = sim.live_settings();
    change(s);
    return message([&] { sim.set_live_settings(s); });
  };
  EXPECT_EQ(with([](LiveSettings& s) { s.time_step = 0.0; }), "time step = 0: must be finite and > 0 s");
  EXPECT_EQ(with([](LiveSettings& s) { s.mass_damping = -1.0; }), "mass damping = -1: must be finite and >= 0 (1/s)");
  EXPECT_EQ(with([](LiveSettings& s) { s.gravity_scale = NAN; }), "gravity scale = nan: must be finite");
  EXPECT_EQ(with([](LiveSettings& s) { s.stiffness_scale = 0.0; }), "stiffness scale = 0: must be finite and > 0");
  EXPECT_EQ(sim.live_settings().time_step, 0.01) << "a rejected change leaves the settings";
  EXPECT_EQ(message([&] { sim.grab(Eigen::Vector3d(0.3, 0.05, 0.05), Eigen::Vector3d::Zero(), -1.0); }),
            "drag stiffness = -1: must be finite and >= 0 N/m");
  EXPECT_NE(message([&] { sim.grab(Eigen::Vector3d(5, 5, 5), Eigen::Vector3d::Zero(), 1.0); }).find("grabbed point"),
            std::string::npos);
  EXPECT_FALSE(sim.grabbing());

  // A valid value before a bad one is not applied either: the settings change all together or not at all.
  LiveSettings mixed = sim.live_settings();
  mixed.time_step = 0.005;
  mixed.stiffness_scale = -2.0;
  EXPECT_EQ(message([&] { sim.set_live_settings(mixed); }), "stiffness scale = -2: must be finite and > 0");
  EXPECT_EQ(simulation.time_step(), 0.01);
  EXPECT_EQ(simulation.stiffness_scale(), 1.0);

  // The Simulation's own hooks check what they are given.
  EXPECT_EQ(message([&] { simulation.set_time_step(std::numeric_limits<double>::infinity()); }),
            "time step = inf: must be finite and > 0 s");
  EXPECT_EQ(message([&] { simulation.set_mass_damping(NAN); }), "mass damping = nan: must be finite and >= 0 (1/s)");
  EXPECT_EQ(message([&] { simulation.set_newton_iteration_cap(-1); }),
            "Newton iterations per step = -1: must be 0 (as the scene says) to 100");
  EXPECT_EQ(message([&] { simulation.set_stiffness_scale(0.0); }), "stiffness scale = 0: must be finite and > 0");
  EXPECT_EQ(message([&] { simulation.set_gravity_scale(-INFINITY); }), "gravity scale = -inf: must be finite");
  EXPECT_EQ(simulation.time_step(), 0.01);
  EXPECT_EQ(simulation.newton_iteration_cap(), 0);
}

} // namespace
} // namespace framesim::simulation
