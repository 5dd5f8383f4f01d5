// Simulation: what an interactive session changes between steps (live settings, the grab spring).
#include <cmath>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::simulation {

namespace {

void require(bool ok, const char* name, double value, const char* allowed) {
  if (!ok)
    throw InputError(fmt::format("{} = {:g}: must be {}", name, value, allowed));
}

void require_stiffness(double stiffness) {
  require(std::isfinite(stiffness) && stiffness >= 0.0, "drag stiffness", stiffness, "finite and >= 0 N/m");
}

} // namespace

void Simulation::set_live_settings(const LiveSettings& settings) {
  require(std::isfinite(settings.time_step) && settings.time_step > 0.0, "time step", settings.time_step,
          "finite and > 0 s");
  require(std::isfinite(settings.mass_damping) && settings.mass_damping >= 0.0, "mass damping", settings.mass_damping,
          "finite and >= 0 (1/s)");
  require(std::isfinite(settings.gravity_scale), "gravity scale", settings.gravity_scale, "finite");
  require(std::isfinite(settings.stiffness_scale) && settings.stiffness_scale > 0.0, "stiffness scale",
          settings.stiffness_scale, "finite and > 0");
  if (settings.newton_iterations < 0 || settings.newton_iterations > 100)
    throw InputError(fmt::format("Newton iterations per step = {}: must be 0 (as the scene says) to 100",
                                 settings.newton_iterations));
  if (settings.time_step != m_live.time_step) {
    // Times stay t₀ + k·h with t₀ the time reached so far.
    m_time_base = m_time;
    m_step_base = m_step;
  }
  m_live = settings;
  const double h = m_live.time_step;
  m_total->set_weight(m_elastic_term, m_live.stiffness_scale);
  if (m_inertia) {
    m_inertia->set_time_step(h);
    if (m_live.mass_damping > 0.0 && !m_mass_damping)
      add_mass_damping(); // M's pattern is inside the inertia's: the union does not grow
    if (m_mass_damping)
      m_total->set_weight(m_mass_damping_term, m_live.mass_damping / h);
    if (m_damping)
      m_total->set_weight(m_damping_term, m_live.stiffness_scale / h);
  }
  apply_load_weights(m_time); // the gravity factor from now on
}

void Simulation::reset() {
  m_q = m_rest;
  m_v.setZero();
  m_q_previous.resize(0);
  m_time = m_time_base = 0.0;
  m_step = m_step_base = 0;
  apply_time(0.0, m_q);
  m_reduced->set_full_values(m_q);
}

void Simulation::grab(const Eigen::Vector3d& point, const Eigen::Vector3d& target, double stiffness) {
  require_stiffness(stiffness);
  auto spring = std::make_shared<energy::DragSpringEnergy>(m_type, m_frame_positions,
                                                           point_influences(point, "grabbed point"), stiffness);
  spring->set_target(target);
  m_grab = spring;
  if (m_grab_term == NO_TERM)
    m_grab_term = m_total->add(spring);
  else
    m_total->replace(m_grab_term, spring);
  m_total->set_weight(m_grab_term, 1.0);
}

void Simulation::move_grab(const Eigen::Vector3d& target) {
  if (grabbing())
    m_grab->set_target(target);
}

void Simulation::set_grab_stiffness(double stiffness) {
  require_stiffness(stiffness);
  if (m_grab)
    m_grab->set_stiffness(stiffness);
}

void Simulation::release() {
  if (m_grab_term != NO_TERM)
    m_total->set_weight(m_grab_term, 0.0);
}

const energy::DragSpringEnergy& Simulation::grab_spring() const {
  FRAMESIM_CHECK(m_grab != nullptr, "grab_spring() before any grab()");
  return *m_grab;
}

} // namespace framesim::simulation
