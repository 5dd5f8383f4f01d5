// Several bodies in one solve (simulation::World): a cube dropped onto a block resting on the ground never enters it
// (every collision point of each body checked against the other's deformed surface at every step), comes to rest
// on it with its weight carried; world files report bad input by key.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include <nlohmann/json.hpp>

#include "framesim/geometry/winding_number.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/world_scene.hpp"
#include "framesim/simulation/world.hpp"
#include "scenefile/scene_test_util.hpp"
#include "support/finite_difference.hpp"
#include "support/mesh_measures.hpp"

namespace framesim::simulation {
namespace {

nlohmann::json box_body(const std::string& name, const Eigen::Vector3d& min, const Eigen::Vector3d& max, double E) {
  return {{"name", name},
          {"grid",
           {{"voxel_size", 0.01},
            {"bounds", {{"min", {min.x(), min.y(), min.z()}}, {"max", {max.x(), max.y(), max.z()}}}}}},
          {"materials", {{{"name", "m"}, {"E", E}, {"nu", 0.3}, {"rho", 1000}}}},
          {"shapes",
           {{{"type", "box"},
             {"min", {min.x(), min.y(), min.z()}},
             {"max", {max.x(), max.y(), max.z()}},
             {"material", "m"}}}},
          {"frames", {{"count", 4}}},
          {"model", {{"frame_type", "affine"}}},
          {"loads", {{{"type", "gravity"}, {"acceleration", {0, 0, -9.81}}}}}};
}

/// A 0.1 × 0.1 × 0.04 m base 0.5 mm above the ground and a 6 cm cube 1 cm above it.
nlohmann::json two_blocks(int steps) {
  return {{"bodies",
           {box_body("base", {0, 0, 0.0005}, {0.1, 0.1, 0.0405}, 1e5),
            box_body("cube", {0.02, 0.02, 0.0505}, {0.08, 0.08, 0.1105}, 1e6)}},
          {"contact",
           {{"friction", 0.5},
            {"dhat", 2e-4},
            {"obstacles", {{{"type", "plane"}, {"name", "ground"}, {"normal", {0, 0, 1}}}}}}},
          {"analysis", {{"type", "dynamic"}, {"steps", steps}, {"time_step", 0.005}}}};
}

struct Built {
  scenefile::WorldScene scene;
  std::vector<std::unique_ptr<model::Precomputation>> pre;
  std::unique_ptr<World> world;
};

std::unique_ptr<Built> build(const nlohmann::json& doc) {
  auto b = std::make_unique<Built>();
  b->scene = scenefile::parse_world(doc.dump(), "world_test.json");
  std::vector<const model::Precomputation*> pointers;
  for (const scenefile::Scene& body : b->scene.bodies) {
    b->pre.push_back(std::make_unique<model::Precomputation>(pipeline::precompute(body)));
    pointers.push_back(b->pre.back().get());
  }
  b->world = std::make_unique<World>(b->scene, pointers);
  return b;
}

/// Body b's deformed collision surface (points and triangles) at the world's state.
geometry::TriangleMesh deformed_surface(const World& world, std::size_t b) {
  const contact::ContactSurface& s = world.body_contact()->surfaces()[b];
  geometry::TriangleMesh mesh;
  mesh.vertices = s.points.map.points(world.body(b).q());
  mesh.triangles = s.triangles;
  return mesh;
}

TEST(World, ACubeDroppedOnABlockNeverEntersItAndComesToRestOnIt) {
  const int steps = 70;
  const auto b = build(two_blocks(steps));
  World& world = *b->world;
  ASSERT_EQ(world.body_count(), 2u);
  ASSERT_NE(world.body_contact(), nullptr);
  bool touched = false;
  for (int s = 0; s < steps; ++s) {
    const WorldStepReport r = world.step();
    ASSERT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
    EXPECT_GT(r.min_body_distance, 0.0) << "step " << r.step;
    touched = touched || std::isfinite(r.min_body_distance);
    for (const StepReport& body : r.bodies)
      ASSERT_GT(body.min_contact_distance, 0.0) << "step " << r.step; // both above the ground
    // No collision point of either body inside the other's closed deformed surface (winding number < ½).
    for (std::size_t a = 0; a < 2; ++a) {
      const geometry::TriangleMesh other = deformed_surface(world, 1 - a);
      const std::vector<Eigen::Vector3d> points = deformed_surface(world, a).vertices;
      const std::vector<double> w = testing::winding_numbers(other, points);
      for (std::size_t p = 0; p < w.size(); ++p)
        ASSERT_LT(w[p], 0.5) << "step " << r.step << ": point " << p << " of body " << a << " is inside the other";
    }
  }
  EXPECT_TRUE(touched);
  // At rest: the cube's weight (0.216 kg) carried by the base, the ground carrying both (0.616 kg).
  const contact::BodyContactEnergy::Forces between = world.body_contact()->forces(world.q());
  const double cube = 0.06 * 0.06 * 0.06 * 1000 * 9.81, base = 0.1 * 0.1 * 0.04 * 1000 * 9.81;
  EXPECT_NEAR(between.totals[1].z(), cube, 0.02 * cube);
  EXPECT_NEAR(between.totals[0].z(), -cube, 0.02 * cube);
  EXPECT_NEAR(world.body(0).contact_forces().total_normal.z(), cube + base, 0.02 * (cube + base));
  EXPECT_LT(world.body(1).kinetic_energy(), 1e-4);
}

// The same drop with the cube one rigid frame (its 6 coordinates stacked after the base's DOFs): it never enters the
// base, stays rigid, and comes to rest on it carrying its weight.
TEST(World, ARigidCubeDroppedOnABlockComesToRestOnIt) {
  const int steps = 70;
  nlohmann::json doc = two_blocks(steps);
  doc["bodies"][1]["frames"] = {{"count", 0},
                                {"user",
                                 {{{"name", "cube"},
                                   {"type", "rigid"},
                                   {"region", {{"min", {0.02, 0.02, 0.0505}}, {"max", {0.08, 0.08, 0.1105}}}}}}}};
  doc["bodies"][1]["elasticity"] = {{"law", "stable_neo_hookean"}};
  const auto b = build(doc);
  World& world = *b->world;
  EXPECT_EQ(world.body(1).free_dof_count(), 6);
  for (int s = 0; s < steps; ++s) {
    const WorldStepReport r = world.step();
    ASSERT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
    EXPECT_GT(r.min_body_distance, 0.0) << "step " << r.step;
  }
  Eigen::Matrix3d A;
  for (int r = 0; r < 3; ++r)
    A.row(r) = world.body(1).q().segment<3>(3 + 3 * r).transpose();
  EXPECT_LT((A * A.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const contact::BodyContactEnergy::Forces between = world.body_contact()->forces(world.q());
  const double cube = 0.06 * 0.06 * 0.06 * 1000 * 9.81;
  EXPECT_NEAR(between.totals[1].z(), cube, 0.02 * cube);
  EXPECT_LT(world.body(1).kinetic_energy(), 1e-4);
}

TEST(World, FrictionBetweenBodiesMatchesFiniteDifferencesAndStopsTheCube) {
  const auto b = build(two_blocks(40));
  World& world = *b->world;
  ASSERT_NE(world.body_friction(), nullptr);
  for (int s = 0; s < 40; ++s)
    ASSERT_TRUE(world.step().ok());
  const contact::BodyFrictionEnergy& friction = *world.body_friction();
  ASSERT_GT(friction.lagged_pairs(), 10u);
  // The cube has stopped on the base: with friction nothing keeps sliding (frictionless, the sideways push of the
  // landing keeps it going at 1.5 cm/s: kinetic energy 2.5e-5 J).
  EXPECT_LT(world.body(1).kinetic_energy(), 1e-7);
  // Derivatives at a state slid sideways by a few ε_u (both branches of f₀ among the pairs). h = 1e-8 on DOFs of
  // order 0.1 and energies of 1e-7 J: round-off about 1e-8 relative, truncation 1e-16.
  Eigen::VectorXd q = world.q();
  const Eigen::Index cube = world.dof_offset(1);
  for (int frame = 0; frame < 4; ++frame)
    q[cube + 12 * frame] += 3e-6 * (1 + frame);
  const auto value = [&](const Eigen::VectorXd& x) { return friction.value(x); };
  const auto gradient = [&](const Eigen::VectorXd& x) { return friction.gradient(x); };
  const Eigen::VectorXd g = friction.gradient(q);
  ASSERT_GT(g.norm(), 0.0);
  EXPECT_LT(testing::relative_error(g, testing::finite_difference_gradient(value, q, 1e-8)), 1e-5);
  const Eigen::MatrixXd H = Eigen::MatrixXd(friction.hessian(q));
  EXPECT_LT(testing::relative_error(H, testing::finite_difference_jacobian(gradient, q, 1e-8)), 1e-4);
  // Action and reaction: the friction forces on the two bodies cancel.
  const std::vector<Eigen::Vector3d> totals = friction.totals(q);
  EXPECT_LT((totals[0] + totals[1]).norm(), 1e-9 * totals[1].norm() + 1e-15);
  EXPECT_GT(totals[1].norm(), 0.0);
}

TEST(World, FrictionIsGivenPerPairOfBodies) {
  // The pair listed frictionless: the cube keeps sliding on the base after landing (the ground's μ = 0.5 stays).
  nlohmann::json doc = two_blocks(40);
  doc["contact"]["body_friction"] = {{{"bodies", {"cube", "base"}}, {"friction", 0.0}}};
  const auto frictionless = build(doc);
  EXPECT_EQ(frictionless->world->body_friction(), nullptr);
  for (int s = 0; s < 40; ++s)
    ASSERT_TRUE(frictionless->world->step().ok());
  EXPECT_GT(frictionless->world->body(1).kinetic_energy(), 1e-6);
  // Listed with μ = 0.8 while the default (/contact/friction) is 0: that pair rubs with 0.8.
  doc["contact"]["friction"] = 0.0;
  doc["contact"]["body_friction"] = {{{"bodies", {"base", "cube"}}, {"friction", 0.8}}};
  const auto rough = build(doc);
  ASSERT_NE(rough->world->body_friction(), nullptr);
  EXPECT_EQ(rough->world->body_friction()->friction(0, 1), 0.8);
  EXPECT_EQ(rough->world->body_friction()->friction(1, 0), 0.8);
  EXPECT_EQ(rough->world->body_friction()->friction(1, 1), 0.0);
  for (int s = 0; s < 40; ++s)
    ASSERT_TRUE(rough->world->step().ok());
  EXPECT_GT(rough->world->body_friction()->lagged_pairs(), 10u);
  EXPECT_LT(rough->world->body(1).kinetic_energy(), 1e-7);
}

TEST(World, BodyPairFrictionErrorsNameTheEntry) {
  const auto error = [](const nlohmann::json& list) {
    nlohmann::json doc = two_blocks(1);
    doc["contact"]["body_friction"] = list;
    try {
      (void)build(doc);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error({{{"bodies", {"cube", "lid"}}, {"friction", 0.3}}})
                .find("/contact/body_friction/0: no body is named \"lid\" (bodies: base, cube)"),
            std::string::npos)
      << error({{{"bodies", {"cube", "lid"}}, {"friction", 0.3}}});
  const std::string twice =
      error({{{"bodies", {"cube", "base"}}, {"friction", 0.3}}, {{"bodies", {"base", "cube"}}, {"friction", 0.4}}});
  EXPECT_NE(twice.find("/contact/body_friction/1: the pair \"base\", \"cube\" is already given at"), std::string::npos)
      << twice;
  EXPECT_NE(error({{{"bodies", {"cube", "cube"}}, {"friction", 0.3}}}).find("name two different bodies"),
            std::string::npos);
  EXPECT_NE(error({{{"bodies", {"cube"}}, {"friction", 0.3}}}).find("expected the names of two bodies"),
            std::string::npos);
  EXPECT_NE(error({{{"bodies", {"cube", "base"}}, {"friction", -1}}}).find("friction coefficient must be >= 0"),
            std::string::npos);
  EXPECT_NE(error({{{"bodies", {"cube", "base"}}, {"mu", 0.3}}}).find("unknown key"), std::string::npos);
}

TEST(World, BadWorldFilesAreReportedByKey) {
  using testing::scene_error;
  const auto error = [](const nlohmann::json& doc) -> std::string {
    try {
      (void)scenefile::parse_world(doc.dump(), "world.json");
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "accepted: " << doc.dump();
    return {};
  };
  nlohmann::json doc = two_blocks(1);
  doc["bodies"] = nlohmann::json::array();
  EXPECT_HAS(error(doc), "/bodies");
  doc = two_blocks(1);
  doc["bodies"][1]["name"] = "base";
  EXPECT_HAS(error(doc), "duplicate body name \"base\"");
  doc = two_blocks(1);
  doc["bodies"][0]["analysis"] = {{"type", "static"}};
  EXPECT_HAS(error(doc), "/bodies/0/analysis");
  doc = two_blocks(1);
  doc["bodies"][1]["grid"]["voxel_size"] = -1;
  EXPECT_HAS(error(doc), "/bodies/1");
  doc = two_blocks(1);
  doc["bodies"][0] = {{"name", "base"}, {"scene", "no_such_file.json"}};
  EXPECT_HAS(error(doc), "no_such_file.json");
  doc = two_blocks(1);
  doc["contact"]["between_bodies"] = "yes";
  EXPECT_HAS(error(doc), "/contact/between_bodies");
  doc = two_blocks(1);
  doc["contact"]["edge_edge"] = 3;
  EXPECT_HAS(error(doc), "/contact/edge_edge");
}

TEST(World, TheEdgeEdgeBarrierIsOffUnlessAsked) {
  EXPECT_FALSE(build(two_blocks(1))->world->body_contact()->edge_edge());
  nlohmann::json doc = two_blocks(1);
  doc["contact"]["edge_edge"] = true;
  doc["contact"]["body_friction"] = 0.3; // world-only keys beside the obstacles
  const auto b = build(doc);
  ASSERT_TRUE(b->world->body_contact()->edge_edge());
  EXPECT_TRUE(b->world->step().ok()); // apart: nothing active yet
}

TEST(World, BodiesStartingInsideEachOtherAreAnInputError) {
  nlohmann::json doc = two_blocks(1);
  doc["bodies"][1] = box_body("cube", {0.02, 0.02, 0.0305}, {0.08, 0.08, 0.0905}, 1e6); // 1 cm into the base
  try {
    (void)build(doc);
    ADD_FAILURE() << "overlapping bodies were accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "starts inside body");
  }
}

} // namespace
} // namespace framesim::simulation
