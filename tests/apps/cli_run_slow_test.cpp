// The full twisted-bar example (180° in 24 load steps, stable Neo-Hookean): every step converges, and the middle
// cross-section has turned by half the end rotation, 90°. Slow (about a minute on two cores).
#include <gtest/gtest.h>

#include <cmath>

#include "apps/cli_runner.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

TEST(CliRunSlow, TwistedBarConvergesAtEveryStepAndTheMiddleTurnsBy90Degrees) {
  const auto out = testing::fresh_temp_dir();
  const testing::CliRun r = testing::run_cli(
      "run " + (testing::source_dir() / "examples" / "twisted_bar.json").string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json stats = testing::read_json(out / "stats.json");
  ASSERT_EQ(stats["steps"].size(), 24u);
  for (const auto& step : stats["steps"]) {
    EXPECT_TRUE(step["accepted"].get<bool>()) << step.dump();
    EXPECT_LT(step["newton_iterations"].get<int>(), 50) << step.dump();
  }
  // The corner (0.5, 0.0125, 0.0125) is (−0.0875, −0.0875) from the axis; turned by 90° about +x it goes to
  // (+0.0875, −0.0875): displacement ≈ (0, 0.175, 0). A uniform twist is exact for a long bar; the clamped
  // ends warp the section, so allow 10% of the corner's travel.
  const auto u = stats["final_probe_displacements"]["middle_corner"];
  EXPECT_NEAR(u[1].get<double>(), 0.175, 0.0175);
  EXPECT_NEAR(u[2].get<double>(), 0.0, 0.0175);
}

} // namespace
} // namespace framesim
