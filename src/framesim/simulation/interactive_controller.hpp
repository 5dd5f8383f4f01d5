#pragma once
/// What an interactive session does to a running Simulation between steps: the live settings (the viewer's
/// sliders) and the grab, one drag spring that follows the mouse.
#include <cstddef>
#include <memory>

#include <Eigen/Core>

#include "framesim/energy/drag_spring_energy.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::simulation {

/// What an interactive session changes between steps; each takes effect at the next step().
struct LiveSettings {
  double time_step = 1.0;       ///< h, seconds, > 0 (the scene's /analysis/time_step to start with)
  double mass_damping = 0.0;    ///< Rayleigh α, 1/s, >= 0 (dynamic analyses)
  double gravity_scale = 1.0;   ///< factor on every gravity load (finite; 0 switches gravity off)
  double stiffness_scale = 1.0; ///< factor on the elastic energy and its stiffness damping, > 0
  /// 0: each step solved as the scene says (/solver, /analysis/start and accept_iteration_cap); N in [1, 100]: the
  /// real-time mode, at most N Newton iterations per step from q_n, accepted when the cap is reached (one
  /// iteration: the linearly implicit Euler step).
  int newton_iterations = 0;
};

/// Drives a Simulation interactively through its step parameters and an added drag-spring term. The simulation
/// must outlive the controller; one controller per simulation (the grab spring is a term of its energy).
class InteractiveController {
public:
  explicit InteractiveController(Simulation& simulation);

  [[nodiscard]] Simulation& simulation() { return *m_sim; }
  [[nodiscard]] const Simulation& simulation() const { return *m_sim; }

  /// The simulation's current step parameters.
  [[nodiscard]] LiveSettings live_settings() const;
  /// Applies `settings` from the next step on. Throws InputError naming the first value out of range; the
  /// settings are then all as they were.
  void set_live_settings(const LiveSettings& settings);

  /// The grab: one drag spring, re-used by every grab, pulls material point `point` (rest position, metres)
  /// towards `target` with `stiffness` (N/m, >= 0). The first grab adds the spring, later ones replace its point
  /// (the Hessian pattern changes: one symbolic analysis per grab). Throws InputError when `point` lies outside
  /// the object or the stiffness is negative or not finite (the grab is then as it was).
  void grab(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness);
  /// Moves the grabbed point's target (metres); does nothing unless grabbing().
  void move_grab(const Eigen::Vector3d& target);
  /// Sets the grab spring's stiffness (N/m, >= 0; InputError otherwise), grabbing or not.
  void set_grab_stiffness(double stiffness);
  /// Lets go: the spring stays in the energy's pattern with weight 0.
  void release();
  [[nodiscard]] bool grabbing() const { return m_grabbing; }
  /// The grab spring (precondition: grab() was called once).
  [[nodiscard]] const energy::DragSpringEnergy& grab_spring() const;

private:
  static constexpr std::size_t NO_TERM = static_cast<std::size_t>(-1);
  Simulation* m_sim;
  std::shared_ptr<energy::DragSpringEnergy> m_grab;
  std::size_t m_grab_term = NO_TERM;
  bool m_grabbing = false;
};

} // namespace framesim::simulation
