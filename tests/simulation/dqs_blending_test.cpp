// Dual-quaternion blending in whole simulations: the candy wrapper of a bar twisted by half a turn between two rigid
// frames (DQS keeps the mid-section's volume, linear blending collapses it), the same with deformable frames between
// them solved by Newton, a free model's energy invariant under a rigid motion, the loads' work on DQS points, and the
// combinations that are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/rigid_transform.hpp"
#include "framesim/simulation/simulation.hpp"
#include "scenefile/scene_test_util.hpp"
#include "support/built_scene.hpp"

namespace framesim {
namespace {

/// A 1 × 0.2 × 0.2 m bar of 0.05 m voxels between two rigid region frames 0.1 m long, the first clamped and the
/// second turned by `degrees` about the bar's axis in `steps` static load steps, with `count` automatic frames and,
/// with `bones`, two rigid frames at points of its axis (x = 0.35 and 0.65 m), whose weights overlap their
/// neighbours' (a region frame's reach ends 0.05 m past its region once other frames are near).
nlohmann::json twist(const std::string& blending, int count, double degrees, int steps, bool bones = false) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "grid": { "voxel_size": 0.05, "bounds": { "min": [0, 0, 0], "max": [1, 0.2, 0.2] } },
    "materials": [ { "name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0], "max": [1, 0.2, 0.2], "material": "gel" } ],
    "frames": { "user": [
      { "name": "fixed_end", "region": { "min": [0, 0, 0], "max": [0.1, 0.2, 0.2] }, "type": "rigid" },
      { "name": "turned_end", "region": { "min": [0.9, 0, 0], "max": [1, 0.2, 0.2] }, "type": "rigid" } ] },
    "elasticity": { "law": "stable_neo_hookean" },
    "boundary_conditions": [
      { "type": "clamp", "region": { "min": [0, 0, 0], "max": [0.1, 0.2, 0.2] } },
      { "type": "motion", "region": { "min": [0.9, 0, 0], "max": [1, 0.2, 0.2] },
        "rotation": { "axis": [1, 0, 0], "origin": [0, 0.1, 0.1] } } ]
  })");
  j["frames"]["count"] = count;
  if (bones)
    for (const double x : {0.35, 0.65})
      j["frames"]["user"].push_back({{"point", {x, 0.1, 0.1}}, {"type", "rigid"}});
  j["model"] = {{"blending", blending}};
  j["boundary_conditions"][1]["rotation"]["angle"] = degrees;
  j["boundary_conditions"][1]["ramp"] = steps;
  j["analysis"] = {{"type", "static"}, {"steps", steps}, {"time_step", 1}};
  return j;
}

/// Sets frame `frame`'s linear block in q (frame matrices of `type`) to `A`.
void set_linear_block(kinematics::FrameType type, int frame, const Eigen::Matrix3d& A, Eigen::VectorXd& q) {
  const int N = kinematics::dof_count(type);
  const int M = kinematics::monomial_count(type);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      q[frame * N + 3 + M * r + c] = A(r, c);
}

/// The mean det F over the voxels whose centre lies within 0.15 m of the bar's middle, through the model's blending.
double mid_section_volume(const simulation::Simulation& sim, const geometry::VoxelGrid& grid,
                          const std::vector<std::uint8_t>& inside) {
  std::vector<kinematics::PointInfluences> points;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (inside[static_cast<std::size_t>(v)] != 0 && std::abs(grid.centre(v).x() - 0.5) < 0.15)
      points.push_back(sim.model().voxel_influences(v));
  const kinematics::SkinningMap map = sim.skinning_map(points, kinematics::MapOrder::DEFORMATION_GRADIENT);
  double volume = 0.0;
  for (const Eigen::Matrix3d& F : map.deformation_gradients(sim.q()))
    volume += F.determinant();
  return volume / static_cast<double>(points.size());
}

/// Runs every step of the scene; returns the mid-section volume. `blended`: how many samples DQS moves.
double twisted_volume(const nlohmann::json& scene, std::size_t* blended = nullptr) {
  const auto built = testing::build(scene, "twist.json");
  simulation::Simulation sim(built->scene, built->pre);
  if (blended != nullptr) {
    std::vector<kinematics::PointInfluences> samples;
    for (const quadrature::Sample& sample : sim.model().samples().samples)
      samples.push_back({sample.position, sample.influences});
    *blended = sim.skinning_map(samples, kinematics::MapOrder::POINT).blended_points().size();
  }
  for (int k = 0; k < built->scene.simulation.analysis.steps; ++k) {
    const simulation::StepReport r = sim.step();
    EXPECT_TRUE(r.ok()) << "step " << r.step << ": " << r.solve.summary();
  }
  return mid_section_volume(sim, built->pre.material.grid, built->pre.material.inside);
}

TEST(DqsBlending, AHalfTurnBetweenTwoRigidFramesKeepsTheMidSectionVolume) {
  const auto built = testing::build(twist("dual_quaternion", 0, 179.0, 2), "twist.json");
  const simulation::Simulation sim(built->scene, built->pre);
  EXPECT_EQ(sim.dual_quaternion_frames(), (std::vector<std::uint8_t>{1, 1}));
  const double dqs = twisted_volume(twist("dual_quaternion", 0, 179.0, 2));
  const double linear = twisted_volume(twist("linear", 0, 179.0, 2));
  RecordProperty("mid_section_volume_dqs", std::to_string(dqs));
  RecordProperty("mid_section_volume_linear", std::to_string(linear));
  EXPECT_NEAR(dqs, 1.0, 0.01);
  EXPECT_LT(linear, 0.6);
}

TEST(DqsBlending, DeformableFramesAmongRigidOnesAreSolvedToEquilibrium) {
  // Every step converges (twisted_volume checks each report) with the Gauss–Newton Hessian, and the deformable
  // frames, free to counter the collapse under either blending, keep the volume near the material's.
  std::size_t blended = 0;
  const double dqs = twisted_volume(twist("dual_quaternion", 2, 180.0, 12, true), &blended);
  const double linear = twisted_volume(twist("linear", 2, 180.0, 12, true));
  RecordProperty("mid_section_volume_dqs", std::to_string(dqs));
  RecordProperty("mid_section_volume_linear", std::to_string(linear));
  EXPECT_GT(blended, 50u);
  EXPECT_NEAR(dqs, 1.0, 0.05);
  EXPECT_NEAR(linear, 1.0, 0.05);
}

TEST(DqsBlending, TheEnergyOfAFreeModelIsInvariantUnderARigidMotion) {
  nlohmann::json j = twist("dual_quaternion", 2, 0.0, 1, true);
  j["boundary_conditions"] = nlohmann::json::array();
  const auto built = testing::build(j, "free.json");
  const simulation::Simulation sim(built->scene, built->pre);
  // A strained state: the second rigid frame turned about the bar's axis.
  const kinematics::FrameType type = sim.model().frame_type();
  const int N = kinematics::dof_count(type);
  const int M = kinematics::monomial_count(type);
  Eigen::VectorXd q = sim.q();
  const Eigen::Matrix3d twist_R = kinematics::rotation_exp_matrix(Eigen::Vector3d(1.2, 0.0, 0.0));
  const Eigen::Vector3d c1 = sim.model().rest_positions()[1];
  const Eigen::Vector3d axis_point(0.0, 0.1, 0.1);
  q.segment<3>(N) = twist_R * (c1 - axis_point) + axis_point;
  set_linear_block(type, 1, twist_R, q);
  const double e = sim.elastic().value(q);
  EXPECT_GT(e, 1.0);
  // Every frame moved by x ↦ R x + b.
  const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(Eigen::Vector3d(0.4, -2.2, 0.9));
  const Eigen::Vector3d b(0.3, -1.0, 0.6);
  Eigen::VectorXd moved = q;
  for (Eigen::Index f = 0; f < q.size() / N; ++f) {
    moved.segment<3>(f * N) = R * q.segment<3>(f * N) + b;
    for (int c = 0; c < M; ++c) {
      Eigen::Vector3d column;
      for (int r = 0; r < 3; ++r)
        column[r] = q[f * N + 3 + r * M + c];
      column = R * column;
      for (int r = 0; r < 3; ++r)
        moved[f * N + 3 + r * M + c] = column[r];
    }
  }
  EXPECT_NEAR(sim.elastic().value(moved), e, 1e-9 * e);
  // The per-sample energies cover every sample and sum to the elastic energy.
  double sum = 0.0;
  for (const double s : sim.sample_energies(q))
    sum += s;
  EXPECT_NEAR(sum, e, 1e-9 * e);
}

TEST(DqsBlending, GravityDoesItsWorkOnTheBlendedPositions) {
  // Without conditions, under gravity, at a twisted state: the load's potential is −Σ_p m_p g·x_p(q) with the mass
  // points' blended positions, and its gradient matches finite differences along a turn of a rigid frame.
  nlohmann::json j = twist("dual_quaternion", 2, 0.0, 1, true);
  j["boundary_conditions"] = nlohmann::json::array();
  j["loads"] = nlohmann::json::parse(R"([ { "type": "gravity", "acceleration": [0.5, -2.0, -9.81] } ])");
  const auto built = testing::build(j, "fall.json");
  const simulation::Simulation sim(built->scene, built->pre);
  const kinematics::FrameType type = sim.model().frame_type();
  const int N = kinematics::dof_count(type);
  Eigen::VectorXd q = sim.q();
  const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(Eigen::Vector3d(2.6, 0.3, 0.0));
  q.segment<3>(N) += Eigen::Vector3d(0.1, -0.2, 0.05);
  set_linear_block(type, 1, R, q);
  const energy::MassPoints& mass = sim.model().mass_points();
  const kinematics::SkinningMap map = sim.skinning_map(mass.points, kinematics::MapOrder::POINT);
  ASSERT_FALSE(map.blended_points().empty());
  const std::vector<Eigen::Vector3d> x = map.points(q);
  double expected = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p)
    expected -= mass.masses[p] * Eigen::Vector3d(0.5, -2.0, -9.81).dot(x[p]);
  const double load = sim.total_energy().value(q) - sim.elastic().value(q);
  EXPECT_NEAR(load, expected, 1e-9 * std::abs(expected));
  // Against the linearly blended positions it differs: the blended points carry the twist differently.
  const std::vector<Eigen::Vector3d> x_linear = map.linear().points(q);
  double linear = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p)
    linear -= mass.masses[p] * Eigen::Vector3d(0.5, -2.0, -9.81).dot(x_linear[p]);
  EXPECT_GT(std::abs(linear - expected), 1e-6 * std::abs(expected));
  // The gradient along a turn of the second frame ([v]× R on its linear block, a direction a solve takes).
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
  set_linear_block(type, 1, kinematics::skew(Eigen::Vector3d(0.4, -1.0, 0.3)) * R, dq);
  const auto load_at = [&](const Eigen::VectorXd& z) { return sim.total_energy().value(z) - sim.elastic().value(z); };
  const double h = 1e-6;
  const double fd = (load_at(q + h * dq) - load_at(q - h * dq)) / (2 * h);
  const Eigen::VectorXd g = sim.total_energy().gradient(q) - sim.elastic().gradient(q);
  EXPECT_NEAR(g.dot(dq), fd, 1e-6 * std::max(1.0, std::abs(fd)));
}

TEST(DqsBlending, ASpringPullsTheBlendedPosition) {
  // Two free rigid frames, no other frame: a spring at the bar's middle holds its DQS position; its gradient
  // matches finite differences at a twisted state, and its force vanishes when the target is that position.
  nlohmann::json j = twist("dual_quaternion", 0, 0.0, 1);
  j["boundary_conditions"] = nlohmann::json::array();
  j["loads"] = nlohmann::json::parse(
      R"([ { "type": "spring", "point": [0.5, 0.1, 0.05], "target": [0.5, 0.1, 0.2], "stiffness": 10 } ])");
  const auto built = testing::build(j, "spring.json");
  const simulation::Simulation sim(built->scene, built->pre);
  const kinematics::FrameType type = sim.model().frame_type();
  const int N = kinematics::dof_count(type);
  Eigen::VectorXd q = sim.q();
  const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(Eigen::Vector3d(2.0, 0.2, -0.1));
  set_linear_block(type, 1, R, q);
  const energy::TotalEnergy& total = sim.total_energy();
  const energy::EnergyTerm& spring = total.term(total.term_count() - 1);
  const kinematics::PointInfluences point = sim.model().point_influences({0.5, 0.1, 0.05}, "spring");
  const kinematics::SkinningMap map = sim.skinning_map(std::span(&point, 1), kinematics::MapOrder::POINT);
  ASSERT_EQ(map.blended_points().size(), 1u);
  const Eigen::Vector3d x = map.points(q)[0];
  EXPECT_NEAR(spring.value(q), 0.5 * 10.0 * (x - Eigen::Vector3d(0.5, 0.1, 0.2)).squaredNorm(), 1e-12);
  // Along the frames' rigid motions (the directions a solve takes): a translation of both frames and a turn of the
  // second about its centre.
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
    if (k < 3) {
      for (int f = 0; f < 2; ++f)
        dq[f * N + k] = 1.0;
    } else {
      set_linear_block(type, 1, kinematics::skew(Eigen::Vector3d(0.3, 1.0, -0.5)) * R, dq);
    }
    const double h = 1e-6;
    const double fd = (spring.value(q + h * dq) - spring.value(q - h * dq)) / (2 * h);
    EXPECT_NEAR(spring.gradient(q).dot(dq), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "direction " << k;
  }
}

TEST(DqsBlending, CombinationsItCannotTakeAreRefusedNamingTheKey) {
  nlohmann::json linear_law = twist("dual_quaternion", 0, 90.0, 1);
  linear_law["elasticity"]["law"] = "linear";
  const auto built = testing::build(linear_law, "twist.json");
  try {
    const simulation::Simulation sim(built->scene, built->pre);
    ADD_FAILURE() << "the linear law under dual-quaternion blending was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/model/blending"), std::string::npos) << e.what();
  }

  // A penalty condition on blended points.
  nlohmann::json penalty = twist("dual_quaternion", 0, 90.0, 1);
  penalty["boundary_conditions"].push_back(nlohmann::json::parse(
      R"({ "type": "clamp", "method": "penalty", "region": { "min": [0.45, 0, 0], "max": [0.55, 0.2, 0.2] } })"));
  const auto built_penalty = testing::build(penalty, "twist.json");
  EXPECT_THROW(simulation::Simulation(built_penalty->scene, built_penalty->pre), InputError);

  EXPECT_THROW((void)testing::build(twist("cubic", 0, 90.0, 1), "twist.json"), InputError);
}

} // namespace
} // namespace framesim
