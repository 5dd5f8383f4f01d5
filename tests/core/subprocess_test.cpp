// Running programs without a shell: arguments reach the program as they are (quotes, semicolons and $(...) in a
// file name stay part of it), exit statuses and signals come back, a missing program is −1.
#include "framesim/core/subprocess.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/paths.hpp"

namespace framesim {
namespace {

TEST(Subprocess, FindsProgramsOnThePath) {
  EXPECT_TRUE(core::find_program("sh").has_value());
  EXPECT_FALSE(core::find_program("framesim-no-such-program").has_value());
  EXPECT_FALSE(core::find_program("").has_value());
  EXPECT_TRUE(core::find_program("/bin/sh").has_value());
}

TEST(Subprocess, ArgumentsAreNeverParsedByAShell) {
  const std::filesystem::path dir = testing::fresh_temp_dir();
  const std::filesystem::path odd = dir / "it's; touch pwned $(touch pwned2) `touch pwned3`";
  EXPECT_EQ(core::run_program({"touch", odd.string()}), 0);
  EXPECT_TRUE(std::filesystem::exists(odd));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir))
    ++files;
  EXPECT_EQ(files, 1); // nothing else was run
}

TEST(Subprocess, ReportsExitStatusSignalsAndMissingPrograms) {
  EXPECT_EQ(core::run_program({"sh", "-c", "exit 3"}), 3);
  EXPECT_EQ(core::run_program({"sh", "-c", "kill -TERM $$"}), 128 + 15);
  EXPECT_EQ(core::run_program({"framesim-no-such-program"}), -1);
  EXPECT_EQ(core::run_program({}), -1);
}

} // namespace
} // namespace framesim
