// compare_models and compare_models_across_grids: a model against itself is exact, two FEMs of a uniform tension
// on different grids agree to round-off (20-node hexahedra reproduce the linear field exactly), and a model whose
// object does not cover the reference's voxels is reported.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/validation/model_comparison.hpp"
#include "scenefile/scene_test_util.hpp"

namespace framesim {
namespace {

constexpr double E = 1e5;        // Pa
constexpr double TRACTION = 100; // Pa, on the +x end face
constexpr double CLAMP_FACE = 0.1;

/// A FEM bar [0, length] × [0, 0.2]² at voxel size `h`, clamped on [0, 0.1] and pulled on its +x face. With ν = 0
/// and the linear law the exact answer is linear in x behind the clamp face: u = (T/E (x − 0.1), 0, 0).
nlohmann::json tension_scene(double h, double length = 0.4) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "materials": [ { "name": "m", "E": 1e5, "nu": 0.0, "rho": 1000 } ],
    "frames": { "count": 1 },
    "model": { "kind": "fem" },
    "elasticity": { "law": "linear" },
    "boundary_conditions": [ { "type": "clamp", "region": { "min": [0, 0, 0], "max": [0.1, 0.2, 0.2] } } ],
    "analysis": { "type": "static", "steps": 1 },
    "output": { "probes": [ { "name": "tip", "point": [0.35, 0.1, 0.1] } ] }
  })");
  j["grid"] = {{"voxel_size", h}, {"bounds", {{"min", {0.0, 0.0, 0.0}}, {"max", {length, 0.2, 0.2}}}}};
  j["shapes"] = {{{"type", "box"}, {"min", {0.0, 0.0, 0.0}}, {"max", {length, 0.2, 0.2}}, {"material", "m"}}};
  j["loads"] = {{{"type", "traction"},
                 {"region", {{"min", {length, 0.0, 0.0}}, {"max", {length, 0.2, 0.2}}}},
                 {"face", "+x"},
                 {"traction", {TRACTION, 0.0, 0.0}}}};
  return j;
}

/// A scene, its precomputation and its simulation solved to the end (kept together: the simulation refers to both).
struct Solved {
  scenefile::Scene scene;
  model::Precomputation pre;
  std::unique_ptr<simulation::Simulation> simulation;
};

std::unique_ptr<Solved> solve(const nlohmann::json& doc, const std::string& name) {
  auto s = std::make_unique<Solved>();
  s->scene = scenefile::parse_scene(doc.dump(), name);
  s->pre = pipeline::precompute(s->scene, /*frames=*/false);
  s->simulation = std::make_unique<simulation::Simulation>(s->scene, s->pre);
  for (int step = 0; step < s->scene.simulation.analysis.steps; ++step) {
    const simulation::StepReport report = s->simulation->step();
    EXPECT_TRUE(report.ok()) << report.solve.summary();
  }
  return s;
}

TEST(ModelComparison, AModelAgainstItselfHasNoError) {
  const auto fem = solve(tension_scene(0.1), "tension.json");
  const validation::ModelComparison same = validation::compare_models(*fem->simulation, *fem->simulation);
  EXPECT_EQ(same.l2_error, 0.0);
  EXPECT_EQ(same.max_error, 0.0);
  EXPECT_EQ(same.energy_error(), 0.0);
  ASSERT_EQ(same.probes.size(), 1U);
  EXPECT_EQ(same.probes[0].relative_error(), 0.0);
  // The cross-grid path evaluates the model at the voxel centres anew: equal up to round-off.
  const validation::ModelComparison across =
      validation::compare_models_across_grids(*fem->simulation, *fem->simulation);
  EXPECT_LT(across.l2_error, 1e-12);
  EXPECT_LT(across.max_error, 1e-12);
  EXPECT_EQ(across.voxel_error.size(), same.voxel_error.size());
  EXPECT_EQ(across.model.voxels, same.model.voxels);
}

TEST(ModelComparison, TwoGridsOfALinearFieldAgreeExactly) {
  const auto fine = solve(tension_scene(0.05), "fine.json");
  const auto coarse = solve(tension_scene(0.1), "coarse.json");
  // The fine FEM is the exact answer (tolerance: the direct solve's round-off on a 1e-4 m field).
  const Eigen::Vector3d tip = validation::displacement_at(*fine->simulation, {0.35, 0.1, 0.1}, "tip");
  EXPECT_NEAR(tip.x(), TRACTION / E * (0.35 - CLAMP_FACE), 1e-12);
  EXPECT_THROW((void)validation::compare_models(*coarse->simulation, *fine->simulation), InputError);
  const validation::ModelComparison c = validation::compare_models_across_grids(*coarse->simulation, *fine->simulation);
  const std::size_t fine_voxels = 8 * 4 * 4;
  EXPECT_EQ(c.reference.voxels.size(), fine_voxels);
  EXPECT_EQ(c.model.voxels, c.reference.voxels);
  EXPECT_EQ(c.voxel_error.size(), fine_voxels);
  EXPECT_NEAR(c.max_reference, TRACTION / E * (0.4 - 0.025 - CLAMP_FACE), 1e-12);
  EXPECT_LT(c.l2_error, 1e-8);
  EXPECT_LT(c.max_error, 1e-8);
  EXPECT_LT(std::abs(c.energy_error()), 1e-8);
  ASSERT_EQ(c.probes.size(), 1U);
  EXPECT_EQ(c.probes[0].name, "tip");
  EXPECT_LT(c.probes[0].relative_error(), 1e-8);
  // Against the coarse FEM the other way round: the coarse voxel centres are inside the fine object too.
  EXPECT_LT(validation::compare_models_across_grids(*fine->simulation, *coarse->simulation).l2_error, 1e-8);
}

TEST(ModelComparison, APointJustOutsideTheObjectTakesTheNearestMaterialsDisplacement) {
  // 0.025 m beyond the pulled end (within one voxel): the FEM projects the point onto the end face, and the
  // displacement is that of the face, u(0.4) = T/E · 0.3, without the 0.025 m between the point and the face.
  const auto fem = solve(tension_scene(0.1), "tension.json");
  const std::vector<Eigen::Vector3d> points = {{0.425, 0.1, 0.1}, {0.25, 0.1, 0.1}};
  const std::vector<Eigen::Vector3d> u = validation::displacements_at(
      *fem->simulation, points, [](std::size_t i) { return "point " + std::to_string(i); });
  ASSERT_EQ(u.size(), 2U);
  EXPECT_NEAR(u[0].x(), TRACTION / E * (0.4 - CLAMP_FACE), 1e-12);
  EXPECT_NEAR(u[1].x(), TRACTION / E * (0.25 - CLAMP_FACE), 1e-12);
  EXPECT_LT(u[0].tail<2>().norm(), 1e-12);
  const std::vector<Eigen::Vector3d> far = {{0.25, 0.1, 0.1}, {0.6, 0.1, 0.1}};
  try {
    (void)validation::displacements_at(*fem->simulation, far,
                                       [](std::size_t i) { return "point " + std::to_string(i); });
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "point 1");
  }
}

TEST(ModelComparison, AModelThatDoesNotCoverTheReferenceIsReported) {
  const auto fine = solve(tension_scene(0.05), "fine.json");
  const auto shorter = solve(tension_scene(0.1, 0.2), "short.json");
  try {
    (void)validation::compare_models_across_grids(*shorter->simulation, *fine->simulation);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "short.json");
    EXPECT_HAS(e.what(), "voxel");
    EXPECT_HAS(e.what(), "fine.json");
    EXPECT_HAS(e.what(), "outside");
  }
}

} // namespace
} // namespace framesim
