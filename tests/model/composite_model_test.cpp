// The composite FEM as a scene's model: with one voxel per brick it solves the FEM's problem; with coarser bricks
// it converges to it, condensed bricks are softer than integrated ones and integrated ones stiffer than the FEM
// (a Galerkin subspace under the same loads); bad /model values are InputErrors naming the key.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/validation/model_comparison.hpp"
#include "support/built_scene.hpp"

namespace framesim::model {
namespace {

/// A cantilever 0.4 × 0.1 × 0.1 m (voxel 0.025 m: 16 × 4 × 4) of soft material with a stiff insert (E ratio 100),
/// clamped at x <= 0.025 m, pulled down on its last voxel layer; linear law, one static step.
nlohmann::json cantilever() {
  return nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.025, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1]}},
    "materials": [{"name": "soft", "E": 1e5, "nu": 0.3, "rho": 1000},
                  {"name": "stiff", "E": 1e7, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "soft"},
               {"type": "box", "min": [0.15, 0.0, 0.05], "max": [0.25, 0.05, 0.1], "material": "stiff"}],
    "elasticity": {"law": "linear"},
    "boundary_conditions": [{"type": "clamp", "name": "root", "region": {"min": [0, 0, 0], "max": [0.025, 0.1, 0.1]}}],
    "loads": [{"type": "force", "name": "tip", "region": {"min": [0.375, 0, 0], "max": [0.4, 0.1, 0.1]},
               "force": [0, 0, -0.5]}],
    "analysis": {"type": "static", "steps": 1}
  })");
}

struct Solved {
  std::unique_ptr<testing::Built> built;
  std::unique_ptr<simulation::Simulation> simulation;
};

Solved solve(const nlohmann::json& model) {
  nlohmann::json doc = cantilever();
  doc["model"] = model;
  Solved s;
  s.built = testing::build(doc, "composite_model_test.json", /*frames=*/false);
  s.simulation = std::make_unique<simulation::Simulation>(s.built->scene, s.built->pre);
  EXPECT_TRUE(s.simulation->step().ok());
  return s;
}

nlohmann::json composite(int coarsening, bool condensation) {
  // Brick boundaries at the odd voxel indices: one lies on the clamped layer's far face x = 0.025 m.
  return {{"kind", "composite_fem"},
          {"coarsening", coarsening},
          {"coarse_offset", {coarsening == 1 ? 0 : 1, 0, 0}},
          {"condensation", condensation}};
}

TEST(CompositeModel, WithOneVoxelPerBrickItSolvesTheFemsProblem) {
  const Solved fem = solve({{"kind", "fem"}});
  for (const bool condensation : {true, false}) {
    const Solved c = solve(composite(1, condensation));
    const validation::ModelComparison d = validation::compare_models(*c.simulation, *fem.simulation);
    EXPECT_LT(d.l2_error, 1e-9) << "condensation " << condensation;
    EXPECT_NEAR(d.energy_model, d.energy_reference, 1e-9 * d.energy_reference);
  }
}

TEST(CompositeModel, CoarserBricksConvergeAndCondensationIsSofter) {
  const Solved fem = solve({{"kind", "fem"}});
  double previous[2] = {1e300, 1e300};
  for (const int c : {4, 2}) {
    const Solved integrated = solve(composite(c, false));
    const Solved condensed = solve(composite(c, true));
    const validation::ModelComparison i = validation::compare_models(*integrated.simulation, *fem.simulation);
    const validation::ModelComparison k = validation::compare_models(*condensed.simulation, *fem.simulation);
    // Statics of a linear model: the elastic energy is half the load's work, the compliance. Under the same brick
    // loads a softer K gives more; the integrated bricks' fields are FEM fields, so they give less than the FEM.
    EXPECT_LT(i.energy_model, k.energy_model) << c;
    EXPECT_LT(i.energy_model, i.energy_reference) << c;
    EXPECT_LT(i.l2_error, previous[0]) << "integrated, bricks of " << c;
    EXPECT_LT(k.l2_error, previous[1]) << "condensed, bricks of " << c;
    previous[0] = i.l2_error;
    previous[1] = k.l2_error;
  }
}

TEST(CompositeModel, BadModelValuesAreInputErrorsNamingTheKey) {
  const auto message = [](const nlohmann::json& model) {
    nlohmann::json doc = cantilever();
    doc["model"] = model;
    try {
      const auto b = testing::build(doc, "composite_model_test.json", false);
      simulation::Simulation s(b->scene, b->pre);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"kind", "composite_fem"}, {"coarsening", 0}}).find("/model/coarsening"), std::string::npos);
  EXPECT_NE(message({{"kind", "composite_fem"}, {"coarsening", 3}, {"coarse_offset", {0, 3, 0}}})
                .find("/model/coarse_offset/1"),
            std::string::npos);
  EXPECT_NE(message({{"kind", "composite_fem"}, {"coarse_offset", {0, 1}}}).find("/model/coarse_offset"),
            std::string::npos);
  EXPECT_NE(message({{"kind", "fem"}, {"coarsening", 2}}).find("/model/coarsening"), std::string::npos);
  EXPECT_NE(message({{"kind", "composite_fem"}, {"subdivision", 2}}).find("/model/subdivision"), std::string::npos);
  nlohmann::json doc = cantilever();
  doc["elasticity"]["law"] = "stable_neo_hookean";
  doc["model"] = {{"kind", "composite_fem"}, {"condensation", true}};
  try {
    const auto b = testing::build(doc, "composite_model_test.json", false);
    simulation::Simulation s(b->scene, b->pre);
    ADD_FAILURE() << "condensation with a nonlinear law must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/model/condensation"), std::string::npos) << e.what();
  }
  // Without /model/condensation a nonlinear law integrates the fine material against the bricks.
  doc["model"] = {{"kind", "composite_fem"}, {"coarse_offset", {1, 0, 0}}};
  const auto b = testing::build(doc, "composite_model_test.json", false);
  simulation::Simulation s(b->scene, b->pre);
  EXPECT_TRUE(s.step().ok());
}

} // namespace
} // namespace framesim::model
