// framesim-view under Xvfb (skipped with a message when xvfb-run is not installed): the screenshot shows the
// object and a scripted drag moves it where it was pulled. With no display, bad scenes or options exit with the
// loader's error, and a good scene with a clear message.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <unistd.h>

#include <fmt/format.h>

#include "apps/cli_runner.hpp"
#include "core/orbit_camera.hpp"
#include "support/paths.hpp"
#include "support/png_reader.hpp"

namespace framesim::viewer {
namespace {

using ViewRun = testing::CliRun;

bool have_xvfb() {
  return std::system("command -v xvfb-run > /dev/null 2>&1") == 0;
}

/// Runs framesim-view under a 1280×720 virtual screen, or, with `display` false, with no display at all.
ViewRun run_view(const std::string& arguments, bool display = true) {
  // Under the sanitizers, LeakSanitizer reports two 56-byte blocks that Mesa allocates in a driver it unloads
  // before exit: their stacks are gone, so no suppression can name them. The viewer process runs without leak
  // checking; its window-free core is leak-checked in-process by the other tests (core/).
  const std::string no_leak_check = "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" ";
  const std::string viewer = testing::viewer_path() + " " + arguments + " 2>&1";
  if (!display)
    return testing::run_command("env -u DISPLAY " + no_leak_check + viewer);
  // ctest runs tests in parallel, and xvfb-run -a takes the first display number from its start whose lock
  // file is absent: two runs starting at once can pick the same one, and the loser's Xvfb fails to start. Each
  // process starts its search far from those of the processes launched just before and after it (ctest's
  // consecutive pids), and a run whose Xvfb could not start is tried again on another number.
  ViewRun r;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const int first = 100 + static_cast<int>((static_cast<long>(getpid()) * 37 + attempt * 401) % 3000);
    r = testing::run_command(
        fmt::format("{}xvfb-run -a -n {} -s '-screen 0 1280x720x24' {}", no_leak_check, first, viewer));
    if (r.output.find("Xvfb failed to start") == std::string::npos)
      break;
  }
  return r;
}

/// A beam 0.4 × 0.1 × 0.1 m clamped at x = 0, soft, 4 frames, dynamic: small enough for a test.
const char* BEAM = R"({
  "grid": {"voxel_size": 0.025, "bounds": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1]}},
  "materials": [{"name": "gel", "E": 2e4, "nu": 0.3, "rho": 1000}],
  "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "material": "gel"}],
  "frames": {"count": 4},
  "elasticity": {"law": "corotational"},
  "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.025, 0.1, 0.1]}}],
  "analysis": {"type": "dynamic", "time_step": 0.01, "damping": {"mass": 5}}
})";

constexpr int WIDTH = 1280, HEIGHT = 720;
const io::Rgb BACKGROUND{237, 240, 245}; // the renderer's clear colour (0.93, 0.94, 0.96)

bool is_background(io::Rgb c) {
  return std::abs(c.r - BACKGROUND.r) <= 2 && std::abs(c.g - BACKGROUND.g) <= 2 && std::abs(c.b - BACKGROUND.b) <= 2;
}

/// The pixel where rest point `p` appears with the viewer's initial camera (fitted to the beam's box).
Eigen::Vector2d pixel_of(const Eigen::Vector3d& p) {
  OrbitCamera camera;
  camera.fit(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.4, 0.1, 0.1)));
  const Eigen::Vector3d ndc = camera.project(p, static_cast<double>(WIDTH) / HEIGHT);
  return {(ndc.x() + 1.0) * 0.5 * WIDTH, (1.0 - ndc.y()) * 0.5 * HEIGHT};
}

class ViewerWindow : public ::testing::Test {
protected:
  void SetUp() override {
    if (!have_xvfb())
      GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb): the viewer's window tests need a display";
    dir = testing::fresh_temp_dir();
    scene = testing::write_file(dir / "beam.json", BEAM);
  }
  std::filesystem::path dir, scene;
};

TEST_F(ViewerWindow, TheScreenshotShowsTheObject) {
  const auto shot = dir / "shot.png";
  const ViewRun r = run_view(fmt::format("{} -q --width {} --height {} --frames 3 --screenshot {}", scene.string(),
                                         WIDTH, HEIGHT, shot.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::RasterImage image = testing::read_png(shot);
  ASSERT_EQ(image.width, WIDTH);
  ASSERT_EQ(image.height, HEIGHT);
  // The beam covers the middle of the picture: its centre and its two ends are not background, the corners
  // (outside the object and the panels) are.
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.2, 0.05, 0.05), Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector3d(0.35, 0.05, 0.05)}) {
    const Eigen::Vector2d px = pixel_of(p);
    EXPECT_FALSE(is_background(image.at(static_cast<int>(px.x()), static_cast<int>(px.y()))))
        << "rest point (" << p.transpose() << ") at pixel (" << px.transpose() << ")";
  }
  EXPECT_TRUE(is_background(image.at(WIDTH / 2, HEIGHT - 3)));
  int object = 0;
  for (int y = 0; y < HEIGHT; ++y)
    for (int x = 0; x < WIDTH; ++x)
      object += is_background(image.at(x, y)) ? 0 : 1;
  EXPECT_GT(object, WIDTH * HEIGHT / 20) << "the object (and the panels) cover more than 5% of the picture";
}

TEST_F(ViewerWindow, AScriptedDragMovesTheObjectWhereItIsPulled) {
  const auto still = dir / "still.png", pulled = dir / "pulled.png";
  const std::string common = fmt::format("{} -q --width {} --height {} --frames 30", scene.string(), WIDTH, HEIGHT);
  ASSERT_EQ(run_view(common + " --screenshot " + still.string()).exit_code, 0);
  // Pull the free end's top up by 0.15 m.
  const ViewRun r = run_view(common + " --drag \"0.39,0.05,0.09:0,0,0.15\" --screenshot " + pulled.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::RasterImage a = testing::read_png(still), b = testing::read_png(pulled);
  // Where the pictures differ (outside the text panels, whose numbers change): around and above the free end.
  const Eigen::Vector2d free_end = pixel_of(Eigen::Vector3d(0.4, 0.05, 0.1));
  const Eigen::Vector2d clamped_end = pixel_of(Eigen::Vector3d(0.0, 0.05, 0.1));
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int changed = 0;
  for (int y = 0; y < HEIGHT; ++y)
    for (int x = 0; x < WIDTH; ++x) {
      const io::Rgb p = a.at(x, y), q = b.at(x, y);
      const bool panel = y < 115 || x > WIDTH - 380 || (x < 280 && y > HEIGHT - 100);
      if (!panel && (std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b) > 30)) {
        sum += Eigen::Vector2d(x, y);
        ++changed;
      }
    }
  ASSERT_GT(changed, 500) << "the drag changes the picture";
  const Eigen::Vector2d centroid = sum / changed;
  EXPECT_LT((centroid - free_end).norm(), (centroid - clamped_end).norm())
      << "changes centred at (" << centroid.transpose() << "), free end at (" << free_end.transpose()
      << "), clamped end at (" << clamped_end.transpose() << ")";
  EXPECT_LT(centroid.y(), free_end.y() + 40.0) << "pulled up, not down";
}

TEST_F(ViewerWindow, RecordWritesEveryFrameAndRebuildSwapsTheModel) {
  const auto record = dir / "record";
  // Rebuild with 7 frames and hat functions at frame 1 of 3: the pictures after it show the new model.
  const ViewRun r = run_view(fmt::format("{} --width 320 --height 200 --frames 3 --record {} --rebuild 1:7:hat",
                                         scene.string(), record.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (int f = 0; f < 3; ++f) {
    const auto file = record / fmt::format("frame_{:06d}.png", f);
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    const io::RasterImage image = testing::read_png(file);
    EXPECT_EQ(image.width, 320);
    EXPECT_EQ(image.height, 200);
  }
  EXPECT_FALSE(std::filesystem::exists(record / "frame_000003.png"));
  EXPECT_NE(r.output.find("rebuilt: beam.json: 7 frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hat"), std::string::npos) << r.output;

  const ViewRun bad = run_view(scene.string() + " --frames 3 --rebuild 1:7:cubic", false);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--rebuild \"1:7:cubic\""), std::string::npos) << bad.output;
}

TEST(ViewerInput, BadScenesAndOptionsExitWithTheLoadersErrorBeforeAnyWindowOpens) {
  // No display: every bad scene or option is reported (exit 2) before the viewer would need one (exit 3).
  const auto dir = testing::fresh_temp_dir();
  const auto scene = testing::write_file(dir / "beam.json", BEAM);
  const auto bad = testing::write_file(dir / "bad.json", R"({"grid": {"voxel_size": 0.1}, "materialz": []})");
  ViewRun r = run_view(bad.string() + " --frames 1 --screenshot " + (dir / "x.png").string(), false);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("materialz"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));

  const auto broken = testing::write_file(dir / "broken.json", "{\"grid\": ");
  r = run_view(broken.string() + " --frames 1", false);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("broken.json"), std::string::npos) << r.output;

  r = run_view((dir / "missing.json").string() + " --frames 1", false);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.json"), std::string::npos) << r.output;

  r = run_view(scene.string() + " --drag \"1,2:0,0,1\" --frames 1", false);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--drag \"1,2:0,0,1\": expected \"x,y,z:dx,dy,dz\""), std::string::npos) << r.output;

  r = run_view(scene.string() + " --drag \"5,5,5:0,0,1\" --frames 1 --screenshot " + (dir / "y.png").string(), false);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--drag point"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "y.png"));
}

TEST(ViewerNoDisplay, ExitsWithAMessageInsteadOfCrashing) {
  // Without a display, the window cannot open: a clear message, exit 3.
  const auto dir = testing::fresh_temp_dir();
  const auto scene = testing::write_file(dir / "beam.json", BEAM);
  const ViewRun r = run_view("--frames 1 " + scene.string() + " -q", false);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("xvfb-run"), std::string::npos) << r.output;
}

} // namespace
} // namespace framesim::viewer
