// Simulation: ramps, prescribed motions and one static or implicit Euler step.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "framesim/contact/conservative_advancement.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/scene/simulation.hpp"

namespace framesim::scene {

void Simulation::apply_load_weights(double time) {
  for (const RampedLoad& load : m_ramped)
    m_total->set_weight(load.term, load.ramp.factor(time) * (load.gravity ? m_live.gravity_scale : 1.0));
}

void Simulation::apply_time(double time, Eigen::VectorXd& q_full) {
  apply_load_weights(time);
  const int n = kinematics::dof_count(m_type);
  const int M = kinematics::monomial_count(m_type);
  for (const Prescribed& p : m_prescribed) {
    const BoundaryConditionSpec& bc = m_scene->simulation.boundary_conditions[p.bc];
    if (!p.nodes.empty()) {
      for (std::int32_t node : p.nodes)
        q_full.segment<3>(static_cast<Eigen::Index>(node) * n) =
            bc.position(m_frame_positions[static_cast<std::size_t>(node)], time);
    } else if (p.frame >= 0) {
      // The frame's matrix D = [t | Q] with t = x(c) of the rigid motion and Q = [R | 0]: every seed voxel of the
      // region (weight 1) then moves exactly rigidly.
      const Eigen::Index offset = static_cast<Eigen::Index>(p.frame) * n;
      const Eigen::Vector3d& c = m_frame_positions[static_cast<std::size_t>(p.frame)];
      q_full.segment<3>(offset) = bc.position(c, time);
      const Eigen::Matrix3d R = bc.rotation(time);
      for (int r = 0; r < 3; ++r)
        for (int m = 0; m < M; ++m)
          q_full[offset + 3 + r * M + m] = m < 3 ? R(r, m) : 0.0;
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
  // Friction is lagged at the last accepted state (IPC's lagged friction, one lag per step).
  m_contact->lag_friction(m_q, m_time);
  Eigen::VectorXd& q_full = m_work.q_full;
  const auto admissible = [&](const Eigen::VectorXd& q) {
    m_reduced->to_full(q, q_full);
    return m_contact->min_distance(q_full) > 0.0 && std::isfinite(m_reduced->value(q));
  };
  // The start q_n (with this step's prescribed values): outside the obstacles where they were at the last
  // accepted time m_time, and still outside at `time` unless a kinematic obstacle moved into it.
  Eigen::VectorXd& q_n = m_work.q_new;
  m_reduced->to_reduced(m_q, q_n);
  m_contact->set_time(time);
  if (!admissible(q_reduced)) {
    // An inertial or extrapolated start inside an obstacle: as far towards it from q_n as contact admits.
    const Eigen::VectorXd towards = q_reduced - q_n;
    q_reduced = q_n;
    if (admissible(q_n)) {
      const double alpha = m_reduced->max_step(q_n, towards);
      q_reduced.noalias() += alpha * towards;
    }
  }
  // Sub-steps of the obstacles' motion from m_time. Each starts from the last sub-step's solution carried on along
  // the secant of the last two (the body moves with a pressing obstacle), and is as long as keeps that start outside
  // with a margin (CCD_SEPARATION of the clearance the solution had): halved until it does, doubled after a success.
  constexpr int MAX_SUBSTEPS = 64;
  double reached = m_time;
  double previous_time = m_time;
  double length = time - m_time;
  Eigen::VectorXd previous_solution, start;
  solve::SolveReport report;
  const bool capped = m_live.newton_iterations > 0 || m_scene->simulation.analysis.accept_iteration_cap;
  for (substeps = 1; substeps <= MAX_SUBSTEPS; ++substeps) {
    m_contact->set_time(reached);
    m_reduced->to_full(q_reduced, q_full);
    const double clearance = std::min(m_contact->min_distance(q_full), m_contact->parameters().dhat);
    double next = std::min(time, reached + length);
    bool found = false;
    for (int halving = 0; halving < 40 && !found; ++halving) {
      m_contact->set_time(next);
      // With the secant predictor first, then without it.
      for (int predicted = previous_solution.size() > 0 ? 1 : 0; predicted >= 0 && !found; --predicted) {
        start = q_reduced;
        if (predicted == 1)
          start += ((next - reached) / (reached - previous_time)) * (q_reduced - previous_solution);
        m_reduced->to_full(start, q_full);
        found = m_contact->min_distance(q_full) > contact::CCD_SEPARATION * clearance && admissible(start);
      }
      if (!found)
        next = reached + 0.5 * (next - reached);
    }
    if (!found) {
      report.status = solve::SolveStatus::NOT_FINITE;
      return report;
    }
    previous_solution = q_reduced;
    q_reduced = start;
    report = solve::newton(*m_reduced, q_reduced, options, &m_solver, &m_newton);
    if (next == time || !(report.converged() || (capped && report.status == solve::SolveStatus::MAX_ITERATIONS)))
      return report;
    previous_time = reached;
    length = 2.0 * (next - reached);
    reached = next;
  }
  logger().warn("step to t = {:g} s: the obstacles' motion needed more than {} sub-steps to keep the body outside",
                time, MAX_SUBSTEPS);
  report.status = solve::SolveStatus::LINE_SEARCH_FAILED;
  return report;
}

StepReport Simulation::step() {
  const auto start = std::chrono::steady_clock::now();
  const AnalysisSpec& analysis = m_scene->simulation.analysis;
  const double h = m_live.time_step;
  const bool dynamic = analysis.kind == AnalysisSpec::Kind::DYNAMIC;
  StepReport report;
  report.step = m_step + 1;
  report.time = m_time_base + static_cast<double>(m_step + 1 - m_step_base) * h;

  // Member workspaces, so that a step allocates nothing once warm (tests/scene/step_allocation_test.cpp).
  Eigen::VectorXd& q_full = m_work.q_full;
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
    if (analysis.start == AnalysisSpec::Start::INERTIAL && m_live.newton_iterations == 0)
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
    m_reduced->to_reduced(q_full, q_reduced);
  }
  solve::NewtonOptions options = m_scene->simulation.solver;
  options.projected_fallback = m_scene->simulation.elasticity.project_psd == ElasticitySpec::Projection::AUTO;
  if (m_live.newton_iterations > 0)
    options.max_iterations = m_live.newton_iterations;
  report.solve = solve_step(report.time, options, q_reduced, report.contact_substeps);
  Eigen::VectorXd& q_new = m_work.q_new;
  m_reduced->to_full(q_reduced, q_new);
  const bool capped = (analysis.accept_iteration_cap || m_live.newton_iterations > 0) &&
                      report.solve.status == solve::SolveStatus::MAX_ITERATIONS;
  report.accepted = (report.solve.converged() || capped) && q_new.allFinite();
  if (report.accepted) {
    if (dynamic)
      m_v = (q_new - m_q) / h;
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
  report.elastic_energy = m_live.stiffness_scale * m_elastic->value(m_q);
  report.kinetic_energy = kinetic_energy();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

} // namespace framesim::scene
