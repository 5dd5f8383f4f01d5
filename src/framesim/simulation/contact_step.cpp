// One implicit step with contact: an admissible start and kinematic obstacles followed in sub-steps.
#include "framesim/simulation/contact_step.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/contact/conservative_advancement.hpp"
#include "framesim/core/log.hpp"

namespace framesim::simulation {

double max_motion(const kinematics::LinearMap& map, const Eigen::VectorXd& dq) {
  double largest = 0.0;
  for (const Eigen::Vector3d& d : map.points(dq)) // x is linear in q: the points of dq are the displacements
    largest = std::max(largest, d.norm());
  return largest;
}

solve::SolveReport solve_with_contact(const energy::ReducedObjective& objective, const ContactSolveHooks& hooks,
                                      double from_time, double to_time, const Eigen::VectorXd& q_previous, bool capped,
                                      const solve::NewtonOptions& options, solve::LinearSolver& solver,
                                      solve::NewtonWorkspace& workspace, Eigen::VectorXd& q_reduced, int& substeps) {
  Eigen::VectorXd full, full_move, q_n, start, previous_solution;
  const auto obstacle_distance = [&](const Eigen::VectorXd& q) {
    objective.to_full(q, full);
    return hooks.min_obstacle_distance(full);
  };
  const auto admissible = [&](const Eigen::VectorXd& q) {
    return obstacle_distance(q) > 0.0 && std::isfinite(objective.value(q));
  };
  // Whether moving from reduced `from` to reduced `to` passes through no other body.
  const auto clear_move = [&](const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
    if (!hooks.move_bound)
      return true;
    objective.to_full(from, full);
    objective.to_full(to, full_move);
    full_move -= full;
    return hooks.move_bound(full, full_move) >= 1.0;
  };
  objective.to_reduced(q_previous, q_n);
  hooks.set_time(to_time);
  if (!admissible(q_reduced) || !clear_move(q_n, q_reduced)) {
    // An inertial or extrapolated start inside an obstacle or beyond another body: as far towards it from q_n as
    // the continuous collision bound allows (q_n itself when a kinematic obstacle moved into q_n).
    const Eigen::VectorXd towards = q_reduced - q_n;
    q_reduced = q_n;
    if (admissible(q_n))
      q_reduced.noalias() += objective.max_step(q_n, towards) * towards;
  }
  solve::NewtonOptions newton_options = options;
  if (hooks.point_motion && hooks.dhat > 0.0) {
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(objective.size());
    const Eigen::VectorXd offset = objective.to_full(zero);
    const auto previous = options.step_converged;
    newton_options.step_converged = [&hooks, &objective, offset, previous](const Eigen::VectorXd& dq) {
      // The full step: zero at the fixed DOFs.
      const Eigen::VectorXd full_dq = objective.to_full(dq) - offset;
      return (previous && previous(dq)) || hooks.point_motion(full_dq) <= CONVERGED_MOTION * hooks.dhat;
    };
  }
  constexpr int MAX_SUBSTEPS = 64;
  double reached = from_time;
  double previous_time = from_time;
  double length = to_time - from_time;
  solve::SolveReport report;
  for (substeps = 1; substeps <= MAX_SUBSTEPS; ++substeps) {
    hooks.set_time(reached);
    const double clearance = std::min(obstacle_distance(q_reduced), hooks.dhat);
    double next = std::min(to_time, reached + length);
    bool found = false;
    for (int halving = 0; halving < 40 && !found; ++halving) {
      hooks.set_time(next);
      // With the secant predictor first, then without it.
      for (int predicted = previous_solution.size() > 0 ? 1 : 0; predicted >= 0 && !found; --predicted) {
        start = q_reduced;
        if (predicted == 1) {
          start += ((next - reached) / (reached - previous_time)) * (q_reduced - previous_solution);
          if (!clear_move(q_reduced, start))
            continue;
        }
        found = obstacle_distance(start) > contact::CCD_SEPARATION * clearance && admissible(start);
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
    report = solve::newton(objective, q_reduced, newton_options, &solver, &workspace);
    if (next == to_time || !(report.converged() || (capped && report.status == solve::SolveStatus::MAX_ITERATIONS)))
      return report;
    previous_time = reached;
    length = 2.0 * (next - reached);
    reached = next;
  }
  logger().warn("step to t = {:g} s: the obstacles' motion needed more than {} sub-steps to keep the bodies outside",
                to_time, MAX_SUBSTEPS);
  report.status = solve::SolveStatus::LINE_SEARCH_FAILED;
  return report;
}

} // namespace framesim::simulation
