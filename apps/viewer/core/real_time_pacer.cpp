#include "core/real_time_pacer.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"

namespace framesim::viewer {
namespace {

constexpr double WINDOW_SECONDS = 1.0;
/// Bounds the memory of a window fed at absurd rates (the window then covers less than a second).
constexpr std::size_t MAX_WINDOW_ENTRIES = 1 << 14;

double checked_time_step(double h) {
  if (!std::isfinite(h) || !(h > 0.0))
    throw InputError(fmt::format("real-time pacing: the time step must be a positive number of seconds, got {}", h));
  return h;
}

} // namespace

RealTimePacer::RealTimePacer(double time_step) : m_time_step(checked_time_step(time_step)) {}

void RealTimePacer::set_time_step(double h) {
  m_time_step = checked_time_step(h);
}

int RealTimePacer::due(double wall_seconds, int max_steps) {
  if (!std::isfinite(wall_seconds) || !(wall_seconds > 0.0))
    return 0;
  max_steps = std::max(max_steps, 0);
  m_owed += wall_seconds;
  // The relative slack absorbs round-off, so that 60 frames of 1/60 s owe exactly 60 steps of 1/60 s.
  const double whole = std::floor(m_owed / m_time_step + 1e-9);
  const double taken = std::min(whole, static_cast<double>(max_steps));
  const double dropped = (whole - taken) * m_time_step;
  m_owed = std::max(m_owed - whole * m_time_step, 0.0);
  m_lag += dropped;

  m_window.push_back({wall_seconds, dropped});
  m_window_wall += wall_seconds;
  m_window_dropped += dropped;
  while (m_window.size() > 1 &&
         (m_window_wall - m_window.front().wall >= WINDOW_SECONDS || m_window.size() > MAX_WINDOW_ENTRIES)) {
    m_window_wall -= m_window.front().wall;
    m_window_dropped -= m_window.front().dropped;
    m_window.pop_front();
  }
  return static_cast<int>(taken);
}

void RealTimePacer::reset() {
  m_owed = 0.0;
  m_lag = 0.0;
  m_window.clear();
  m_window_wall = 0.0;
  m_window_dropped = 0.0;
}

double RealTimePacer::speed() const {
  if (!(m_window_wall > 0.0))
    return 1.0;
  // Simulated time = wall time − dropped time − change of the owed fraction; the owed fraction (< h) is left out so
  // that a simulation keeping up reads exactly 1 rather than flickering with the step phase.
  return std::clamp(1.0 - m_window_dropped / m_window_wall, 0.0, 1.0);
}

void RateCounter::tick(double now_seconds, int count) {
  if (!std::isfinite(now_seconds) || count <= 0 || (!m_ticks.empty() && now_seconds < m_ticks.back().time))
    return;
  m_ticks.push_back({now_seconds, count});
  while (m_ticks.size() > 1 &&
         (m_ticks.front().time <= now_seconds - WINDOW_SECONDS || m_ticks.size() > MAX_WINDOW_ENTRIES))
    m_ticks.pop_front();
}

double RateCounter::rate(double now_seconds) const {
  if (!std::isfinite(now_seconds))
    return 0.0;
  const double start = now_seconds - WINDOW_SECONDS;
  const Tick* oldest = nullptr;
  long events = 0;
  for (const Tick& t : m_ticks) {
    if (t.time <= start || t.time > now_seconds)
      continue;
    if (oldest == nullptr)
      oldest = &t;
    else
      events += t.count;
  }
  if (oldest == nullptr || !(now_seconds > oldest->time))
    return 0.0;
  return static_cast<double>(events) / (now_seconds - oldest->time);
}

} // namespace framesim::viewer
