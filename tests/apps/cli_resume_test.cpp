// `framesim run --resume DIR` continues a killed or interrupted run from its last checkpoint, bit-identically to a
// run never stopped: every series file, every probe row and the final state are the same bytes. A changed scene,
// a missing, truncated or corrupt checkpoint, or another checkpoint interval is refused with a located error.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "apps/cli_process.hpp"
#include "apps/cli_runner.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

using testing::read_file;
using testing::read_json;

/// A clamped bar of 2 affine frames swaying under gravity: fast steps, a series file every `every` steps.
std::filesystem::path frame_scene(const std::filesystem::path& dir, int steps, int every) {
  return testing::write_file(dir / "sway.json", fmt::format(R"({{
    "grid": {{ "voxel_size": 0.05, "bounds": {{ "min": [0, 0, 0], "max": [0.4, 0.1, 0.1] }} }},
    "materials": [ {{ "name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000 }} ],
    "shapes": [ {{ "type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "gel" }} ],
    "frames": {{ "count": 2 }},
    "model": {{ "frame_type": "affine" }},
    "elasticity": {{ "law": "st_venant_kirchhoff" }},
    "boundary_conditions": [ {{ "type": "clamp", "region": {{ "min": [0, 0, 0], "max": [0.05, 0.1, 0.1] }} }} ],
    "loads": [ {{ "type": "gravity", "acceleration": [0, 0, -9.81] }} ],
    "analysis": {{ "type": "dynamic", "steps": {}, "time_step": 0.01 }},
    "output": {{ "every": {}, "surface": true, "frames": true,
                "probes": [ {{ "name": "tip", "point": [0.39, 0.05, 0.05] }} ] }}
  }})",
                                                            steps, every));
}

/// The same bar as the reference FEM (20-node hexahedra, 2,000+ unknowns): its Newton steps run CG preconditioned
/// by a factorisation lagged from earlier steps, the solver state a checkpoint must cut.
std::filesystem::path fem_scene(const std::filesystem::path& dir, int steps) {
  return testing::write_file(dir / "sway_fem.json", fmt::format(R"({{
    "grid": {{ "voxel_size": 0.05, "bounds": {{ "min": [0, 0, 0], "max": [0.6, 0.15, 0.15] }} }},
    "materials": [ {{ "name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000 }} ],
    "shapes": [ {{ "type": "box", "min": [0, 0, 0], "max": [0.6, 0.15, 0.15], "material": "gel" }} ],
    "model": {{ "kind": "fem" }},
    "elasticity": {{ "law": "stable_neo_hookean" }},
    "boundary_conditions": [ {{ "type": "clamp", "region": {{ "min": [0, 0, 0], "max": [0.05, 0.15, 0.15] }} }} ],
    "loads": [ {{ "type": "gravity", "acceleration": [0, 0, -9.81] }} ],
    "analysis": {{ "type": "dynamic", "steps": {}, "time_step": 0.02 }},
    "output": {{ "every": 1, "surface": true, "probes": [ {{ "name": "tip", "point": [0.59, 0.07, 0.07] }} ] }}
  }})",
                                                                steps));
}

/// The files of a run that must not depend on whether it was stopped and continued (the timings in stats.json and
/// steps.jsonl do): every .vtu and .pvd, and probes.csv.
std::vector<std::filesystem::path> result_files(const std::filesystem::path& out) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out)) {
    const auto ext = entry.path().extension();
    if (ext == ".vtu" || ext == ".pvd" || entry.path().filename() == "probes.csv")
      files.push_back(std::filesystem::relative(entry.path(), out));
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// `resumed` holds the same result files as `whole`, byte for byte, and the same per-step solver reports.
void expect_same_run(const std::filesystem::path& whole, const std::filesystem::path& resumed) {
  const auto files = result_files(whole);
  ASSERT_FALSE(files.empty());
  EXPECT_EQ(result_files(resumed), files);
  for (const auto& f : files)
    EXPECT_TRUE(read_file(whole / f) == read_file(resumed / f)) << f << " differs";
  const nlohmann::json a = read_json(whole / "stats.json");
  const nlohmann::json b = read_json(resumed / "stats.json");
  EXPECT_EQ(b["result"], "ok");
  EXPECT_EQ(b["final_probe_displacements"], a["final_probe_displacements"]);
  EXPECT_EQ(b["totals"]["steps"], a["totals"]["steps"]);
  EXPECT_EQ(b["totals"]["newton_iterations"], a["totals"]["newton_iterations"]);
  ASSERT_EQ(b["steps"].size(), a["steps"].size());
  for (std::size_t s = 0; s < a["steps"].size(); ++s)
    for (const char* key : {"step", "time", "newton_iterations", "energy", "gradient_norm", "kinetic_energy"})
      EXPECT_EQ(b["steps"][s][key], a["steps"][s][key]) << "step " << s + 1 << " " << key;
}

TEST(CliResume, AKilledFrameRunContinuesBitIdentically) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path scene = frame_scene(dir, 6000, 50);
  const std::string every = "--checkpoint-every=500";
  const testing::CliRun whole =
      testing::run_cli("-q run " + scene.string() + " -o " + (dir / "whole").string() + " " + every);
  ASSERT_EQ(whole.exit_code, 0) << whole.output;

  std::mt19937 rng(11);
  std::uniform_int_distribution<int> delay_ms(0, 300);
  for (const int signal : {SIGKILL, SIGTERM}) {
    SCOPED_TRACE(signal == SIGKILL ? "SIGKILL" : "SIGTERM");
    const std::filesystem::path out = dir / (signal == SIGKILL ? "killed" : "terminated");
    const pid_t pid = testing::spawn_cli({"-q", "run", scene.string(), "-o", out.string(), every});
    testing::wait_for_rows(out, 25); // past the checkpoint of step 1000
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ASSERT_EQ(kill(pid, signal), 0);
    const int status = testing::wait_status(pid);
    if (status == 0)
      GTEST_SKIP() << "the run finished before the signal; the machine is faster than this test expects";
    EXPECT_EQ(status, 128 + signal);
    const testing::CliRun resumed = testing::run_cli("-q run --resume " + out.string());
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    expect_same_run(dir / "whole", out);
    const nlohmann::json stats = read_json(out / "stats.json");
    ASSERT_EQ(stats["resumed"].size(), 1U);
    EXPECT_EQ(stats["resumed"][0]["from_step"].get<int>() % 500, 0);
    EXPECT_GE(stats["resumed"][0]["from_step"].get<int>(), 1000);
  }
}

TEST(CliResume, AFemRunWithALaggedFactorisationContinuesBitIdentically) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path scene = fem_scene(dir, 24);
  const std::string every = " --checkpoint-every 8";
  const testing::CliRun whole =
      testing::run_cli("-q run " + scene.string() + " -o " + (dir / "whole").string() + every);
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const nlohmann::json stats = read_json(dir / "whole" / "stats.json");
  ASSERT_GE(stats["free_dofs"].get<int>(), 1000);
  // The lagged factorisation is in use: Newton systems solved by CG on an earlier step's factor.
  ASSERT_GT(stats["linear_solver"]["cg_solves"].get<int>(), 0);

  // An interrupted run (steps 1–13 done, SIGTERM's path), continued from the checkpoint of step 8.
  const std::filesystem::path out = dir / "stopped";
  const testing::CliRun first =
      testing::run_cli("-q run " + scene.string() + " -o " + out.string() + every + " --steps 13");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const testing::CliRun resumed = testing::run_cli("-q run --resume " + out.string() + " --steps 24");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  expect_same_run(dir / "whole", out);
  EXPECT_EQ(read_json(out / "stats.json")["resumed"][0]["from_step"], 8);
}

TEST(CliResume, WithoutACheckpointResumeSaysWhereItLooked) {
  // --checkpoint-every 0 writes none: --resume has nothing to continue and says where it looked.
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path scene = frame_scene(dir, 10, 1);
  ASSERT_EQ(
      testing::run_cli("-q run " + scene.string() + " -o " + (dir / "a").string() + " --checkpoint-every 0").exit_code,
      0);
  const testing::CliRun r = testing::run_cli("-q run --resume " + (dir / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint.bin"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no checkpoint"), std::string::npos) << r.output;
}

TEST(CliResume, RefusesAChangedSceneAnotherIntervalAndDamagedCheckpoints) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path scene = frame_scene(dir, 20, 5);
  const std::filesystem::path out = dir / "run";
  ASSERT_EQ(testing::run_cli("-q run " + scene.string() + " -o " + out.string() +
                             " --checkpoint-every 10 --set "
                             "analysis.time_step=0.005")
                .exit_code,
            0);
  const std::string resume = "-q run --resume " + out.string();

  const testing::CliRun changed = testing::run_cli(resume + " --set analysis.time_step=0.01");
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_NE(changed.output.find("is not the one the run read"), std::string::npos) << changed.output;

  const testing::CliRun interval = testing::run_cli(resume + " --checkpoint-every 5");
  EXPECT_EQ(interval.exit_code, 2) << interval.output;
  EXPECT_NE(interval.output.find("every 10 steps, not 5"), std::string::npos) << interval.output;

  const testing::CliRun elsewhere = testing::run_cli(resume + " -o " + (dir / "other").string());
  EXPECT_EQ(elsewhere.exit_code, 2) << elsewhere.output;
  EXPECT_NE(elsewhere.output.find("continues in its own directory"), std::string::npos) << elsewhere.output;

  // The scene file edited after the run: its bytes are part of the fingerprint.
  {
    std::ofstream append(scene, std::ios::app);
    append << "\n";
  }
  const testing::CliRun edited = testing::run_cli(resume);
  EXPECT_EQ(edited.exit_code, 2) << edited.output;
  EXPECT_NE(edited.output.find("a changed scene cannot continue"), std::string::npos) << edited.output;

  const std::filesystem::path checkpoint = out / "checkpoint.bin";
  const std::string bytes = read_file(checkpoint);
  ASSERT_GT(bytes.size(), 200U);
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);
  testing::write_file(checkpoint, flipped);
  const testing::CliRun corrupt = testing::run_cli(resume);
  EXPECT_EQ(corrupt.exit_code, 2) << corrupt.output;
  EXPECT_NE(corrupt.output.find("corrupt"), std::string::npos) << corrupt.output;

  testing::write_file(checkpoint, bytes.substr(0, 30));
  const testing::CliRun truncated = testing::run_cli(resume);
  EXPECT_EQ(truncated.exit_code, 2) << truncated.output;
  EXPECT_NE(truncated.output.find("checkpoint"), std::string::npos) << truncated.output;

  testing::write_file(checkpoint, "not a checkpoint at all");
  const testing::CliRun other = testing::run_cli(resume);
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("is not a framesim checkpoint"), std::string::npos) << other.output;
}

TEST(CliResume, AFinishedRunExtendedByMoreStepsEqualsTheLongerRun) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path scene = frame_scene(dir, 30, 1);
  ASSERT_EQ(testing::run_cli("-q run " + scene.string() + " -o " + (dir / "long").string() +
                             " --steps 50 --checkpoint-every 10")
                .exit_code,
            0);
  const std::filesystem::path out = dir / "extended";
  ASSERT_EQ(testing::run_cli("-q run " + scene.string() + " -o " + out.string() + " --checkpoint-every 10").exit_code,
            0);
  const testing::CliRun more = testing::run_cli("-q run --resume " + out.string() + " --steps 50");
  ASSERT_EQ(more.exit_code, 0) << more.output;
  expect_same_run(dir / "long", out);
}

TEST(CliResume, ACheckpointBetweenTwoSeriesWritesContinuesTheSeries) {
  // Series every 3 steps, checkpoints every 10: the checkpoint of step 20 lies after the write of step 18.
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path scene = frame_scene(dir, 30, 3);
  ASSERT_EQ(testing::run_cli("-q run " + scene.string() + " -o " + (dir / "whole").string() + " --checkpoint-every 10")
                .exit_code,
            0);
  const std::filesystem::path out = dir / "stopped";
  ASSERT_EQ(testing::run_cli("-q run " + scene.string() + " -o " + out.string() + " --checkpoint-every 10 --steps 25")
                .exit_code,
            0);
  const testing::CliRun resumed = testing::run_cli("-q run --resume " + out.string() + " --steps 30");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  expect_same_run(dir / "whole", out);
  EXPECT_EQ(read_json(out / "stats.json")["resumed"][0]["from_step"], 20);
}

} // namespace
} // namespace framesim
