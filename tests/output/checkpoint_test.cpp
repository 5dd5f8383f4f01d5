// Checkpoints round-trip a run's state bit for bit, and a damaged file (any byte changed, cut at any length, another
// format) is refused with an InputError naming it, never read as a state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "framesim/core/error.hpp"
#include "framesim/output/checkpoint.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

output::Checkpoint sample_checkpoint() {
  output::Checkpoint c;
  c.scene = "examples/beam.json";
  c.overrides = {"frames.count=4", "analysis.time_step=0.005"};
  c.scene_hash = 0x0123456789abcdefULL;
  c.steps = 400;
  c.every = 50;
  c.state.q = Eigen::VectorXd::LinSpaced(36, -1.0, 1.0).array().sin();
  c.state.q[3] = std::numeric_limits<double>::denorm_min();
  c.state.q[4] = -0.0;
  c.state.v = c.state.q * (1.0 / 3.0);
  c.state.time = 0.1 * 3; // not a short decimal
  c.state.time_base = 0.1;
  c.state.step = 150;
  c.state.step_base = 20;
  c.stats = {{"newton_iterations", 321}, {"solve_seconds", 1.25}};
  return c;
}

void expect_bitwise_equal(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)), 0);
}

TEST(Checkpoint, RoundTripsTheStateBitForBit) {
  const auto file = testing::fresh_temp_dir() / "checkpoint.bin";
  const output::Checkpoint c = sample_checkpoint();
  output::write_checkpoint(file, c);
  const output::Checkpoint r = output::read_checkpoint(file);
  EXPECT_EQ(r.scene, c.scene);
  EXPECT_EQ(r.overrides, c.overrides);
  EXPECT_EQ(r.scene_hash, c.scene_hash);
  EXPECT_EQ(r.steps, c.steps);
  EXPECT_EQ(r.every, c.every);
  expect_bitwise_equal(r.state.q, c.state.q);
  expect_bitwise_equal(r.state.v, c.state.v);
  EXPECT_EQ(r.state.q_previous.size(), 0);
  EXPECT_EQ(std::memcmp(&r.state.time, &c.state.time, sizeof(double)), 0);
  EXPECT_EQ(r.state.time_base, c.state.time_base);
  EXPECT_EQ(r.state.step, 150);
  EXPECT_EQ(r.state.step_base, 20);
  EXPECT_EQ(r.stats, c.stats);
}

TEST(Checkpoint, ADamagedFileIsRefusedWithItsName) {
  const auto dir = testing::fresh_temp_dir();
  const auto good = dir / "checkpoint.bin";
  output::write_checkpoint(good, sample_checkpoint());
  const std::string bytes = testing::read_file(good);
  const auto bad = dir / "damaged.bin";
  const auto expect_refused = [&](const std::string& content, const std::string& what) {
    testing::write_file(bad, content);
    try {
      (void)output::read_checkpoint(bad);
      ADD_FAILURE() << what << " was read as a checkpoint";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("damaged.bin"), std::string::npos) << e.what();
    }
  };
  for (std::size_t at = 0; at < bytes.size(); at += 7) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x01);
    expect_refused(flipped, "a flipped byte at " + std::to_string(at));
  }
  for (std::size_t length = 0; length < bytes.size(); length += 5)
    expect_refused(bytes.substr(0, length), "a checkpoint cut at " + std::to_string(length));
  expect_refused(bytes + "x", "trailing bytes");
  expect_refused("framesim checkpoint 9\n" + bytes.substr(22), "another version");
  EXPECT_THROW((void)output::read_checkpoint(dir / "none.bin"), InputError);
}

TEST(Checkpoint, TheSceneFingerprintSeesTheFileAndTheOverrides) {
  const auto dir = testing::fresh_temp_dir();
  const auto scene = testing::write_file(dir / "s.json", "{\"a\": 1}\n");
  const auto h = output::scene_fingerprint(scene, {"a=2"});
  EXPECT_EQ(output::scene_fingerprint(scene, {"a=2"}), h);
  EXPECT_NE(output::scene_fingerprint(scene, {"a=3"}), h);
  EXPECT_NE(output::scene_fingerprint(scene, {}), h);
  EXPECT_NE(output::scene_fingerprint(scene, {"a=2", "b=1"}), h);
  testing::write_file(scene, "{\"a\": 1} \n");
  EXPECT_NE(output::scene_fingerprint(scene, {"a=2"}), h);
  EXPECT_THROW((void)output::scene_fingerprint(dir / "missing.json", {}), InputError);
}

} // namespace
} // namespace framesim
