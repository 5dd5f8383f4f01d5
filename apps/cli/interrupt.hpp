#pragma once
// SIGINT and SIGTERM end a run between two steps, cleanly: the commands poll interrupted() and write what they have.
#include <csignal>

namespace framesim::cli {

/// While one lives, SIGINT and SIGTERM only record the signal (interrupt_signal()); a second one of either kills
/// the process as usual (the handlers reset themselves), for a run stuck inside one long step. The destructor
/// restores the previous handlers.
class InterruptGuard {
public:
  InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  ~InterruptGuard();

  /// The signal received since construction (SIGINT or SIGTERM), or 0.
  [[nodiscard]] static int interrupt_signal();
  [[nodiscard]] static bool interrupted() { return interrupt_signal() != 0; }

private:
  struct sigaction m_previous_int {};
  struct sigaction m_previous_term {};
};

/// The exit status of a run ended by `signal`: 128 + its number (130 for SIGINT, 143 for SIGTERM), as a shell
/// reports a process killed by it.
[[nodiscard]] inline int interrupted_exit_code(int signal) {
  return 128 + signal;
}

/// "SIGINT", "SIGTERM" or "signal N".
[[nodiscard]] const char* signal_name(int signal);

} // namespace framesim::cli
