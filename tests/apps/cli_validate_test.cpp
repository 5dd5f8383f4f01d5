// `framesim validate` end to end: the reduced validation set (validation/suite.json "reduced") against a snapshot of
// its errors, the cantilever's FEM against Timoshenko beam theory and the frame model's convergence, the report
// files of a sweep, coarser FEMs (--fem-coarse) against the FEM, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "apps/beam_theory.hpp"
#include "apps/cli_runner.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

using testing::read_json;
using testing::run_cli;

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string set_arguments(const nlohmann::json& sets) {
  std::string out;
  for (const auto& s : sets)
    out += " --set " + quoted(s.get<std::string>());
  return out;
}

struct ReducedItem {
  std::string name;
  std::string scene;
  std::string sets;
};

std::vector<ReducedItem> reduced_items() {
  const nlohmann::json suite = read_json(testing::source_dir() / "validation" / "suite.json");
  std::vector<ReducedItem> items;
  for (const auto& item : suite.at("reduced")) {
    for (const auto& c : suite.at("cases"))
      if (c.at("name") == item.at("case"))
        items.push_back({item.at("name").get<std::string>(), c.at("scene").get<std::string>(),
                         set_arguments(c.at("set")) + set_arguments(item.at("set"))});
  }
  return items;
}

/// A snapshot, a regression guard: the frame model's errors against the FEM have no closed form, so the reduced set's
/// errors are those of an earlier build, and any change beyond round-off means the model or the FEM changed. Two
/// runs of the same numerics differ by at most 2.4e-9 relative (measured on all twenty values: graded_9_linear's
/// energy error; the threaded sums add in another order) and by 1.3e-11 absolute for the bar's errors, which are
/// round-off. The margin (validation/reduced_expected.json "margin") is 1e-6 relative with a floor of 1e-9. When a
/// change of the model is meant, regenerate the snapshot with `validation/regenerate-snapshot` (it runs
/// `validation/run --reduced --write-expected`) and say in the commit which errors moved and why. The derived checks
/// are in the tests below.
class ReducedValidationSnapshot : public ::testing::TestWithParam<ReducedItem> {};

TEST_P(ReducedValidationSnapshot, ErrorsMatchTheSnapshot) {
  const ReducedItem& item = GetParam();
  const nlohmann::json expected = read_json(testing::source_dir() / "validation" / "reduced_expected.json");
  ASSERT_TRUE(expected.at("results").contains(item.name)) << "regenerate with validation/regenerate-snapshot";
  const double margin = expected.at("margin").get<double>();
  const auto out = testing::fresh_temp_dir();
  const auto r =
      run_cli("-q validate " + (testing::source_dir() / item.scene).string() + " -o " + out.string() + item.sets);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json v = read_json(out / "validation.json");
  ASSERT_EQ(v.at("runs").size(), 1U);
  const nlohmann::json& run = v.at("runs")[0];
  ASSERT_TRUE(run.at("ok").get<bool>());
  for (const char* key : {"l2_error", "max_error", "tip_error", "energy_error"}) {
    const nlohmann::json& want = expected.at("results").at(item.name).at(key);
    if (want.is_null())
      continue;
    const double w = want.get<double>(), got = run.at(key).get<double>();
    EXPECT_NEAR(got, w, margin * std::abs(w) + 1e-9) << item.name << " " << key << ": snapshot " << w;
  }
  for (const char* file : {"table.md", "table.csv", "centreline.csv", "error_slice.png", "error.vti"})
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
}

INSTANTIATE_TEST_SUITE_P(Snapshot, ReducedValidationSnapshot, ::testing::ValuesIn(reduced_items()),
                         [](const auto& test) { return test.param.name; });

TEST(CliValidate, TheOneDimensionalBarIsExact) {
  // Voxel samples (the samples' energy, not the relaxed stiffness), two frames on rigid grips: the frame model
  // reproduces the FEM (itself exact for a piecewise
  // linear field) and the analytic u(x) = F/A ∫ dx/E.
  const auto out = testing::fresh_temp_dir();
  const auto r = run_cli("-q validate " + (testing::source_dir() / "validation/scenes/bar_1d.json").string() + " -o " +
                         out.string() + " --set elasticity.relaxation=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json run = read_json(out / "validation.json").at("runs")[0];
  EXPECT_LT(run.at("l2_error").get<double>(), 1e-6);
  const double analytic = 0.01 / (0.02 * 0.02) * (0.2 / 1e5 + 0.2 / 1e7 + 0.2 / 1e6);
  const double tip = run.at("probes").at("tip").at("fem")[0].get<double>();
  EXPECT_NEAR(tip, analytic, 1e-6 * analytic);
}

TEST(CliValidate, CantileverFemMatchesTimoshenkoAndTheFrameErrorFallsWithFrames) {
  // examples/cantilever.json (2 m × 0.4 × 0.4 m, ν = 0, 1 N over the tip voxel layer): Timoshenko beam theory at the
  // tip probe is 1.23324e-3 m (apps/beam_theory.hpp). The reference FEM (hex20 on the 0.05 m voxels, 38,313 DOFs)
  // measures −0.020% from it, its discretisation error together with beam theory's own at ν = 0 (the hex20 FEM
  // converges to Timoshenko under refinement, tests/fem/fem_cantilever_test.cpp); tolerance 0.1%.
  // The frame model with the samples' energy (quadratic frames) is a reduction of the same continuum: its errors
  // against the FEM fall as frames are added (measured L2 3.4%, 2.2%, 1.6% at 5, 10, 20 requested frames,
  // docs/validation.md), and under a force load it stores less energy than the FEM (a stiffer Ritz approximation:
  // energy error < 0).
  const auto out = testing::fresh_temp_dir();
  const auto r = run_cli("-q validate " + (testing::source_dir() / "examples/cantilever.json").string() + " -o " +
                         out.string() + " --sweep frames.count=5,10,20 --set elasticity.relaxation=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json v = read_json(out / "validation.json");
  ASSERT_EQ(v.at("runs").size(), 3U);
  const double theory =
      testing::timoshenko_deflection(1.975, 0.0, 1.95, 2.0, 1.0, 0.4, 0.0, [](double) { return 1e6; });
  const double fem = -v.at("runs")[0].at("probes").at("tip").at("fem")[2].get<double>();
  EXPECT_NEAR(fem / theory, 1.0, 1e-3) << "FEM tip " << fem << " m, Timoshenko " << theory << " m";
  double last_l2 = 1.0;
  for (const nlohmann::json& run : v.at("runs")) {
    ASSERT_TRUE(run.at("ok").get<bool>());
    const double l2 = run.at("l2_error").get<double>();
    EXPECT_LT(l2, last_l2) << "frames.count=" << run.at("sweep");
    EXPECT_LT(run.at("energy_error").get<double>(), 0.0) << "frames.count=" << run.at("sweep");
    last_l2 = l2;
  }
  // 20 frames: measured tip −1.2% from the FEM; within 2% of beam theory.
  const double tip = -v.at("runs")[2].at("probes").at("tip").at("frames")[2].get<double>();
  EXPECT_NEAR(tip / theory, 1.0, 0.02) << "20 frames: tip " << tip << " m";
}

TEST(CliValidate, RelaxedCantileverIsTheFemWhateverTheFrames) {
  // The example's default, the relaxed stiffness (linear law) on the FEM's own 20-node hexahedra: in statics its
  // displacement is the fine field X q, that FEM's solution but for the load (the tip force reaches the fine
  // model through the frame model's load points, one per voxel, rather than the FEM's Gauss points, and its own
  // fine-scale response is left out of X q). So its L2 distance to the FEM, with 5 or 20 frames, is below the
  // FEM's own distance to Timoshenko theory at the tip, and its tip is within the FEM's 0.1% of that theory.
  const auto out = testing::fresh_temp_dir();
  const auto r = run_cli("-q validate " + (testing::source_dir() / "examples/cantilever.json").string() + " -o " +
                         out.string() + " --sweep frames.count=5,20");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json v = read_json(out / "validation.json");
  ASSERT_EQ(v.at("runs").size(), 2U);
  const double theory =
      testing::timoshenko_deflection(1.975, 0.0, 1.95, 2.0, 1.0, 0.4, 0.0, [](double) { return 1e6; });
  const double fem = -v.at("runs")[0].at("probes").at("tip").at("fem")[2].get<double>();
  for (const nlohmann::json& run : v.at("runs")) {
    ASSERT_TRUE(run.at("ok").get<bool>());
    EXPECT_LT(run.at("l2_error").get<double>(), std::abs(fem / theory - 1.0)) << "frames.count=" << run.at("sweep");
    const double tip = -run.at("probes").at("tip").at("frames")[2].get<double>();
    EXPECT_NEAR(tip / theory, 1.0, 1e-3) << "frames.count=" << run.at("sweep") << ": tip " << tip << " m";
  }
}

TEST(CliValidate, SweepWritesOneRowPerValueAndTheSweepPlots) {
  const auto out = testing::fresh_temp_dir();
  const auto r = run_cli("-q validate " + (testing::source_dir() / "validation/scenes/bar_1d.json").string() + " -o " +
                         out.string() + " --sweep " + quoted("samples={\"mode\":\"voxel\"},{\"mode\":\"region\"}") +
                         " --series elasticity.law=linear,corotational");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json v = read_json(out / "validation.json");
  ASSERT_EQ(v.at("runs").size(), 4U);
  EXPECT_EQ(v.at("runs")[0].at("series"), "linear");
  EXPECT_EQ(v.at("runs")[1].at("sweep"), "{\"mode\":\"region\"}");
  EXPECT_EQ(v.at("runs")[1].at("sample_mode"), "region");
  EXPECT_EQ(v.at("runs")[3].at("series"), "corotational");
  EXPECT_TRUE(std::filesystem::exists(out / "centreline.csv"));
  EXPECT_FALSE(std::filesystem::exists(out / "error_vs_frames.png")); // drawn by python/framesim/plot.py
  std::ifstream csv(out / "table.csv");
  std::stringstream text;
  text << csv.rdbuf();
  EXPECT_EQ(text.str().find("nan"), std::string::npos);
}

TEST(CliValidate, BadInputExitsWithAMessage) {
  const std::string bar = (testing::source_dir() / "validation/scenes/bar_1d.json").string();
  const auto out = testing::fresh_temp_dir().string();
  {
    const auto r = run_cli("validate " + bar + " -o " + out + " --sweep frames.count");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("--sweep 'frames.count'"), std::string::npos) << r.output;
  }
  {
    const auto r = run_cli("validate " + bar + " -o " + out + " --set model.kind=fem");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("/model/kind"), std::string::npos) << r.output;
  }
  {
    const auto r = run_cli("validate " + bar + " -o " + out + " --sweep " + quoted("samples={\"mode\":\"voxel\""));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("unbalanced"), std::string::npos) << r.output;
  }
  {
    const auto r = run_cli("validate " + bar + " -o " + out + " --fem-subdivision 7");
    EXPECT_NE(r.exit_code, 0);
  }
}

/// The cantilever of examples/cantilever.json on 0.1 m voxels (the clamp layer and the loaded tip layer one voxel
/// thick), with 10 frames: a small fine FEM for the --fem-coarse tests.
std::string small_cantilever() {
  return (testing::source_dir() / "examples/cantilever.json").string() +
         " --set grid.voxel_size=0.1 --set 'grid.bounds.min=[-0.1,0,0]' --set 'shapes.0.min=[-0.1,0,0]'"
         " --set 'boundary_conditions.0.region.min=[-0.1,0,0]' --set 'loads.0.region.min=[1.9,0,0]'"
         " --set frames.count=10";
}

TEST(CliValidate, CompositeFemsAreComparedWithTheFemOnItsOwnGrid) {
  // The composite FEM needs no re-rasterised scene: bricks of 2³ and 4³ voxels (one brick through the section),
  // brick boundaries on the clamped layer's far face. Homogeneous material: integrated bricks are the FEM of the
  // coarser grid, and one 20-node brick through the depth bends to within 1% (the re-rasterised FEM with 0.4 m
  // voxels: 0.70% L2 in docs/validation.md); the condensed 2³ bricks are closer still.
  const auto out = testing::fresh_temp_dir();
  const auto r =
      run_cli("-q validate " + small_cantilever() + " -o " + out.string() + " --fem-coarse " +
              quoted("c2:model.kind=composite_fem;model.coarsening=2;model.coarse_offset=[1,0,0]") + " --fem-coarse " +
              quoted("c4i:model.kind=composite_fem;model.coarsening=4;model.coarse_offset=[1,0,0];"
                     "model.condensation=false") +
              " --set elasticity.relaxation=false --set elasticity.law=linear");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json v = read_json(out / "validation.json");
  ASSERT_EQ(v.at("fem_resolutions").size(), 2U);
  const nlohmann::json& c2 = v.at("fem_resolutions")[0];
  const nlohmann::json& c4 = v.at("fem_resolutions")[1];
  EXPECT_EQ(c2.at("model"), "composite_fem");
  EXPECT_EQ(c2.at("coarsening"), 2);
  EXPECT_TRUE(c2.at("condensation").get<bool>());
  EXPECT_FALSE(c4.at("condensation").get<bool>());
  EXPECT_DOUBLE_EQ(c2.at("voxel_size").get<double>(), 0.1) << "the fine grid";
  EXPECT_EQ(c2.at("elements"), 11 * 2 * 2); // 21 voxels along x from offset 1: 1 + 10 bricks
  EXPECT_EQ(c4.at("elements"), 6 * 1 * 1);
  const double e2 = c2.at("l2_error").get<double>();
  const double e4 = c4.at("l2_error").get<double>();
  EXPECT_GT(e2, 0.0);
  EXPECT_LT(e2, e4);
  EXPECT_LT(e4, 0.01);
}

TEST(CliValidate, CoarseFemsAreComparedWithTheFem) {
  // The same beam on 0.2 m voxels (two hex20 through the depth): clamp face and free length unchanged, the tip load
  // as two whole voxel layers with the same resultant and moment about the clamp. Hex20 is within 0.1% of the fine
  // FEM there (Timoshenko-like bending is nearly exact for it), far better than 10 frames with the samples' energy
  // (the relaxed stiffness, which is the fine FEM in statics, would be better still).
  const std::string coarse = "h=0.2:grid.voxel_size=0.2;grid.bounds.min=[-0.2,0,0];shapes.0.min=[-0.2,0,0];"
                             "boundary_conditions.0.region.min=[-0.2,0,0];loads=["
                             R"({"type":"force","region":{"min":[1.8,0,0],"max":[2,0.4,0.4]},"force":[0,0,-1.25]},)"
                             R"({"type":"force","region":{"min":[1.6,0,0],"max":[1.8,0.4,0.4]},"force":[0,0,0.25]}])";
  const auto out = testing::fresh_temp_dir();
  const auto r =
      run_cli("-q validate " + small_cantilever() + " -o " + out.string() + " --fem-coarse " + quoted(coarse) +
              " --fem-cache " + (out / "cache").string() + " --set elasticity.relaxation=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json v = read_json(out / "validation.json");
  ASSERT_EQ(v.at("fem_resolutions").size(), 1U);
  const nlohmann::json& f = v.at("fem_resolutions")[0];
  EXPECT_EQ(f.at("label"), "h=0.2");
  EXPECT_TRUE(f.at("ok").get<bool>());
  EXPECT_EQ(f.at("overrides").size(), 5U);
  EXPECT_DOUBLE_EQ(f.at("voxel_size").get<double>(), 0.2);
  EXPECT_EQ(f.at("elements"), 11 * 2 * 2);
  EXPECT_LT(f.at("dofs").get<long>(), v.at("fem").at("dofs").get<long>());
  EXPECT_GT(f.at("step_seconds").get<double>(), 0.0);
  EXPECT_GT(f.at("fem_step_time_ratio").get<double>(), 0.0);
  const double l2 = f.at("l2_error").get<double>();
  EXPECT_GT(l2, 0.0);
  EXPECT_LT(l2, 0.005);
  EXPECT_LT(l2, v.at("runs")[0].at("l2_error").get<double>());
  EXPECT_LT(f.at("tip_error").get<double>(), 0.005);
  EXPECT_LT(std::abs(f.at("energy_error").get<double>()), 0.005);
  EXPECT_TRUE(f.at("probes").contains("tip"));
  EXPECT_TRUE(std::filesystem::exists(out / "fem_resolutions.csv"));
  std::ifstream md(out / "table.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| h=0.2 | fem | 0.2 | 44 |"), std::string::npos) << text.str();

  // Again from the FEM cache: the fine FEM is not solved again, and the numbers are the same.
  const auto again = out / "again";
  const auto r2 =
      run_cli("validate " + small_cantilever() + " -o " + again.string() + " --fem-coarse " + quoted(coarse) +
              " --fem-cache " + (out / "cache").string() + " --set elasticity.relaxation=false");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_NE(r2.output.find("FEM state from the cache"), std::string::npos) << r2.output;
  EXPECT_DOUBLE_EQ(read_json(again / "validation.json").at("fem_resolutions")[0].at("l2_error").get<double>(), l2);
}

TEST(CliValidate, ACoarseFemThatFailsToSolveExitsWith4) {
  const auto out = testing::fresh_temp_dir();
  const auto r = run_cli("-q validate " + (testing::source_dir() / "validation/scenes/bar_1d.json").string() + " -o " +
                         out.string() + " --fem-coarse " +
                         quoted("capped:elasticity.law=stable_neo_hookean;solver.max_iterations=1;"
                                "solver.gradient_tolerance=1e-30"));
  EXPECT_EQ(r.exit_code, 4) << r.output;
  const nlohmann::json v = read_json(out / "validation.json");
  ASSERT_EQ(v.at("fem_resolutions").size(), 1U);
  EXPECT_FALSE(v.at("fem_resolutions")[0].at("ok").get<bool>());
  EXPECT_NE(v.at("fem_resolutions")[0].at("failure").get<std::string>().find("step 1"), std::string::npos);
  EXPECT_FALSE(v.at("fem_resolutions")[0].contains("l2_error"));
  EXPECT_TRUE(v.at("runs")[0].at("ok").get<bool>());
}

TEST(CliValidate, BadCoarseFemsExitWithAMessageNamingTheValue) {
  const std::string bar = (testing::source_dir() / "validation/scenes/bar_1d.json").string();
  const auto out = testing::fresh_temp_dir().string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"h0.1", "expected LABEL:KEY=VALUE"},                        // no label
      {":grid.voxel_size=0.02", "expected LABEL:KEY=VALUE"},       // empty label
      {"h:grid.voxel_size", "'grid.voxel_size' is not KEY=VALUE"}, // no value
      {"h:grid.voxel_size=0.02;", "empty KEY=VALUE"},
      {R"(h:loads.0.region={"min":[0.62,0,0])", "unbalanced"},
      {"h:grid.voxle_size=0.02", "did you mean 'voxel_size'"}, // unknown key: the scene's message, with a suggestion
      {"h:grid.bounds.max=[0.31,0.02,0.02]", "/loads/0"},      // the coarse scene cannot be built
      {"h:model.kind=frames", "a coarse model is \"fem\" or \"composite_fem\""},
      {"h:model.kind=composite_fem;model.coarsening=0", "/model/coarsening"},
  };
  for (const auto& [value, part] : cases) {
    const auto r = run_cli("validate " + bar + " -o " + out + " --fem-coarse " + quoted(value));
    EXPECT_EQ(r.exit_code, 2) << value << "\n" << r.output;
    EXPECT_NE(r.output.find("--fem-coarse '" + value + "'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(part), std::string::npos) << r.output;
  }
  const auto r = run_cli("validate " + bar + " -o " + out + " --fem-coarse a:solver.max_iterations=2" +
                         " --fem-coarse a:solver.max_iterations=3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("the label 'a' is already used"), std::string::npos) << r.output;
}

} // namespace
} // namespace framesim
