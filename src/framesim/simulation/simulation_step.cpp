// Simulation: ramps, prescribed motions and one static or implicit Euler step.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/simulation/contact_step.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::simulation {

void Simulation::apply_load_weights(double time) {
  for (const RampedLoad& load : m_ramped)
    m_total->set_weight(load.term, load.ramp.factor(time) * (load.gravity ? m_gravity_scale : 1.0));
}

void Simulation::apply_time(double time, Eigen::VectorXd& q_full) {
  apply_load_weights(time);
  const int n = kinematics::dof_count(m_type);
  const int M = kinematics::monomial_count(m_type);
  for (const Prescribed& p : m_prescribed) {
    const scenefile::BoundaryConditionSpec& bc = m_scene->simulation.boundary_conditions[p.bc];
    if (p.penalty == nullptr) {
      // Each carrier's matrix D = [t | Q] with t = x(c) of the rigid motion and Q = [R | 0] (no Q for nodes):
      // every point of the region (for a frame, its seed voxels of weight 1) then moves exactly rigidly.
      const Eigen::Matrix3d R = bc.rotation(time);
      for (std::int32_t frame : p.frames) {
        const Eigen::Index offset = static_cast<Eigen::Index>(frame) * n;
        q_full.segment<3>(offset) = bc.position(m_frame_positions[static_cast<std::size_t>(frame)], time);
        for (int r = 0; r < 3; ++r)
          for (int m = 0; m < M; ++m)
            q_full[offset + 3 + r * M + m] = m < 3 ? R(r, m) : 0.0;
      }
    } else {
      const kinematics::LinearMap& map = p.penalty->map();
      std::vector<Eigen::Vector3d> targets(map.point_count());
      for (std::size_t i = 0; i < targets.size(); ++i)
        targets[i] = bc.position(map.rest_position(i), time);
      p.penalty->set_targets(std::move(targets));
    }
  }
}

solve::SolveReport Simulation::solve_step(double time, const solve::NewtonOptions& options, Eigen::VectorXd& q_reduced,
                                          int& substeps) {
  substeps = 1;
  if (!m_contact)
    return solve::newton(*m_reduced, q_reduced, options, &m_solver, &m_newton);
  ContactSolveHooks hooks;
  hooks.set_time = [this](double t) { m_contact->set_time(t); };
  hooks.min_obstacle_distance = [this](const Eigen::VectorXd& q) { return m_contact->min_distance(q); };
  hooks.dhat = m_contact->parameters().dhat;
  hooks.point_motion = [this](const Eigen::VectorXd& dq) { return max_motion(m_contact->points().map, dq); };
  const bool capped = m_iteration_cap > 0 || m_scene->simulation.analysis.accept_iteration_cap;
  return solve_with_contact(*m_reduced, hooks, m_time, time, m_q, capped, options, m_solver, m_newton, q_reduced,
                            substeps);
}

StepReport Simulation::begin_step(Eigen::VectorXd& q_start, solve::NewtonOptions& options) {
  // Friction is lagged at the last accepted state (IPC's lagged friction, one lag per step).
  if (m_contact)
    m_contact->lag_friction(m_q, m_time);
  const scenefile::AnalysisSpec& analysis = m_scene->simulation.analysis;
  const double h = m_time_step;
  const bool dynamic = analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC;
  StepReport report;
  report.step = m_step + 1;
  report.time = m_time_base + static_cast<double>(m_step + 1 - m_step_base) * h;
  Eigen::VectorXd& q_full = q_start;
  q_full = m_q;
  if (dynamic) {
    Eigen::VectorXd& x_tilde = m_work.x_tilde;
    x_tilde = m_q;
    x_tilde.noalias() += h * m_v;
    m_inertia->set_x_tilde(x_tilde);
    if (m_mass_damping)
      m_mass_damping->set_centre(m_q);
    if (m_damping) {
      m_damping->set_centre(m_q);
      // Stiffness-proportional damping follows the tangent of nonlinear laws (pattern unchanged).
      if (m_scene->simulation.elasticity.law != constitutive::LawKind::LINEAR)
        m_damping->set_matrix(analysis.damping_stiffness * m_elastic->hessian(m_q));
    }
    if (analysis.start == scenefile::AnalysisSpec::Start::INERTIAL && m_iteration_cap == 0)
      q_full = x_tilde;
  } else if (m_step >= 1 && m_q_previous.size() == m_q.size()) {
    // Load steps follow a path: start Newton from the linear extrapolation of the last two equilibria (exact for
    // a linear response to a ramp), which for the twisted bar halves the iterations per step.
    q_full = 2.0 * m_q - m_q_previous;
  }
  apply_time(report.time, q_full);
  m_reduced->set_full_values(q_full);
  Eigen::VectorXd& q_reduced = m_work.q_reduced;
  m_reduced->to_reduced(q_full, q_reduced);
  if (!dynamic && m_step >= 1 && !std::isfinite(m_reduced->value(q_reduced))) {
    // The extrapolated guess left the law's domain (an inverted sample of Mooney–Rivlin): start from q_n.
    q_full = m_q;
    apply_time(report.time, q_full);
    m_reduced->set_full_values(q_full);
  }
  options = m_scene->simulation.solver;
  options.projected_fallback =
      m_scene->simulation.elasticity.project_psd == scenefile::ElasticitySpec::Projection::AUTO;
  if (m_iteration_cap > 0)
    options.max_iterations = m_iteration_cap;
  return report;
}

void Simulation::end_step(const Eigen::VectorXd& q_new, StepReport& report) {
  const scenefile::AnalysisSpec& analysis = m_scene->simulation.analysis;
  const bool capped = (analysis.accept_iteration_cap || m_iteration_cap > 0) &&
                      report.solve.status == solve::SolveStatus::MAX_ITERATIONS;
  report.accepted = (report.solve.converged() || capped) && q_new.allFinite();
  if (report.accepted) {
    if (analysis.kind == scenefile::AnalysisSpec::Kind::DYNAMIC)
      m_v = (q_new - m_q) / m_time_step;
    m_q_previous = m_q;
    m_q = q_new;
    m_time = report.time;
    m_step = report.step;
  } else {
    // Back to the last accepted time: weights, targets and prescribed values as they were.
    Eigen::VectorXd& q_old = m_work.q_full;
    q_old = m_q;
    apply_time(m_time, q_old);
    m_reduced->set_full_values(q_old);
  }
  if (m_contact) {
    m_contact->set_time(m_time);
    report.contact_energy = m_contact->barrier_energy(m_q);
    report.min_contact_distance = m_contact->min_distance(m_q);
  }
  report.elastic_energy = m_stiffness_scale * m_elastic->value(m_q);
  report.kinetic_energy = kinetic_energy();
}

StepReport Simulation::step() {
  const auto start = std::chrono::steady_clock::now();
  // Member workspaces, so that a step allocates nothing once warm (tests/simulation/step_allocation_test.cpp).
  solve::NewtonOptions options;
  StepReport report = begin_step(m_work.q_full, options);
  Eigen::VectorXd& q_reduced = m_work.q_reduced;
  m_reduced->to_reduced(m_work.q_full, q_reduced);
  report.solve = solve_step(report.time, options, q_reduced, report.contact_substeps);
  Eigen::VectorXd& q_new = m_work.q_new;
  m_reduced->to_full(q_reduced, q_new);
  end_step(q_new, report);
  report.seconds = seconds_since(start);
  return report;
}

} // namespace framesim::simulation
