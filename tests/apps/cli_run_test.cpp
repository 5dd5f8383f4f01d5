// `framesim run` end to end: every mechanics example runs and writes its series, probes and stats; failures and
// bad input exit non-zero with a message, and a failed step is never written as a result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "apps/beam_theory.hpp"
#include "apps/cli_runner.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

using testing::CliRun;
using testing::read_json;
using testing::run_cli;

/// Lines of probes.csv split at commas.
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

/// Number of <DataSet> entries of a .pvd file.
int pvd_entries(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  int n = 0;
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1))
    ++n;
  return n;
}

struct RunCase {
  std::string example;
  std::string extra; // command-line arguments that keep the test small
};

class CliRunExample : public ::testing::TestWithParam<RunCase> {};

TEST_P(CliRunExample, RunsAndWritesSeriesProbesAndStats) {
  const auto scene = testing::source_dir() / "examples" / (GetParam().example + ".json");
  const auto out = testing::fresh_temp_dir();
  const CliRun r = run_cli("run " + scene.string() + " -o " + out.string() + " " + GetParam().extra);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json stats = read_json(out / "stats.json");
  EXPECT_EQ(stats["result"], "ok");
  const int steps = stats["totals"]["steps"].get<int>();
  ASSERT_GE(steps, 1);
  ASSERT_EQ(stats["steps"].size(), static_cast<std::size_t>(steps));
  for (const auto& step : stats["steps"]) {
    EXPECT_TRUE(step["accepted"].get<bool>()) << step.dump();
    EXPECT_TRUE(step["gradient_norm"].is_number()) << step.dump();
    EXPECT_GE(step["newton_iterations"].get<int>(), 0);
  }
  for (const char* stage : {"material", "frame placement", "shape functions", "samples", "assembly"})
    EXPECT_TRUE(stats["precompute_seconds"].contains(stage)) << stage;
  EXPECT_GT(stats["samples"].get<int>(), 0);
  EXPECT_LT(stats["free_dofs"].get<int>(), stats["dofs"].get<int>()); // every example is held somewhere
  // Series: the rest state, the output steps and the last step.
  for (const char* series : {"surface.pvd", "frames.pvd", "samples.pvd"}) {
    ASSERT_TRUE(std::filesystem::exists(out / series)) << series;
    EXPECT_GE(pvd_entries(out / series), 2) << series;
  }
  ASSERT_TRUE(std::filesystem::exists(out / "deformed.png"));
  EXPECT_GT(std::filesystem::file_size(out / "deformed.png"), 1000u);
  const auto rows = read_csv(out / "probes.csv");
  ASSERT_GE(rows.size(), 3u); // header, rest, last step
  EXPECT_EQ(rows[0][0], "step");
  EXPECT_EQ(rows.back()[0], std::to_string(steps));
  bool moved = false;
  for (std::size_t c = 2; c < rows.back().size(); ++c) {
    const double u = std::stod(rows.back()[c]);
    EXPECT_TRUE(std::isfinite(u));
    moved = moved || std::abs(u) > 1e-9;
    EXPECT_NEAR(std::stod(rows[1][c]), 0.0, 1e-15) << "the rest state has zero displacement (up to round-off)";
  }
  EXPECT_TRUE(moved) << "no probe moved";
  EXPECT_NE(r.output.find("simulation steps: done"), std::string::npos) << r.output; // progress on stderr
}

INSTANTIATE_TEST_SUITE_P(Examples, CliRunExample,
                         ::testing::Values(RunCase{"bar_pulled", ""}, RunCase{"cantilever", ""},
                                           RunCase{"cantilever_inclusion", ""}, RunCase{"graded_beam", ""},
                                           RunCase{"twisted_bar", "--steps 6 --set analysis.steps=6"},
                                           RunCase{"sagging_block", "--steps 10"}, RunCase{"finger", ""},
                                           RunCase{"finger_rigid", ""}, RunCase{"steak", ""},
                                           RunCase{"interactive_beam", "--steps 20"},
                                           RunCase{"interactive_inclusions", "--steps 20"}),
                         [](const ::testing::TestParamInfo<RunCase>& test) { return test.param.example; });

TEST(CliRun, FingerWritesTheDeformedSkinMeshAsVtuAndObj) {
  const auto out = testing::fresh_temp_dir();
  const CliRun r =
      run_cli("run " + (testing::source_dir() / "examples" / "finger.json").string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(out / "finger_skin.pvd"));
  EXPECT_EQ(pvd_entries(out / "finger_skin.pvd"), 5); // rest + 4 load steps
  const auto last = out / "finger_skin_obj" / "finger_skin_000004.obj";
  ASSERT_TRUE(std::filesystem::exists(last));
  // The OBJ has the skin's full resolution (every input vertex, with a normal) and the tip went down.
  std::ifstream in(last);
  std::string line;
  int vertices = 0, normals = 0, faces = 0;
  double min_z = 0.0;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      ++vertices;
      std::istringstream ss(line.substr(2));
      double x = 0, y = 0, z = 0;
      ss >> x >> y >> z;
      min_z = std::min(min_z, z);
    }
    normals += line.rfind("vn ", 0) == 0;
    faces += line.rfind("f ", 0) == 0;
  }
  EXPECT_EQ(vertices, 1106);
  EXPECT_EQ(normals, vertices);
  EXPECT_EQ(faces, 2208);
  EXPECT_LT(min_z, -0.009 - 0.004); // radius 9 mm, the tip pressed down by more than 4 mm
}

TEST(CliRun, BarPulledMatchesTheAnalyticTipDisplacement) {
  // u(tip) = F/A · ∫ dx/E between the clamped and the loaded end layers' inner faces (the layers are rigid):
  // 0.19 m of E = 1e5, 0.2 m of 1e7 and 0.19 m of 1e6, F = 0.01 N, A = 4e-4 m².
  const double expected = 0.01 / 4e-4 * (0.19 / 1e5 + 0.2 / 1e7 + 0.19 / 1e6);
  const auto out = testing::fresh_temp_dir();
  const CliRun r = run_cli("run " + (testing::source_dir() / "examples" / "bar_pulled.json").string() + " -o " +
                           out.string() + " --set elasticity.relaxation=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto tip = read_json(out / "stats.json")["final_probe_displacements"]["tip"];
  EXPECT_NEAR(tip[0].get<double>(), expected, 1e-4 * expected);
  EXPECT_NEAR(tip[1].get<double>(), 0.0, 1e-9 * expected);
}

// A clamp box drawn past the object's sides holds the same voxels as the example's: the same frames, the same
// solution, bit for bit.
TEST(CliRun, AClampBoxPastTheObjectHoldsTheSameVoxels) {
  const auto example = (testing::source_dir() / "examples" / "bar_pulled.json").string();
  const auto plain = testing::fresh_temp_dir();
  const auto wide = testing::fresh_temp_dir();
  const CliRun a = run_cli("run " + example + " -o " + plain.string());
  const CliRun b =
      run_cli("run " + example + " -o " + wide.string() + " --set 'boundary_conditions.0.region.min=[-1,-1,-1]'" +
              " --set 'boundary_conditions.0.region.max=[0.01,1,1]'");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const nlohmann::json sa = read_json(plain / "stats.json");
  const nlohmann::json sb = read_json(wide / "stats.json");
  EXPECT_EQ(sa["frames"], sb["frames"]);
  EXPECT_EQ(sa["final_probe_displacements"], sb["final_probe_displacements"]);
}

TEST(CliRun, SetAndStepsOverrideTheScene) {
  const auto out = testing::fresh_temp_dir();
  const CliRun r = run_cli("run " + (testing::source_dir() / "examples" / "sagging_block.json").string() + " -o " +
                           out.string() + " --steps 3 --set output.every=2 --set frames.count=4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json stats = read_json(out / "stats.json");
  EXPECT_EQ(stats["totals"]["steps"], 3);
  EXPECT_EQ(stats["frames"], 5);                  // 4 automatic + the clamp's region frame
  EXPECT_EQ(pvd_entries(out / "surface.pvd"), 3); // rest, step 2, last step 3
}

TEST(CliRun, ASolverFailureStopsTheRunWithExitStatus4) {
  // One Newton iteration cannot converge a 60° twist: the run stops at the first step, says why, and the series
  // holds only the rest state.
  const auto out = testing::fresh_temp_dir();
  const CliRun r = run_cli("run " + (testing::source_dir() / "examples" / "twisted_bar.json").string() + " -o " +
                           out.string() + " --set solver.max_iterations=1 --set boundary_conditions.1.ramp=3");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("step 1"), std::string::npos) << r.output;
  const nlohmann::json stats = read_json(out / "stats.json");
  EXPECT_EQ(stats["result"], "solver failed");
  EXPECT_FALSE(stats["steps"][0]["accepted"].get<bool>());
  EXPECT_EQ(pvd_entries(out / "surface.pvd"), 1);
  EXPECT_EQ(read_csv(out / "probes.csv").size(), 2u); // header + rest
}

TEST(CliRun, BadInputExitsWith2NamingTheProblem) {
  const auto scene = (testing::source_dir() / "examples" / "cantilever.json").string();
  const auto out = testing::fresh_temp_dir().string();
  struct Case {
    std::string arguments, expected;
  };
  const std::vector<Case> cases{
      {"--set loads.0.region.min=[5,5,5] --set loads.0.region.max=[6,6,6]", "/loads/0"},
      {"--set output.probes.0.point=[9,9,9]", "probe 'tip'"},
      {"--set boundary_conditions.0.region.min=[5,5,5] --set boundary_conditions.0.region.max=[6,6,6]",
       "/boundary_conditions/0"},
      {"--set elasticity.law=hookean", "/elasticity/law"},
      {"--set analysis.time_step=-1", "/analysis/time_step"},
      {"--set nonsense", "nonsense"},
  };
  for (const Case& c : cases) {
    const CliRun r = run_cli("run " + scene + " -o " + out + " " + c.arguments);
    EXPECT_EQ(r.exit_code, 2) << c.arguments << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.arguments << ": " << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  }
}

TEST(CliRun, CantileverAndGradedBeamFollowTimoshenkoBeamTheory) {
  // The default configuration (quadratic frames, region-transition Voronoi weights, voxel samples with smoothed
  // gradients) with the examples' frames against Timoshenko beam theory at the `tip` probe (apps/beam_theory.hpp:
  // clamped at the clamp layer's inner face, the load spread over the tip voxel layer, E(x) of the scene).
  //   cantilever (2 m × 0.4 m, ν = 0): theory 1.23324e-3 m. The reference FEM (hex20 on the same 0.05 m voxels) is
  //     within −0.020% of it (1.23299e-3 m), so beam theory is the exact answer to 0.02% here; 20 frames give
  //     1.2183e-3 m, −1.2%, their measured discretisation error (docs/validation.md: tip error 1.2% at 21 frames).
  //     Tolerance 2%: that error and a margin for the frame placement on another platform.
  //   graded beam (E from 1e4 to 1e6 Pa along 0.5 m, ν = 0.3): theory 1.8505e-2 m. Here beam theory itself is off:
  //     the 3D FEM (hex20 on the 0.01 m voxels, 5,000 elements) gives 1.7904e-2 m, −3.2%, because E changes by a
  //     factor e over 0.11 m, about one section depth, so plane sections do not stay plane near the soft root; the
  //     19 + 1 frames are a further −0.9% from the FEM (1.7742e-2 m in all, −4.1%). Tolerance: below the theory,
  //     and within 6% of it (the two measured deviations, 4.1%, and half again).
  struct Case {
    std::string example;
    double theory, tolerance;
  };
  const double cantilever =
      testing::timoshenko_deflection(1.975, 0.0, 1.95, 2.0, 1.0, 0.4, 0.0, [](double) { return 1e6; });
  const double graded = testing::timoshenko_deflection(0.495, 0.01, 0.49, 0.5, 0.1, 0.1, 0.3, [](double s) {
    return 1e4 * std::pow(100.0, s / 0.5); // the scene's "log" field from 1e4 at x = 0 to 1e6 at x = 0.5
  });
  // Simpson is exact for the homogeneous beam's cubic integrands: the closed form, 1.2332398986816e-3 m.
  EXPECT_NEAR(cantilever, 1.2332398986816e-3, 1e-15);
  for (const Case& c : {Case{"cantilever", cantilever, 0.02}, Case{"graded_beam", graded, 0.06}}) {
    const auto out = testing::fresh_temp_dir();
    const CliRun r =
        run_cli("run " + (testing::source_dir() / "examples" / (c.example + ".json")).string() + " -o " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const double tip = -read_json(out / "stats.json")["final_probe_displacements"]["tip"][2].get<double>();
    EXPECT_NEAR(tip / c.theory, 1.0, c.tolerance) << c.example << ": tip " << tip << " m, theory " << c.theory << " m";
    if (c.example == "graded_beam") {
      EXPECT_LT(tip, c.theory) << "the 3D beam is stiffer than beam theory near its soft root";
    }
  }
}

} // namespace
} // namespace framesim
