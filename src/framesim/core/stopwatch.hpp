#pragma once
/// Wall-clock durations for the stage timings and the logs.
#include <chrono>

namespace framesim {

/// Seconds elapsed since `start` on the steady clock.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace framesim
