// Interrupted runs keep their data: SIGTERM and SIGINT end `framesim run` after the current step with stats.json
// ("result": "interrupted") and series that end at the last completed step, exit 128 + the signal; SIGKILL at any
// moment leaves only complete files (every result file is written under a temporary name and renamed).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "apps/cli_process.hpp"
#include "apps/cli_runner.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

using testing::probe_rows;
using testing::read_file;
using testing::read_json;
using testing::wait_for_rows;
using testing::wait_status;

/// A small dynamic scene (a bar of 32 voxels with 2 frames, clamped, under gravity) run for many steps, every step
/// written, started in the background.
pid_t start_run(const std::filesystem::path& out) {
  const std::filesystem::path scene = testing::write_file(out.parent_path() / "sway.json", R"({
    "grid": { "voxel_size": 0.05, "bounds": { "min": [0, 0, 0], "max": [0.4, 0.1, 0.1] } },
    "materials": [ { "name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "gel" } ],
    "frames": { "count": 2 },
    "model": { "frame_type": "affine" },
    "boundary_conditions": [ { "type": "clamp", "region": { "min": [0, 0, 0], "max": [0.05, 0.1, 0.1] } } ],
    "loads": [ { "type": "gravity", "acceleration": [0, 0, -9.81] } ],
    "analysis": { "type": "dynamic", "steps": 100000, "time_step": 0.01 },
    "output": { "every": 1, "surface": true, "probes": [ { "name": "tip", "point": [0.39, 0.05, 0.05] } ] }
  })");
  return testing::spawn_cli({"-q", "run", scene.string(), "-o", out.string()});
}

/// What is on disk agrees with itself: every .pvd and .vtu is complete XML (ends with its closing tag), every file a
/// series names exists and is complete, every probe row has all its columns, stats.json (if any) parses. Returns the
/// number of datasets the surface series lists.
int check_consistent(const std::filesystem::path& out) {
  int datasets = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out)) {
    const std::filesystem::path& p = entry.path();
    if (p.filename().string().find(".partial-") != std::string::npos)
      continue; // a temporary file a SIGKILL left between open and rename: never a result file
    if (p.extension() == ".pvd" || p.extension() == ".vtu") {
      const std::string text = read_file(p);
      EXPECT_TRUE(text.ends_with("</VTKFile>\n")) << p << " is truncated";
    }
    if (p.extension() == ".pvd") {
      const std::string text = read_file(p);
      for (std::size_t at = text.find("file=\""); at != std::string::npos; at = text.find("file=\"", at + 1)) {
        const std::size_t end = text.find('"', at + 6);
        const std::filesystem::path file = out / text.substr(at + 6, end - at - 6);
        EXPECT_TRUE(std::filesystem::exists(file)) << p << " names " << file << ", which is missing";
        if (p.filename() == "frames.pvd")
          ++datasets;
      }
    }
  }
  std::ifstream probes(out / "probes.csv");
  std::string header;
  std::getline(probes, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  for (std::string row; std::getline(probes, row);) {
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), columns) << "a partial probe row: " << row;
  }
  if (std::filesystem::exists(out / "stats.json")) {
    EXPECT_NO_THROW((void)read_json(out / "stats.json"));
  }
  return datasets;
}

TEST(CliInterrupt, SigtermAndSigintEndTheRunAfterTheCurrentStepWithItsStatistics) {
  for (const int signal : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(signal == SIGTERM ? "SIGTERM" : "SIGINT");
    const std::filesystem::path out = testing::fresh_temp_dir() / "run";
    const pid_t pid = start_run(out);
    wait_for_rows(out, 3);
    ASSERT_EQ(kill(pid, signal), 0);
    EXPECT_EQ(wait_status(pid), 128 + signal);

    const nlohmann::json stats = read_json(out / "stats.json");
    EXPECT_EQ(stats["result"], "interrupted");
    const int last = stats["interrupted"]["last_completed_step"];
    EXPECT_GE(last, 3);
    EXPECT_EQ(stats["interrupted"]["signal"], signal == SIGTERM ? "SIGTERM" : "SIGINT");
    EXPECT_EQ(stats["totals"]["steps"], last);
    EXPECT_EQ(stats["steps"].size(), static_cast<std::size_t>(last));
    // The series and the probes end at the last completed step: rest state plus one dataset per step.
    EXPECT_EQ(check_consistent(out), last + 1);
    EXPECT_EQ(probe_rows(out), last + 1);
    for (const auto& entry : std::filesystem::recursive_directory_iterator(out))
      EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos) << entry.path();
  }
}

TEST(CliInterrupt, SigkillAtAnyMomentLeavesOnlyCompleteFiles) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> delay_ms(0, 400);
  for (int attempt = 0; attempt < 4; ++attempt) {
    SCOPED_TRACE(::testing::Message() << "attempt " << attempt);
    const std::filesystem::path out = testing::fresh_temp_dir() / "run";
    const pid_t pid = start_run(out);
    wait_for_rows(out, 1 + attempt);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    EXPECT_EQ(wait_status(pid), 128 + SIGKILL);
    EXPECT_GE(check_consistent(out), 1);
  }
}

TEST(CliInterrupt, SigtermStopsAValidationWithTheRunsItCompleted) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path scene = testing::write_file(dir / "bar.json", R"({
    "grid": { "voxel_size": 0.05, "bounds": { "min": [0, 0, 0], "max": [0.4, 0.1, 0.1] } },
    "materials": [ { "name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000 } ],
    "shapes": [ { "type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "gel" } ],
    "frames": { "count": 2 },
    "boundary_conditions": [ { "type": "clamp", "region": { "min": [0, 0, 0], "max": [0.05, 0.1, 0.1] } } ],
    "loads": [ { "type": "gravity", "acceleration": [0, 0, -9.81] } ],
    "analysis": { "type": "static", "steps": 4 }
  })");
  // 300 frame-model runs: far longer than the half second before the signal.
  std::string values = "2";
  for (int i = 1; i < 300; ++i)
    values += i % 2 == 0 ? ",2" : ",3";
  const std::filesystem::path out = dir / "validation";
  const pid_t pid =
      testing::spawn_cli({"-q", "validate", scene.string(), "-o", out.string(), "--sweep", "frames.count=" + values});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  ASSERT_EQ(wait_status(pid), 128 + SIGTERM);
  const nlohmann::json v = read_json(out / "validation.json");
  EXPECT_EQ(v["result"], "interrupted");
  EXPECT_EQ(v["interrupted"]["signal"], "SIGTERM");
  EXPECT_LT(v["runs"].size(), 300U);
  EXPECT_EQ(v["interrupted"]["completed_runs"], v["runs"].size());
  for (const auto& run : v["runs"]) {
    EXPECT_TRUE(run["ok"].get<bool>()) << run.dump(); // a run cut short is never reported as a result
  }
}

} // namespace
} // namespace framesim
