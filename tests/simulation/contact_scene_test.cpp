// Contact in whole scenes: a block dropped on the ground comes to rest on it without any collision point going
// below it and without the mechanical energy ever increasing; a block on a slope sticks below tan θ = μ and slides
// above it with Coulomb's acceleration; bad /contact input is reported by key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "framesim/energy/linear_energy.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/interactive_controller.hpp"
#include "framesim/simulation/simulation.hpp"
#include "scenefile/scene_test_util.hpp"
#include "simulation/contact_test_scenes.hpp"
#include "support/built_scene.hpp"
#include "support/paths.hpp"

namespace framesim::simulation {
namespace {

using testing::Built;

std::unique_ptr<Built> build(const nlohmann::json& doc) {
  return testing::build(doc, "contact_scene_test.json");
}

/// A 0.1 × 0.1 × 0.04 m block (voxel 0.02 m, 4 affine frames) with its bottom `gap` above the ground z = 0, under
/// gravity `g`, with friction `mu`.
nlohmann::json block_scene(double gap, const Eigen::Vector3d& g, double mu, int steps, double h) {
  nlohmann::json doc = {
      {"grid", {{"voxel_size", 0.02}, {"bounds", {{"min", {0, 0, gap}}, {"max", {0.1, 0.1, gap + 0.04}}}}}},
      {"materials", {{{"name", "rubber"}, {"E", 1e6}, {"nu", 0.3}, {"rho", 1000}}}},
      {"shapes", {{{"type", "box"}, {"min", {0, 0, gap}}, {"max", {0.1, 0.1, gap + 0.04}}, {"material", "rubber"}}}},
      {"frames", {{"count", 4}}},
      {"model", {{"frame_type", "affine"}}},
      {"loads", {{{"type", "gravity"}, {"acceleration", {g.x(), g.y(), g.z()}}}}},
      {"contact",
       {{"friction", mu},
        {"dhat", 1e-3},
        {"obstacles", {{{"type", "plane"}, {"name", "ground"}, {"normal", {0, 0, 1}}}}}}},
      {"analysis", {{"type", "dynamic"}, {"steps", steps}, {"time_step", h}}},
  };
  return doc;
}

/// Kinetic + elastic + load potentials + the barrier's stored energy at the simulation's state (J).
double mechanical_energy(const Simulation& sim) {
  return sim.kinetic_energy() + sim.elastic().value(sim.q()) + sim.contact()->barrier_energy(sim.q()) +
         sim.load_energy(sim.q());
}

/// Mean x displacement of the collision points (the block's sliding), metres.
double mean_x_displacement(const Simulation& sim) {
  const kinematics::LinearMap& map = sim.contact()->points().map;
  const std::vector<Eigen::Vector3d> x = map.points(sim.q());
  double sum = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p)
    sum += x[p].x() - map.rest_position(p).x();
  return sum / static_cast<double>(x.size());
}

TEST(ContactScene, ADroppedBlockComesToRestOnTheGroundAndNeverGoesBelowIt) {
  const auto b = build(block_scene(0.01, {0, 0, -9.81}, 0.5, 80, 0.005));
  Simulation sim(b->scene, b->pre);
  ASSERT_NE(sim.contact(), nullptr);
  double previous = mechanical_energy(sim);
  const double start = previous;
  bool touched = false;
  for (int s = 0; s < 80; ++s) {
    const StepReport r = sim.step();
    ASSERT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
    // Every collision point strictly above the ground at every step (the barrier's guarantee, no tolerance).
    ASSERT_GT(r.min_contact_distance, 0.0) << "step " << r.step;
    touched = touched || r.min_contact_distance < 1e-3;
    // Implicit Euler with a conservative barrier and dissipative friction: never more energy than before, up to
    // Newton's tolerance on a J-scale total (the drop releases 0.04 J; the start is the zero of the potentials).
    const double e = mechanical_energy(sim);
    EXPECT_LE(e, previous + 1e-9 * std::max(std::abs(start), std::abs(e))) << "step " << r.step << ": " << e - previous;
    previous = e;
  }
  EXPECT_TRUE(touched);
  // At rest: no motion left, and the ground carries the weight (0.4 kg · 9.81 m/s²).
  EXPECT_LT(sim.kinetic_energy(), 1e-8);
  const contact::ContactForces f = sim.contact_forces();
  const double weight = 0.1 * 0.1 * 0.04 * 1000 * 9.81;
  EXPECT_NEAR(f.total_normal.z(), weight, 1e-3 * weight);
  EXPECT_NEAR(f.on_obstacle[0].z(), -weight, 1e-3 * weight);
  EXPECT_LT(sim.contact()->min_distance(sim.q()), 1e-3); // resting inside the barrier's reach d̂
}

/// The block's slide over 0.3 s down a slope of angle atan(`slope`), the slope made by tilting gravity: the normal
/// part m g cos θ is a force on the block's mass, the tangential part a gravity load that is switched on (gravity
/// scale 1) once the block has settled on the flat ground, so sliding starts from rest in full contact.
double slide(double slope, double mu) {
  const double theta = std::atan(slope);
  const double g = 9.81;
  const double mass = 0.1 * 0.1 * 0.04 * 1000;
  nlohmann::json doc = block_scene(2e-4, {g * std::sin(theta), 0, 0}, mu, 100, 0.005);
  doc["loads"].push_back({{"type", "force"},
                          {"region", {{"min", {0, 0, 0}}, {"max", {0.1, 0.1, 0.1}}}},
                          {"force", {0, 0, -mass * g * std::cos(theta)}},
                          {"distribute", "mass"}});
  const auto b = build(doc);
  Simulation sim(b->scene, b->pre);
  InteractiveController controller(sim);
  LiveSettings live = controller.live_settings();
  live.gravity_scale = 0.0;
  live.mass_damping = 50.0;
  controller.set_live_settings(live);
  for (int s = 0; s < 40; ++s)
    EXPECT_TRUE(sim.step().ok());
  EXPECT_LT(sim.kinetic_energy(), 1e-9);
  const double settled = mean_x_displacement(sim);
  live.gravity_scale = 1.0;
  live.mass_damping = 0.0;
  controller.set_live_settings(live);
  for (int s = 0; s < 60; ++s) {
    const StepReport r = sim.step();
    EXPECT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
    EXPECT_GT(r.min_contact_distance, 0.0);
    if (!r.ok())
      break;
  }
  return mean_x_displacement(sim) - settled;
}

TEST(ContactScene, ABlockOnASlopeSticksBelowTheFrictionAngleAndSlidesAboveIt) {
  const double mu = 0.5;
  const double T = 0.3, g = 9.81;
  // tan θ = 0.4 < μ: static friction holds it. The smoothed law lets it creep by less than ε_u (1e-5 m) per step:
  // at most 6e-4 m over 60 steps, against the 16 cm a frictionless block would slide.
  const double stuck = slide(0.4, mu);
  EXPECT_LT(std::abs(stuck), 6e-4);
  // tan θ = 0.6 > μ: it slides with a = g (sin θ − μ cos θ), x = ½ a T². Implicit Euler's x_n = ½ a h² n(n+1)
  // is 1.7% longer at n = 60; 4% covers that and the lag of the friction force.
  const double theta = std::atan(0.6);
  const double a = g * (std::sin(theta) - mu * std::cos(theta));
  const double sliding = slide(0.6, mu);
  EXPECT_NEAR(sliding, 0.5 * a * T * T, 0.04 * 0.5 * a * T * T);
  EXPECT_GT(sliding, 50 * std::abs(stuck));
  std::printf("slope 0.4: %.3g m; slope 0.6: %.5g m against Coulomb's %.5g m\n", stuck, sliding, 0.5 * a * T * T);
}

TEST(ContactScene, AKinematicSphereIsFollowedInSubStepsAndItsReactionGrowsWithDepth) {
  // 0.5 mm per load step, ten times the barrier's reach d̂: the sphere would jump into the block, so each step
  // follows its motion in sub-steps.
  const auto b = build(testing::pressed_block(0.01, 10, "frames", 2e-3, 4));
  Simulation sim(b->scene, b->pre);
  double previous = 0.0;
  int substeps = 0;
  for (int s = 0; s < 4; ++s) {
    const StepReport r = sim.step();
    ASSERT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
    ASSERT_GT(r.min_contact_distance, 0.0);
    substeps = std::max(substeps, r.contact_substeps);
    const double force = sim.contact_forces().on_obstacle[0].z(); // the block pushes the sphere up
    EXPECT_GT(force, previous) << "step " << r.step;
    previous = force;
  }
  EXPECT_GT(substeps, 1);
}

TEST(ContactScene, AMeshObstacleHoldsTheBlockLikeTheAnalyticBox) {
  // A 0.3 × 0.3 × 0.1 m slab written as an OBJ and read as a mesh obstacle (its signed distance grid), against the
  // same slab as an analytic box: the block rests on both at the same height.
  const auto dir = testing::fresh_temp_dir();
  {
    std::ofstream obj(dir / "slab.obj");
    const double lo[3] = {-0.1, -0.1, -0.1}, hi[3] = {0.2, 0.2, 0.0};
    for (int k = 0; k < 8; ++k)
      obj << "v " << ((k & 1) ? hi[0] : lo[0]) << ' ' << ((k & 2) ? hi[1] : lo[1]) << ' ' << ((k & 4) ? hi[2] : lo[2])
          << '\n';
    // Outward counter-clockwise faces of the cube with vertex k = x + 2y + 4z (1-based in OBJ).
    obj << "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\n"
           "f 2 8 6\n";
  }
  double rest_height[2] = {0.0, 0.0};
  for (int mesh = 0; mesh < 2; ++mesh) {
    nlohmann::json doc = block_scene(0.002, {0, 0, -9.81}, 0.5, 40, 0.005);
    doc["analysis"]["damping"] = {{"mass", 20.0}};
    if (mesh == 1)
      doc["contact"]["obstacles"][0] = {
          {"type", "mesh"}, {"name", "slab"}, {"file", (dir / "slab.obj").string()}, {"cell", 0.01}};
    else
      doc["contact"]["obstacles"][0] = {
          {"type", "box"}, {"name", "slab"}, {"centre", {0.05, 0.05, -0.05}}, {"size", {0.3, 0.3, 0.1}}};
    const auto b = build(doc);
    Simulation sim(b->scene, b->pre);
    for (int s = 0; s < 40; ++s) {
      const StepReport r = sim.step();
      ASSERT_TRUE(r.ok()) << (mesh ? "mesh" : "box") << " step " << r.step << ": " << r.solve.summary();
      ASSERT_GT(r.min_contact_distance, 0.0);
    }
    const std::vector<Eigen::Vector3d> x = sim.contact()->points().map.points(sim.q());
    double lowest = 1.0;
    for (const Eigen::Vector3d& p : x)
      lowest = std::min(lowest, p.z());
    rest_height[mesh] = lowest;
    EXPECT_GT(lowest, 0.0);
    EXPECT_LT(lowest, 1e-3); // on the slab's top, within d̂
  }
  // The grid's tricubic interpolant of the flat top is exact (a linear field), so both rest alike.
  EXPECT_NEAR(rest_height[1], rest_height[0], 2e-5);
}

TEST(ContactScene, BadContactInputIsReportedByKey) {
  using testing::scene_error;
  nlohmann::json doc = block_scene(0.01, {0, 0, -9.81}, 0.5, 1, 0.01);
  doc["contact"]["obstacles"][0]["radius"] = 1.0;
  EXPECT_HAS(scene_error(doc), "/contact/obstacles/0");
  doc = block_scene(0.01, {0, 0, -9.81}, 0.5, 1, 0.01);
  doc["contact"]["obstacles"] = {{{"type", "sphere"}, {"centre", {0, 0, 0}}, {"radius", -1}}};
  EXPECT_HAS(scene_error(doc), "/contact/obstacles/0/radius");
  doc["contact"]["obstacles"] = nlohmann::json::array();
  EXPECT_HAS(scene_error(doc), "at least one obstacle");
  doc = block_scene(0.01, {0, 0, -9.81}, -0.5, 1, 0.01);
  EXPECT_HAS(scene_error(doc), "/contact/friction");
  doc = block_scene(0.01, {0, 0, -9.81}, 0.5, 1, 0.01);
  doc["contact"]["dhat"] = 0.0;
  EXPECT_HAS(scene_error(doc), "/contact/dhat");
  doc = block_scene(0.01, {0, 0, -9.81}, 0.5, 1, 0.01);
  doc["contact"]["obstacles"][0]["type"] = "cylinder";
  EXPECT_HAS(scene_error(doc), "/contact/obstacles/0/type");
  doc = block_scene(0.01, {0, 0, -9.81}, 0.5, 1, 0.01);
  doc["contact"]["obstacles"][0]["normal"] = {0, 0, 0};
  EXPECT_HAS(scene_error(doc), "/contact/obstacles/0/normal");
  doc = block_scene(0.01, {0, 0, -9.81}, 0.5, 1, 0.01);
  doc["contact"]["points"] = {{"source", "boundary"}, {"subdivision", 9}};
  EXPECT_HAS(scene_error(doc), "/contact/points/subdivision");
}

TEST(ContactScene, AnObjectStartingInsideAnObstacleIsAnInputError) {
  // The ground at z = 0.02 cuts the block resting on z in [0.01, 0.05].
  nlohmann::json doc = block_scene(0.01, {0, 0, -9.81}, 0.5, 1, 0.01);
  doc["contact"]["obstacles"][0]["point"] = {0, 0, 0.02};
  const auto b = build(doc);
  try {
    Simulation sim(b->scene, b->pre);
    ADD_FAILURE() << "a body inside the ground was accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "/contact/obstacles/0");
    EXPECT_HAS(e.what(), "starts inside obstacle \"ground\"");
  }
}

} // namespace
} // namespace framesim::simulation
