// The interactive controller: live settings through the simulation's step parameters, the grab spring.
#include "framesim/simulation/interactive_controller.hpp"

#include <cmath>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::simulation {

namespace {

void require_stiffness(double stiffness) {
  if (!(std::isfinite(stiffness) && stiffness >= 0.0))
    throw InputError(fmt::format("drag stiffness = {:g}: must be finite and >= 0 N/m", stiffness));
}

void apply(Simulation& sim, const LiveSettings& s) {
  sim.set_time_step(s.time_step);
  sim.set_mass_damping(s.mass_damping);
  sim.set_gravity_scale(s.gravity_scale);
  sim.set_stiffness_scale(s.stiffness_scale);
  sim.set_newton_iteration_cap(s.newton_iterations);
}

} // namespace

InteractiveController::InteractiveController(Simulation& simulation) : m_sim(&simulation) {}

LiveSettings InteractiveController::live_settings() const {
  LiveSettings s;
  s.time_step = m_sim->time_step();
  s.mass_damping = m_sim->mass_damping();
  s.gravity_scale = m_sim->gravity_scale();
  s.stiffness_scale = m_sim->stiffness_scale();
  s.newton_iterations = m_sim->newton_iteration_cap();
  return s;
}

void InteractiveController::set_live_settings(const LiveSettings& settings) {
  const LiveSettings before = live_settings();
  try {
    apply(*m_sim, settings);
  } catch (const InputError&) {
    apply(*m_sim, before); // valid values: restoring cannot throw
    throw;
  }
}

void InteractiveController::grab(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness) {
  require_stiffness(stiffness);
  const model::Model& model = m_sim->model();
  auto spring = std::make_shared<energy::DragSpringEnergy>(model.frame_type(), model.rest_positions(),
                                                           model.point_influences(point, "grabbed point"), stiffness,
                                                           m_sim->dual_quaternion_frames());
  spring->set_target(target);
  m_grab = spring;
  if (m_grab_term == NO_TERM)
    m_grab_term = m_sim->add_term(spring);
  else
    m_sim->replace_term(m_grab_term, spring);
  m_sim->set_term_weight(m_grab_term, 1.0);
  m_grabbing = true;
}

void InteractiveController::move_grab(const Eigen::Vector3d& target) {
  if (m_grabbing)
    m_grab->set_target(target);
}

void InteractiveController::set_grab_stiffness(double stiffness) {
  require_stiffness(stiffness);
  if (m_grab)
    m_grab->set_stiffness(stiffness);
}

void InteractiveController::release() {
  if (m_grab_term != NO_TERM)
    m_sim->set_term_weight(m_grab_term, 0.0);
  m_grabbing = false;
}

const energy::DragSpringEnergy& InteractiveController::grab_spring() const {
  FRAMESIM_CHECK(m_grab != nullptr, "grab_spring() before any grab()");
  return *m_grab;
}

} // namespace framesim::simulation
