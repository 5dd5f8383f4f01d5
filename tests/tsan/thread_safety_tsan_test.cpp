// ThreadSanitizer on the state that threads share outside TBB's loops: teem's global error state (biff), which
// io/nrrd.cpp holds behind one lock, and the logger with its progress bars, which a viewer or a study's worker
// threads call at once. Built as its own executable with -fsanitize=thread (tests/CMakeLists.txt): a data race
// is a TSan report, and the test fails on it (TSAN_OPTIONS=halt_on_error=1 exitcode=66).
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <spdlog/sinks/null_sink.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/io/nrrd.hpp"

namespace framesim {
namespace {

constexpr int THREADS = 8;

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("framesim_tsan_{}_{}", name, ::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(ThreadSafety, TeemReadsWritesAndErrorsFromManyThreads) {
  const auto dir = temp_dir("teem");
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < THREADS; ++t)
    threads.emplace_back([&, t] {
      geometry::VoxelGrid grid;
      grid.dims = {4 + t, 3, 2};
      grid.spacing = {0.1, 0.1, 0.1};
      std::vector<double> values(static_cast<std::size_t>(grid.voxel_count()));
      for (std::size_t i = 0; i < values.size(); ++i)
        values[i] = t * 1000.0 + static_cast<double>(i);
      const auto good = dir / fmt::format("image_{}.nrrd", t);
      const auto bad = dir / fmt::format("broken_{}.nrrd", t);
      {
        std::ofstream out(bad);
        out << "NRRD0004\ntype: float\ndimension: " << 3 + t << "\nsizes: 1 2\n\n";
      }
      for (int round = 0; round < 20; ++round) {
        io::write_scalar_nrrd(grid, values, good);
        const io::ScalarImage image = io::read_scalar_nrrd(good);
        if (image.values != values)
          ++failures;
        try {
          (void)io::read_scalar_nrrd(bad);
          ++failures;
        } catch (const InputError& e) {
          // The message is this thread's own file's: teem's error state is not shared between the threads' calls.
          if (std::string(e.what()).find(bad.filename().string()) == std::string::npos)
            ++failures;
        }
      }
    });
  for (std::thread& t : threads)
    t.join();
  EXPECT_EQ(failures.load(), 0);
  std::filesystem::remove_all(dir);
}

TEST(ThreadSafety, TheLoggerAndProgressFromManyThreadsWhileTheLoggerIsReplaced) {
  std::atomic<bool> stop{false};
  std::thread replacer([&] {
    while (!stop) {
      // Each replacement with a sink of its own, as the viewer's progress logger has.
      set_logger(std::make_shared<spdlog::logger>("tsan", std::make_shared<spdlog::sinks::null_sink_mt>()));
      logger().set_level(spdlog::level::info);
      std::this_thread::yield();
    }
  });
  Progress shared("shared stage", THREADS * 500);
  std::vector<std::thread> threads;
  for (int t = 0; t < THREADS; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 500; ++i) {
        if (i % 50 == 0)
          logger().info("thread {} at {}", t, i);
        shared.advance();
      }
    });
  for (std::thread& t : threads)
    t.join();
  shared.finish();
  stop = true;
  replacer.join();
  set_logger(nullptr);
  SUCCEED();
}

} // namespace
} // namespace framesim
