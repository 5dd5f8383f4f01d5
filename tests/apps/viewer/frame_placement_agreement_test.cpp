// `framesim weights`, `framesim run` and the viewer's model construction place the same frames for a scene with
// "frames": {"placement": "error_insertion"} (all three call pipeline::precompute): the frame rest positions
// of weights' frames.vtu, of run's first frames series file and of the view model's precomputation agree
// exactly, and both commands' stats.json count them alike.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"
#include "core/view_model.hpp"
#include "support/paths.hpp"

namespace framesim::viewer {
namespace {

/// The points of a .vtu written by io::write_vtu (appended raw Float64 "Points", UInt64 headers).
std::vector<Eigen::Vector3d> vtu_points(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t points = text.find("<Points>");
  const std::size_t attribute = text.find("offset=\"", points);
  const std::size_t appended = text.find("<AppendedData encoding=\"raw\">");
  if (points == std::string::npos || attribute == std::string::npos || appended == std::string::npos ||
      text.find("Float64", points) > attribute)
    throw std::runtime_error(path.string() + ": no appended Float64 Points");
  const std::size_t offset = std::stoull(text.substr(attribute + 8));
  const std::size_t start = text.find('_', appended) + 1 + offset;
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, text.data() + start, sizeof bytes);
  std::vector<Eigen::Vector3d> out(bytes / (3 * sizeof(double)));
  for (std::size_t i = 0; i < out.size(); ++i)
    std::memcpy(out[i].data(), text.data() + start + sizeof bytes + i * 3 * sizeof(double), 3 * sizeof(double));
  return out;
}

TEST(FramePlacementAgreement, WeightsRunAndTheViewerPlaceTheSameErrorInsertedFrames) {
  // A coarse cantilever (voxel 0.1 m, 21 × 4 × 4), clamped behind x = 0, a tip load: 3 frames placed first, then
  // the automatic frames grow to 6 where the residual indicator of pilot solves is largest.
  const nlohmann::json scene = nlohmann::json::parse(R"({
    "name": "insertion_agreement",
    "grid": {"voxel_size": 0.1, "bounds": {"min": [-0.1, 0, 0], "max": [2.0, 0.4, 0.4]}},
    "materials": [{"name": "rubber", "E": 1e6, "nu": 0.0, "rho": 1000}],
    "shapes": [{"type": "box", "min": [-0.1, 0, 0], "max": [2.0, 0.4, 0.4], "material": "rubber"}],
    "frames": {"count": 6, "placement": "error_insertion", "insertion": {"start": 3}},
    "elasticity": {"law": "linear"},
    "boundary_conditions": [{"type": "clamp", "name": "root", "region": {"min": [-0.1, 0, 0], "max": [0.0, 0.4, 0.4]}}],
    "loads": [{"type": "force", "region": {"min": [1.9, 0, 0], "max": [2.0, 0.4, 0.4]}, "force": [0, 0, -1]}],
    "analysis": {"type": "static", "steps": 1}
  })");
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path file = dir / "insertion_agreement.json";
  std::ofstream(file) << scene.dump(2);

  const testing::CliRun weights = testing::run_cli("weights " + file.string() + " -o " + (dir / "weights").string());
  ASSERT_EQ(weights.exit_code, 0) << weights.output;
  const testing::CliRun run = testing::run_cli("run " + file.string() + " -o " + (dir / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::unique_ptr<ViewModel> view = build_view_model(file, {});

  const auto& frames = view->pre.placement.frames;
  ASSERT_EQ(frames.size(), 7U) << "6 automatic frames and the clamp's";
  std::vector<Eigen::Vector3d> viewer;
  for (const auto& f : frames)
    viewer.push_back(f.rest_position);
  const std::span<const Eigen::Vector3d> simulated = view->sim->model().rest_positions();
  ASSERT_EQ(simulated.size(), viewer.size());
  for (std::size_t i = 0; i < viewer.size(); ++i)
    EXPECT_EQ(simulated[i], viewer[i]) << "the view model simulates the frames it precomputed, frame " << i;

  const std::vector<Eigen::Vector3d> from_weights = vtu_points(dir / "weights" / "frames.vtu");
  std::filesystem::path first_series;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "run" / "frames"))
    if (first_series.empty() || entry.path() < first_series)
      first_series = entry.path();
  ASSERT_FALSE(first_series.empty());
  const std::vector<Eigen::Vector3d> from_run = vtu_points(first_series); // step 0: every frame at rest
  ASSERT_EQ(from_weights.size(), viewer.size());
  ASSERT_EQ(from_run.size(), viewer.size());
  for (std::size_t i = 0; i < viewer.size(); ++i) {
    EXPECT_EQ(from_weights[i], viewer[i]) << "weights' frame " << i;
    EXPECT_EQ(from_run[i], viewer[i]) << "run's frame " << i;
  }
  EXPECT_EQ(testing::read_json(dir / "weights" / "stats.json")["frames"]["total"].get<std::size_t>(), viewer.size());
  EXPECT_EQ(testing::read_json(dir / "run" / "stats.json")["frames"].get<std::size_t>(), viewer.size());
}

} // namespace
} // namespace framesim::viewer
