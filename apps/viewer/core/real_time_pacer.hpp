#pragma once
/// Keeping simulated time in step with wall time, and counting event rates (render fps, simulation steps/s).
#include <cstddef>
#include <deque>

namespace framesim::viewer {

/// Decides how many time steps of length h to take each frame so that simulated time follows wall time.
///
/// Time the simulation cannot catch up with (more than max_steps due in one frame) is dropped, not carried over:
/// a simulation slower than real time then runs steadily slower instead of spiralling into ever longer frames. The
/// dropped time is counted as lag and shows in speed().
class RealTimePacer {
public:
  /// `time_step`: h in seconds of simulated time; throws InputError unless finite and > 0.
  explicit RealTimePacer(double time_step);

  /// Changes h (seconds; throws InputError unless finite and > 0). Time already owed is kept, in seconds.
  void set_time_step(double h);
  double time_step() const { return m_time_step; }

  /// The wall clock advanced by `wall_seconds` since the last call: returns how many steps of h are due to bring
  /// simulated time up to wall time, at most `max_steps` (the caller is expected to take them). The fraction of a
  /// step left over is carried to the next call; whole steps beyond `max_steps` are dropped and counted as lag.
  /// Zero, negative or non-finite `wall_seconds` returns 0 and changes nothing; a negative `max_steps` counts as 0.
  int due(double wall_seconds, int max_steps = 4);

  /// Forgets the time owed, the lag and the speed window (e.g. after a pause).
  void reset();

  /// Simulated seconds per wall second over the last ~1 s of wall time: 1 while keeping up, below 1 in proportion to
  /// the time dropped (e.g. 0.25 when only one of four due steps is taken per frame); 1 with no data.
  double speed() const;

  /// Whether speed() ≥ 0.95; true with no data yet.
  bool keeping_up() const { return speed() >= 0.95; }

  /// Total simulated time dropped since construction or reset(), seconds.
  double lag() const { return m_lag; }

private:
  struct Sample {
    double wall;    ///< wall seconds of one due() call
    double dropped; ///< seconds of it dropped as lag
  };

  double m_time_step;
  double m_owed = 0.0; ///< wall time not yet matched by a step, seconds, in [0, h) between calls
  double m_lag = 0.0;
  std::deque<Sample> m_window;
  double m_window_wall = 0.0;
  double m_window_dropped = 0.0;
};

/// Events per second over a sliding window of about 1 s (render frames, simulation steps).
class RateCounter {
public:
  /// Records `count` events at time `now_seconds` (a monotonic clock). Non-finite times, times earlier than the last
  /// tick and counts ≤ 0 are ignored.
  void tick(double now_seconds, int count = 1);

  /// Events per second at `now_seconds`, measured over the ticks of the last second: the events after the oldest
  /// tick in the window divided by the time since that tick, so that a steady rate reads exactly (60 ticks spaced
  /// 1/60 s give 60) from the second tick on. 0 with fewer than two ticks at different times in the window.
  double rate(double now_seconds) const;

private:
  struct Tick {
    double time;
    int count;
  };
  std::deque<Tick> m_ticks;
};

} // namespace framesim::viewer
