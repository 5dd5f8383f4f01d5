#include "core/simulation_worker.hpp"

#include <chrono>
#include <future>

#include "framesim/core/error.hpp"

namespace framesim::viewer {

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Steps a frame of the worker may take to catch up with wall time before the lag is dropped.
constexpr int MAX_CATCH_UP = 4;

} // namespace

SimulationWorker::SimulationWorker(simulation::InteractiveController& controller, bool threaded)
    : m_controller(&controller), m_sim(&controller.simulation()), m_threaded(threaded),
      m_pacer(controller.simulation().time_step()) {
  publish();
  if (m_threaded)
    m_thread = std::thread([this] { run(); });
}

SimulationWorker::~SimulationWorker() {
  {
    const std::lock_guard lock(m_mutex);
    m_stop = true;
  }
  m_wake.notify_all();
  if (m_thread.joinable())
    m_thread.join();
}

void SimulationWorker::post(Command command) {
  {
    const std::lock_guard lock(m_mutex);
    m_commands.push_back(std::move(command));
  }
  m_wake.notify_all();
}

void SimulationWorker::set_playing(bool playing) {
  {
    const std::lock_guard lock(m_mutex);
    m_playing = playing;
    m_snapshot.playing = playing;
    if (playing)
      m_snapshot.error.clear();
  }
  post([this, playing](simulation::InteractiveController&) {
    if (playing)
      m_error.clear();
    m_pacer.reset();
  });
}

void SimulationWorker::single_step() {
  {
    const std::lock_guard lock(m_mutex);
    ++m_single_steps;
  }
  m_wake.notify_all();
}

void SimulationWorker::reset() {
  set_playing(false);
  post([this](simulation::InteractiveController& controller) {
    controller.simulation().reset();
    m_error.clear();
    m_has_report = false;
  });
}

void SimulationWorker::set_live_settings(const simulation::LiveSettings& settings) {
  post([this, settings](simulation::InteractiveController& controller) {
    try {
      controller.set_live_settings(settings);
      m_pacer.set_time_step(settings.time_step);
    } catch (const InputError& e) {
      m_error = e.what();
    }
  });
}

void SimulationWorker::grab(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness) {
  post([this, point, target, stiffness](simulation::InteractiveController& controller) {
    try {
      controller.grab(point, target, stiffness);
    } catch (const InputError& e) {
      m_error = e.what();
    }
  });
}

void SimulationWorker::move_grab(const Eigen::Vector3d& target) {
  post([target](simulation::InteractiveController& controller) { controller.move_grab(target); });
}

void SimulationWorker::set_grab_stiffness(double stiffness) {
  post([this, stiffness](simulation::InteractiveController& controller) {
    try {
      controller.set_grab_stiffness(stiffness);
    } catch (const InputError& e) {
      m_error = e.what();
    }
  });
}

void SimulationWorker::release() {
  post([](simulation::InteractiveController& controller) { controller.release(); });
}

bool SimulationWorker::drain() {
  std::vector<Command> commands;
  {
    const std::lock_guard lock(m_mutex);
    commands.swap(m_commands);
  }
  for (Command& command : commands)
    command(*m_controller);
  return !commands.empty();
}

bool SimulationWorker::step_once(double now) {
  const simulation::StepReport report = m_sim->step();
  m_last = report;
  m_has_report = true;
  m_rate.tick(now);
  if (!report.ok()) {
    m_error = "step " + std::to_string(report.step) + " failed: " + report.solve.summary() + " (state kept; paused)";
    const std::lock_guard lock(m_mutex);
    m_playing = false;
    return false;
  }
  return true;
}

void SimulationWorker::publish() {
  const double now = now_seconds();
  const std::lock_guard lock(m_mutex);
  m_snapshot.q = m_sim->q();
  m_snapshot.step = m_sim->step_index();
  m_snapshot.time = m_sim->time();
  m_snapshot.last = m_last;
  m_snapshot.has_report = m_has_report;
  m_snapshot.steps_per_second = m_rate.rate(now);
  m_snapshot.speed = m_playing ? m_pacer.speed() : 1.0;
  m_snapshot.keeping_up = !m_playing || m_pacer.keeping_up();
  m_snapshot.playing = m_playing;
  m_snapshot.error = m_error;
  ++m_snapshot.version;
}

void SimulationWorker::advance(int steps) {
  FRAMESIM_CHECK(!m_threaded, "advance() on a threaded worker");
  drain();
  for (int s = 0; s < steps; ++s)
    if (!step_once(now_seconds()))
      break;
  publish();
}

void SimulationWorker::run() {
  double last = now_seconds();
  for (;;) {
    {
      std::unique_lock lock(m_mutex);
      // Asleep while paused with nothing to do; while playing, wake at least once per step of wall time.
      const auto idle = [&] { return m_stop || !m_commands.empty() || m_single_steps > 0 || m_playing; };
      m_wake.wait(lock, idle);
      if (m_stop)
        return;
    }
    bool changed = drain(); // before reading the play state: a pause posted before is seen now
    bool playing = false;
    int singles = 0;
    {
      const std::lock_guard lock(m_mutex);
      playing = m_playing;
      singles = m_single_steps;
      m_single_steps = 0;
    }
    const auto still_playing = [&] {
      const std::lock_guard lock(m_mutex);
      return m_playing && !m_stop;
    };
    const double now = now_seconds();
    for (int s = 0; s < singles; ++s) {
      changed = true;
      if (!step_once(now))
        break;
    }
    if (playing) {
      const int due = m_pacer.due(now - last, MAX_CATCH_UP);
      for (int s = 0; s < due && still_playing(); ++s) {
        changed = true;
        if (!step_once(now_seconds()))
          break;
      }
      if (due == 0) {
        // Ahead of wall time: sleep until the next step is due (bounded so that commands stay responsive).
        std::unique_lock lock(m_mutex);
        m_wake.wait_for(lock, std::chrono::milliseconds(2), [&] { return m_stop || !m_commands.empty(); });
      }
    }
    last = now;
    if (changed || playing)
      publish();
  }
}

void SimulationWorker::flush() {
  if (!m_threaded) {
    drain();
    publish();
    return;
  }
  std::promise<void> done;
  std::future<void> applied = done.get_future();
  post([&done](simulation::InteractiveController&) { done.set_value(); });
  applied.wait();
}

WorkerSnapshot SimulationWorker::snapshot() const {
  const std::lock_guard lock(m_mutex);
  return m_snapshot;
}

} // namespace framesim::viewer
