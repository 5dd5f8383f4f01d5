#pragma once
/// The library's one replaceable logger and a progress reporter for long stages.
#include <cstddef>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace framesim {

/// The logger every framesim stage writes to (named "framesim", to stderr by default).
/// Replace it with set_logger() to redirect or silence the library.
spdlog::logger& logger();

/// Replaces the library logger (nullptr: the default stderr one); the old one lives on (threads may hold it).
void set_logger(std::shared_ptr<spdlog::logger> replacement);

/// Reports the progress of a long stage ("distances 40%") at info level, at most every `step` percent.
/// Thread-safe: several workers may call advance() concurrently.
class Progress {
public:
  /// @param stage  name shown in each message, e.g. "voronoi weights"
  /// @param total  number of work items (frames, iterations, voxels); 0 disables reporting
  Progress(std::string stage, std::size_t total, int step_percent = 10);
  /// Marks `count` more items done and logs when the next step is crossed.
  void advance(std::size_t count = 1);
  /// Logs the completion line (with the elapsed time) if not already done.
  void finish();
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

private:
  struct State;
  std::unique_ptr<State> m_state;
};

} // namespace framesim
