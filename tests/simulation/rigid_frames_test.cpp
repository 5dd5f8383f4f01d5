// Rigid frames and affine frames of a quadratic model in whole simulations: a global rigid motion of a rigid-only
// model moves every point exactly and costs no energy, a mixed model's energy is invariant under it, free fall is
// the exact implicit Euler sequence, a stiff component found in the material moves rigidly under load, and the
// scene errors.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include <nlohmann/json.hpp>

#include "framesim/contact/obstacle_contact_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/kinematics/rigid_transform.hpp"
#include "framesim/simulation/simulation.hpp"
#include "scenefile/scene_test_util.hpp"
#include "support/built_scene.hpp"

namespace framesim {
namespace {

using placement::FrameMotion;

/// A 1 × 0.4 × 0.4 m bar of 0.1 m voxels with `frames`, under the stable neo-Hookean law.
nlohmann::json bar(nlohmann::json frames, const std::string& frame_type = "quadratic") {
  nlohmann::json j = nlohmann::json::parse(R"({
    "grid": { "voxel_size": 0.1, "bounds": { "min": [0, 0, 0], "max": [1, 0.4, 0.4] } },
    "materials": [ { "name": "soft", "E": 1e4, "nu": 0.3, "rho": 1000 }, { "name": "stiff", "E": 1e8, "nu": 0.3, "rho": 1000 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0], "max": [1, 0.4, 0.4], "material": "soft" } ],
    "elasticity": { "law": "stable_neo_hookean", "relaxation": false }
  })");
  j["frames"] = std::move(frames);
  j["model"] = {{"frame_type", frame_type}};
  return j;
}

/// q with every frame moved by x ↦ R x + b: t_i ← R t_i + b, Q_i ← R Q_i.
Eigen::VectorXd moved(const Eigen::VectorXd& q, kinematics::FrameType type, const Eigen::Matrix3d& R,
                      const Eigen::Vector3d& b) {
  const int n = kinematics::dof_count(type);
  const int M = kinematics::monomial_count(type);
  Eigen::VectorXd out = q;
  for (Eigen::Index f = 0; f < q.size() / n; ++f) {
    const Eigen::Index o = f * n;
    out.segment<3>(o) = R * q.segment<3>(o) + b;
    for (int c = 0; c < M; ++c) {
      Eigen::Vector3d column;
      for (int r = 0; r < 3; ++r)
        column[r] = q[o + 3 + r * M + c];
      column = R * column;
      for (int r = 0; r < 3; ++r)
        out[o + 3 + r * M + c] = column[r];
    }
  }
  return out;
}

TEST(RigidFrames, ARigidMotionOfARigidOnlyModelIsExactAndCostsNoEnergy) {
  const nlohmann::json frames = {{"count", 0},
                                 {"user",
                                  {{{"point", {0.15, 0.2, 0.2}}, {"type", "rigid"}},
                                   {{"point", {0.55, 0.2, 0.2}}, {"type", "rigid"}},
                                   {{"point", {0.85, 0.1, 0.3}}, {"type", "rigid"}}}}};
  for (const std::string type : {"affine", "quadratic"}) {
    SCOPED_TRACE(type);
    const auto built = testing::build(bar(frames, type), "bar.json");
    const simulation::Simulation sim(built->scene, built->pre);
    ASSERT_EQ(sim.model().frame_motions().size(), 3u);
    EXPECT_EQ(sim.free_dof_count(), 18);
    const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(Eigen::Vector3d(0.4, -1.9, 0.7));
    const Eigen::Vector3d b(0.3, -2.0, 1.1);
    const Eigen::VectorXd q = moved(sim.q(), sim.model().frame_type(), R, b);
    // Through the solve coordinates and back: still that motion.
    const Eigen::VectorXd round_trip = sim.reduced_objective().to_full(sim.reduced_objective().to_reduced(q));
    EXPECT_LT((round_trip - q).cwiseAbs().maxCoeff(), 1e-12);
    std::vector<kinematics::PointInfluences> points;
    for (std::int64_t v = 0; v < built->pre.material.grid.voxel_count(); ++v)
      if (built->pre.material.inside[static_cast<std::size_t>(v)] != 0)
        points.push_back(sim.model().voxel_influences(v));
    const kinematics::LinearMap map(sim.model().frame_type(), sim.model().rest_positions(), points);
    const std::vector<Eigen::Vector3d> x = map.points(q);
    const std::vector<Eigen::Matrix3d> F = map.deformation_gradients(q);
    for (std::size_t p = 0; p < points.size(); ++p) {
      EXPECT_LT((x[p] - (R * points[p].rest_position + b)).norm(), 1e-12);
      EXPECT_LT((F[p] - R).norm(), 1e-12);
    }
    // Zero to the rounding of the law's own rest value: the stable neo-Hookean ψ(I) is a difference of O(μ) terms,
    // so |E| ~ ε·μ·V (V = 0.16 m³, μ ≈ 3.8 kPa: 1e-13 J); a strain of 1e-6 would cost 1e-9 J.
    EXPECT_LT(std::abs(sim.elastic().value(q)), 1e-12);
    EXPECT_LT(std::abs(sim.elastic().value(sim.q())), 1e-12);
  }
}

// Rigid, affine and quadratic frames in one model: at a random admissible state, the elastic energy (a
// rotation-invariant law) does not change under a global rigid motion, and the reduced gradient is the full one
// turned with it.
TEST(RigidFrames, AMixedModelIsInvariantUnderAGlobalRigidMotion) {
  const nlohmann::json frames = {
      {"count", 3},
      {"user", {{{"point", {0.15, 0.2, 0.2}}, {"type", "rigid"}}, {{"point", {0.85, 0.2, 0.2}}, {"type", "affine"}}}}};
  const auto built = testing::build(bar(frames), "bar.json");
  const simulation::Simulation sim(built->scene, built->pre);
  const std::vector<FrameMotion> motions = sim.model().frame_motions();
  ASSERT_EQ(motions.size(), 5u);
  EXPECT_EQ(motions[0], FrameMotion::RIGID);
  EXPECT_EQ(motions[1], FrameMotion::AFFINE);
  EXPECT_EQ(sim.free_dof_count(), 6 + 12 + 3 * 30);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal;
  const energy::ReducedObjective& reduced = sim.reduced_objective();
  Eigen::VectorXd z = reduced.to_reduced(sim.q());
  for (Eigen::Index i = 0; i < z.size(); ++i)
    z[i] += 0.01 * normal(rng);
  const Eigen::VectorXd q = reduced.to_full(z);
  const double energy = sim.elastic().value(q);
  ASSERT_GT(energy, 0.0);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized() * (0.5 + trial));
    const Eigen::VectorXd q_moved = moved(q, sim.model().frame_type(), R, Eigen::Vector3d(1, 2, 3));
    EXPECT_NEAR(sim.elastic().value(q_moved), energy, 1e-10 * energy);
    // The moved state is in the constrained set: the coordinates reproduce it.
    EXPECT_LT((reduced.to_full(reduced.to_reduced(q_moved)) - q_moved).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// Implicit Euler free fall of a rigid-only model from rest: v_k = k h g, so after n steps every frame has moved by
// h² g n (n + 1) / 2 and none has turned.
TEST(RigidFrames, FreeFallIsTheImplicitEulerSequence) {
  nlohmann::json j = bar(
      {{"count", 0},
       {"user", {{{"point", {0.25, 0.2, 0.2}}, {"type", "rigid"}}, {{"point", {0.75, 0.2, 0.2}}, {"type", "rigid"}}}}},
      "affine");
  j["loads"] = nlohmann::json::parse(R"([{ "type": "gravity", "acceleration": [0, 0, -9.81] }])");
  j["analysis"] = nlohmann::json::parse(R"({ "type": "dynamic", "steps": 5, "time_step": 0.01 })");
  const auto built = testing::build(j, "fall.json");
  simulation::Simulation sim(built->scene, built->pre);
  const int steps = 5;
  for (int k = 0; k < steps; ++k)
    ASSERT_TRUE(sim.step().ok());
  const double drop = 0.01 * 0.01 * 9.81 * steps * (steps + 1) / 2.0;
  for (int f = 0; f < 2; ++f) {
    const Eigen::Index o = 12 * f;
    const Eigen::Vector3d u = sim.q().segment<3>(o) - sim.model().rest_positions()[static_cast<std::size_t>(f)];
    EXPECT_NEAR(u.z(), -drop, 1e-9 * drop);
    EXPECT_LT(u.head<2>().norm(), 1e-12);
    Eigen::Matrix3d A;
    for (int r = 0; r < 3; ++r)
      A.row(r) = sim.q().segment<3>(o + 3 + 3 * r).transpose();
    EXPECT_LT((A - Eigen::Matrix3d::Identity()).norm(), 1e-10);
  }
}

// A stiff block inside a soft bar becomes one rigid frame; under a load that bends the bar its voxels move rigidly:
// x = R p + t to rounding, for a rotation R the solve produced.
TEST(RigidFrames, AStiffComponentMovesRigidlyUnderLoad) {
  nlohmann::json j = bar({{"count", 4}, {"rigid_components", {{"stiffness_ratio", 100}}}});
  j["shapes"].push_back(nlohmann::json::parse(
      R"({ "type": "box", "min": [0.5, 0.1, 0.1], "max": [0.8, 0.3, 0.3], "material": "stiff" })"));
  j["boundary_conditions"] = nlohmann::json::parse(
      R"([{ "type": "clamp", "name": "base", "region": { "min": [0, 0, 0], "max": [0.1, 0.4, 0.4] } }])");
  j["loads"] = nlohmann::json::parse(
      R"([{ "type": "force", "region": { "min": [0.9, 0, 0], "max": [1, 0.4, 0.4] }, "force": [0, 0, -5], "ramp": 2 }])");
  j["analysis"] = nlohmann::json::parse(R"({ "type": "static", "steps": 2 })");
  const auto built = testing::build(j, "inclusion.json");
  const std::vector<placement::Frame>& frames = built->pre.placement.frames;
  const auto rigid = std::find_if(frames.begin(), frames.end(),
                                  [](const placement::Frame& f) { return f.motion == FrameMotion::RIGID; });
  ASSERT_NE(rigid, frames.end());
  EXPECT_EQ(rigid->name, "rigid_0");
  EXPECT_EQ(rigid->seed_voxels.size(), 3u * 2u * 2u);
  simulation::Simulation sim(built->scene, built->pre);
  for (int k = 0; k < 2; ++k) {
    const simulation::StepReport r = sim.step();
    ASSERT_TRUE(r.ok()) << r.solve.summary();
  }
  std::vector<kinematics::PointInfluences> points;
  for (const std::int64_t v : rigid->seed_voxels)
    points.push_back(sim.model().voxel_influences(v));
  const kinematics::LinearMap map(sim.model().frame_type(), sim.model().rest_positions(), points);
  const std::vector<Eigen::Vector3d> x = map.points(sim.q());
  const std::vector<Eigen::Matrix3d> F = map.deformation_gradients(sim.q());
  const Eigen::Matrix3d R = F[0];
  EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const Eigen::Vector3d t = x[0] - R * points[0].rest_position;
  double largest = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    EXPECT_LT((x[p] - (R * points[p].rest_position + t)).norm(), 1e-12);
    largest = std::max(largest, (x[p] - points[p].rest_position).norm());
  }
  EXPECT_GT(largest, 1e-3) << "the load did not move the stiff block";
}

// A rigid block (one rigid frame sourced on all of it: no elastic energy at all) released tilted above the ground:
// it lands on an edge, turns and comes to rest flat, with every collision point above the ground at every step, its
// mechanical energy never growing, and the ground carrying its weight.
TEST(RigidFrames, ATiltedRigidBlockFallsOnTheGroundAndSettlesFlat) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "grid": { "voxel_size": 0.02, "bounds": { "min": [0, 0, 0.05], "max": [0.1, 0.1, 0.09] } },
    "materials": [ { "name": "m", "E": 1e6, "nu": 0.3, "rho": 1000 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0.05], "max": [0.1, 0.1, 0.09], "material": "m" } ],
    "frames": { "count": 0, "user": [ { "name": "body", "type": "rigid",
                                        "region": { "min": [0, 0, 0.05], "max": [0.1, 0.1, 0.09] } } ] },
    "model": { "frame_type": "affine" },
    "elasticity": { "law": "stable_neo_hookean" },
    "loads": [ { "type": "gravity", "acceleration": [0, 0, -9.81] } ],
    "contact": { "friction": 0.0, "dhat": 1e-3,
                 "obstacles": [ { "type": "plane", "name": "ground", "normal": [0, 0, 1] } ] },
    "analysis": { "type": "dynamic", "steps": 200, "time_step": 0.005, "damping": { "mass": 20 } }
  })");
  const auto built = testing::build(j, "tilted_block.json");
  simulation::Simulation sim(built->scene, built->pre);
  ASSERT_NE(sim.contact(), nullptr);
  EXPECT_EQ(sim.free_dof_count(), 6);
  // Turn the block by 0.4 rad about y around its centre (0.05, 0.05, 0.07): its lowest corner stays above z = 0.
  const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(Eigen::Vector3d(0, 0.4, 0));
  const Eigen::Vector3d c(0.05, 0.05, 0.07);
  sim.set_state(moved(sim.q(), sim.model().frame_type(), R, c - R * c), Eigen::VectorXd::Zero(sim.q().size()));
  ASSERT_GT(sim.contact()->min_distance(sim.q()), 0.0);
  bool touched = false;
  for (int s = 0; s < 200; ++s) {
    const simulation::StepReport r = sim.step();
    ASSERT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
    ASSERT_GT(r.min_contact_distance, 0.0) << "step " << r.step;
    touched = touched || r.min_contact_distance < 1e-3;
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(sim.kinetic_energy(), 1e-8);
  // Flat: the frame's rotation is about y only and has come back to (near) the identity.
  Eigen::Matrix3d A;
  for (int r = 0; r < 3; ++r)
    A.row(r) = sim.q().segment<3>(3 + 3 * r).transpose();
  EXPECT_LT((A * A.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT(std::abs(std::atan2(A(0, 2), A(0, 0))), 0.02) << "still tilted";
  const double weight = 0.1 * 0.1 * 0.04 * 1000 * 9.81;
  EXPECT_NEAR(sim.contact_forces().total_normal.z(), weight, 1e-2 * weight);
}

TEST(RigidFrames, SceneErrorsNameTheKey) {
  using testing::scene_error;
  nlohmann::json j = bar({{"count", 1}, {"user", {{{"point", {0.5, 0.2, 0.2}}, {"type", "quadratic"}}}}}, "affine");
  EXPECT_NE(scene_error(j).find("/frames/user/0/type"), std::string::npos) << scene_error(j);
  j = bar({{"count", 1}, {"user", {{{"point", {0.5, 0.2, 0.2}}, {"type", "bone"}}}}});
  EXPECT_NE(scene_error(j).find("\"rigid\""), std::string::npos) << scene_error(j);
  j = bar({{"count", 1}, {"rigid_components", {{"stiffness_ratio", 0.5}}}});
  EXPECT_NE(scene_error(j).find("/frames/rigid_components/stiffness_ratio"), std::string::npos) << scene_error(j);
  // The reference FEM of the same scene ignores the frame types (it has no frames).
  j = bar({{"count", 1},
           {"rigid_components", {{"stiffness_ratio", 10}}},
           {"user", {{{"point", {0.5, 0.2, 0.2}}, {"type", "quadratic"}}}}},
          "affine");
  j["model"]["kind"] = "fem";
  EXPECT_NO_THROW((void)scenefile::parse_scene(j.dump(), "scene.json"));
}

} // namespace
} // namespace framesim
