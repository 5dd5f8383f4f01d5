#pragma once
/// Runs a Simulation for the viewer: on a worker thread paced to wall time (interactive), or step by step on the
/// caller's thread (headless screenshots, tests), so that a slow step never freezes the window.
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "core/real_time_pacer.hpp"
#include "framesim/simulation/interactive_controller.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::viewer {

/// What the window reads each frame: a copy of the state and the step statistics.
struct WorkerSnapshot {
  Eigen::VectorXd q;             ///< stacked frame DOFs
  int step = 0;                  ///< steps taken since the start (or the last reset)
  double time = 0.0;             ///< simulated time, s
  simulation::StepReport last;   ///< the last step's report
  bool has_report = false;       ///< a step has been taken
  double steps_per_second = 0.0; ///< over the last second of wall time
  double speed = 1.0;            ///< simulated seconds per wall second (1: real time)
  bool keeping_up = true;        ///< speed >= 0.95 while playing
  bool playing = false;
  std::string error;         ///< why the simulation stopped (a failed step, a bad setting); empty when fine
  std::uint64_t version = 0; ///< increases with every published change
};

class SimulationWorker {
public:
  /// `controller` (and its simulation) must outlive the worker and is only touched by it from now on.
  /// `threaded`: step on a worker thread paced to wall time; otherwise only advance() steps, on the caller's
  /// thread.
  SimulationWorker(simulation::InteractiveController& controller, bool threaded);
  ~SimulationWorker();
  SimulationWorker(const SimulationWorker&) = delete;
  SimulationWorker& operator=(const SimulationWorker&) = delete;

  void set_playing(bool playing);
  /// One step now (paused or not).
  void single_step();
  /// Back to the start state (Simulation::reset) and paused.
  void reset();
  /// Live settings from the next step (InteractiveController::set_live_settings; an InputError is reported in the
  /// snapshot's error, settings unchanged).
  void set_live_settings(const simulation::LiveSettings& settings);
  /// The grab (InteractiveController::grab): grab the material point at rest position `point`, pull it towards
  /// `target` (metres).
  void grab(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness);
  void move_grab(const Eigen::Vector3d& target);
  void set_grab_stiffness(double stiffness);
  void release();

  /// Headless: applies the pending commands and takes `steps` steps on this thread (precondition: !threaded).
  void advance(int steps);
  /// Returns once every command posted before has been applied (and, after set_playing(false), no further step
  /// starts); headless, applies them now.
  void flush();
  /// A copy of the latest state (thread-safe).
  [[nodiscard]] WorkerSnapshot snapshot() const;

private:
  using Command = std::function<void(simulation::InteractiveController&)>;
  void post(Command command);
  void run();
  /// Applies the queued commands (worker thread, or advance()); returns whether there were any.
  bool drain();
  /// One step with its statistics; returns false (and pauses) when it failed.
  bool step_once(double now);
  void publish();

  simulation::InteractiveController* m_controller;
  simulation::Simulation* m_sim;
  bool m_threaded;
  mutable std::mutex m_mutex;
  std::condition_variable m_wake;
  std::vector<Command> m_commands;
  bool m_stop = false;
  bool m_playing = false;
  int m_single_steps = 0;
  WorkerSnapshot m_snapshot;
  RealTimePacer m_pacer;
  RateCounter m_rate;
  std::string m_error; ///< worker side, copied into the snapshot
  simulation::StepReport m_last;
  bool m_has_report = false;
  std::thread m_thread;
};

} // namespace framesim::viewer
