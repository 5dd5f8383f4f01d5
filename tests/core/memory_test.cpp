// Memory estimates before large allocations: sizes parse as users write them, the estimate is compared with the
// available memory and with --max-memory, and a refusal names what needed the memory, the figures and the advice.
#include <gtest/gtest.h>

#include <string>

#include "framesim/core/error.hpp"
#include "framesim/core/memory.hpp"

namespace framesim {
namespace {

/// Restores "no limit" when a test ends.
struct LimitGuard {
  ~LimitGuard() { set_memory_limit(0); }
};

TEST(Memory, SizesParseWithBinarySuffixes) {
  EXPECT_EQ(parse_memory_size("1024", "--max-memory"), 1024U);
  EXPECT_EQ(parse_memory_size("8G", "--max-memory"), 8ULL << 30);
  EXPECT_EQ(parse_memory_size("512MiB", "--max-memory"), 512ULL << 20);
  EXPECT_EQ(parse_memory_size("1.5g", "--max-memory"), 3ULL << 29);
  EXPECT_EQ(parse_memory_size("2kb", "--max-memory"), 2048U);
  EXPECT_EQ(parse_memory_size("1T", "--max-memory"), 1ULL << 40);
  for (const char* bad : {"", "G", "abc", "-1G", "0", "5X", "1GG", "nan", "inf", "1e30"}) {
    try {
      (void)parse_memory_size(bad, "--max-memory");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--max-memory"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a memory size"), std::string::npos) << e.what();
    }
  }
}

TEST(Memory, TheMachineReportsItsMemory) {
  const auto available = available_memory();
  ASSERT_TRUE(available.has_value());
  EXPECT_GT(*available, 1ULL << 24);
  EXPECT_GT(resident_memory(), 1ULL << 20); // this test binary
  EXPECT_EQ(format_bytes(1.5e9), "1.5 GB");
  EXPECT_EQ(format_bytes(2.25e6), "2.25 MB");
  EXPECT_EQ(format_bytes(512), "0.512 kB");
}

TEST(Memory, AnEstimatePastTheLimitIsRefusedWithItsFigures) {
  const LimitGuard guard;
  set_memory_limit(resident_memory() + (64ULL << 20));
  EXPECT_NO_THROW(require_memory("a small table", 1e6, "make it smaller"));
  try {
    require_memory("the big table", 2e8, "use a coarser grid");
    ADD_FAILURE() << "an estimate past --max-memory was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the big table needs about 200 MB"), std::string::npos) << what;
    EXPECT_NE(what.find("--max-memory"), std::string::npos) << what;
    EXPECT_NE(what.find("use a coarser grid"), std::string::npos) << what;
  }
}

TEST(Memory, AnEstimatePastTheMachineIsRefusedWithoutALimit) {
  const LimitGuard guard;
  set_memory_limit(0);
  EXPECT_NO_THROW(require_memory("a small table", 1e6, "make it smaller"));
  try {
    require_memory("a 10⁶ × 10⁶ dense matrix", 8e12, "use a sparse one");
    ADD_FAILURE() << "8 TB was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("needs about 8 TB"), std::string::npos) << what;
    EXPECT_NE(what.find("this machine has available"), std::string::npos) << what;
    EXPECT_NE(what.find("use a sparse one"), std::string::npos) << what;
  }
}

} // namespace
} // namespace framesim
