// Simulation: the step parameters (time step, damping, load and stiffness scales, iteration cap), added terms and
// the reset to the start state, and the run state a checkpoint stores and restores.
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

} // namespace

void Simulation::set_time_step(double h) {
  require(std::isfinite(h) && h > 0.0, "time step", h, "finite and > 0 s");
  if (h != m_time_step) {
    // Times stay t₀ + k·h with t₀ the time reached so far.
    m_time_base = m_time;
    m_step_base = m_step;
  }
  m_time_step = h;
  if (m_inertia) {
    m_inertia->set_time_step(h);
    if (m_mass_damping)
      m_total->set_weight(m_mass_damping_term, m_mass_damping_alpha / h);
    if (m_damping)
      m_total->set_weight(m_damping_term, m_stiffness_scale / h);
  }
}

void Simulation::set_mass_damping(double alpha) {
  require(std::isfinite(alpha) && alpha >= 0.0, "mass damping", alpha, "finite and >= 0 (1/s)");
  m_mass_damping_alpha = alpha;
  if (!m_inertia)
    return;
  if (alpha > 0.0 && !m_mass_damping)
    add_mass_damping(); // M's pattern is inside the inertia's: the union does not grow
  if (m_mass_damping)
    m_total->set_weight(m_mass_damping_term, alpha / m_time_step);
}

void Simulation::set_gravity_scale(double scale) {
  require(std::isfinite(scale), "gravity scale", scale, "finite");
  m_gravity_scale = scale;
  apply_load_weights(m_time); // the gravity factor from now on
}

void Simulation::set_stiffness_scale(double scale) {
  require(std::isfinite(scale) && scale > 0.0, "stiffness scale", scale, "finite and > 0");
  m_stiffness_scale = scale;
  m_total->set_weight(m_elastic_term, scale);
  if (m_damping)
    m_total->set_weight(m_damping_term, scale / m_time_step);
}

void Simulation::set_newton_iteration_cap(int iterations) {
  if (iterations < 0 || iterations > 100)
    throw InputError(fmt::format("Newton iterations per step = {}: must be 0 (as the scene says) to 100", iterations));
  m_iteration_cap = iterations;
}

std::size_t Simulation::add_term(std::shared_ptr<const energy::EnergyTerm> term, double weight) {
  FRAMESIM_CHECK(term != nullptr && term->dof_count() == dof_count(), "add_term: a term of {} DOFs for {}",
                 term ? term->dof_count() : 0, dof_count());
  return m_total->add(std::move(term), weight);
}

void Simulation::replace_term(std::size_t index, std::shared_ptr<const energy::EnergyTerm> term) {
  FRAMESIM_CHECK(term != nullptr && term->dof_count() == dof_count(), "replace_term: a term of {} DOFs for {}",
                 term ? term->dof_count() : 0, dof_count());
  m_total->replace(index, std::move(term));
}

void Simulation::set_term_weight(std::size_t index, double weight) {
  FRAMESIM_CHECK(std::isfinite(weight), "set_term_weight({}, {})", index, weight);
  m_total->set_weight(index, weight);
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

Simulation::RunState Simulation::run_state() const {
  return {m_q, m_q_previous, m_v, m_time, m_time_base, m_step, m_step_base};
}

void Simulation::restore_run_state(const RunState& state, const std::string& where) {
  const auto n = m_q.size();
  if (state.q.size() != n || state.v.size() != n || (state.q_previous.size() != 0 && state.q_previous.size() != n))
    throw InputError(fmt::format("{}: the stored state has {} DOFs where this model has {}", where, state.q.size(), n));
  if (!state.q.allFinite() || !state.v.allFinite() || !state.q_previous.allFinite() || !std::isfinite(state.time) ||
      !std::isfinite(state.time_base) || state.step < 0 || state.step_base < 0 || state.step_base > state.step)
    throw InputError(fmt::format("{}: the stored state is not a state of a run (non-finite values or step {} before "
                                 "its base {})",
                                 where, state.step, state.step_base));
  m_q = state.q;
  m_q_previous = state.q_previous;
  m_v = state.v;
  m_time = state.time;
  m_time_base = state.time_base;
  m_step = state.step;
  m_step_base = state.step_base;
  reset_solver_state();
}

void Simulation::reset_solver_state() {
  m_solver.discard_factorization();
  m_newton.projected_ahead = 0;
}

} // namespace framesim::simulation
