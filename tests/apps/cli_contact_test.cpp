// `framesim run` on the contact examples: the drop writes the contact and obstacle series and its stats show
// every collision point above the ground and the weight carried; the world file runs both bodies in one solve with
// every body's series in its own folder and the bodies apart at every step; a world whose bodies overlap is bad
// input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "apps/cli_runner.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

using testing::CliRun;
using testing::read_json;
using testing::run_cli;

TEST(CliContact, TheDropWritesContactSeriesAndRestsOnTheGround) {
  const auto out = testing::fresh_temp_dir();
  const CliRun r =
      run_cli("run " + (testing::source_dir() / "examples" / "drop_on_ground.json").string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* file :
       {"contact.pvd", "obstacles.pvd", "contact/contact_000060.vtu", "obstacles/obstacles_000060.vtu"})
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  const nlohmann::json stats = read_json(out / "stats.json");
  const nlohmann::json& contact = stats["contact"];
  EXPECT_GT(contact["collision_points"].get<int>(), 500);
  EXPECT_GT(contact["min_distance_over_run"].get<double>(), 0.0);
  for (const auto& step : stats["steps"])
    EXPECT_GT(step["contact"]["min_distance"].get<double>(), 0.0) << step.dump();
  // The rubber block (1 dm³ at 1,000 kg/m³) with its core (a 2.5 cm ball, 200 kg/m³ denser): 1.013 kg.
  const double weight = (1e-3 + 4.0 / 3.0 * M_PI * std::pow(0.025, 3) * 200.0 / 1000.0) * 1000.0 * 9.81;
  EXPECT_NEAR(contact["normal_force"][2].get<double>(), weight, 0.03 * weight); // the core is voxelised
  EXPECT_NEAR(contact["force_on_obstacles"]["ground"][2].get<double>(), -contact["normal_force"][2].get<double>(),
              1e-6 * weight);
}

TEST(CliContact, AWorldFileRunsItsBodiesTogether) {
  const auto out = testing::fresh_temp_dir();
  const CliRun r =
      run_cli("run " + (testing::source_dir() / "examples" / "two_blocks.json").string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* file : {"base/surface.pvd", "cube/surface.pvd", "base/contact.pvd", "cube/obstacles.pvd"})
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  const nlohmann::json stats = read_json(out / "stats.json");
  EXPECT_EQ(stats["result"], "ok");
  ASSERT_EQ(stats["bodies"].size(), 2u);
  bool touched = false;
  for (const auto& step : stats["steps"]) {
    if (step["min_body_distance"].is_number()) {
      EXPECT_GT(step["min_body_distance"].get<double>(), 0.0) << step.dump();
      touched = true;
    }
  }
  EXPECT_TRUE(touched);
  // The cube (0.216 kg) rests on the base: the base pushes it up with its weight.
  const double cube = 0.216 * 9.81;
  EXPECT_NEAR(stats["final_contact"]["cube"]["body_contact_force"][2].get<double>(), cube, 0.02 * cube);
}

TEST(CliContact, OverlappingBodiesAreBadInput) {
  const auto dir = testing::fresh_temp_dir();
  std::ifstream in(testing::source_dir() / "examples" / "two_blocks.json");
  nlohmann::json world = nlohmann::json::parse(in);
  world["bodies"][1]["grid"]["bounds"]["min"][2] = 0.0305;
  world["bodies"][1]["shapes"][0]["min"][2] = 0.0305;
  std::ofstream(dir / "overlap.json") << world.dump(2);
  const CliRun r = run_cli("run " + (dir / "overlap.json").string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("starts inside body"), std::string::npos) << r.output;
}

} // namespace
} // namespace framesim
