#pragma once
/// One implicit step with contact: a start the contact admits, and kinematic obstacles followed in sub-steps.
#include <functional>

#include <Eigen/Core>

#include "framesim/energy/reduced_objective.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/solve/linear_solver.hpp"
#include "framesim/solve/newton.hpp"

namespace framesim::simulation {

/// What solve_with_contact() needs to know of the contacts of one or several bodies (full DOFs throughout).
struct ContactSolveHooks {
  /// Places every obstacle at `time` (seconds) for the energy's next evaluations.
  std::function<void(double time)> set_time;
  /// The smallest signed distance of any collision point to any obstacle at full DOFs q (metres; +inf: none).
  std::function<double(const Eigen::VectorXd& q)> min_obstacle_distance;
  /// The largest α in [0, 1] such that moving from q by α·dq passes through no other body (body–body continuous
  /// collision detection); empty: no bodies to pass through.
  std::function<double(const Eigen::VectorXd& q, const Eigen::VectorXd& dq)> move_bound;
  double dhat = 0.0; ///< the barrier's reach, metres
  /// The largest displacement of any collision point for a step dq of the full DOFs (metres): Newton has converged
  /// once its step moves no point by more than CONVERGED_MOTION × d̂. Empty: only the solver's own criteria.
  std::function<double(const Eigen::VectorXd& dq)> point_motion;
};

/// Newton's step criterion with contact: no collision point moves by more than this fraction of d̂.
inline constexpr double CONVERGED_MOTION = 1e-3;

/// The largest displacement (metres) of the points of `map` for a step `dq` of its DOFs (x is linear in q).
[[nodiscard]] double max_motion(const kinematics::LinearMap& map, const Eigen::VectorXd& dq);

/// Newton on `objective` (the reduced objective of one body or of several stacked, whose fixed values are this
/// step's) from `q_reduced` (updated in place) for the step from `from_time` to `to_time`, with the contact of
/// `hooks`:
///  1. a start the contact cannot admit (inside an obstacle, or reached from the accepted state `q_previous`
///     (full DOFs) through another body) is moved back towards q_previous as far as the continuous collision
///     bound allows;
///  2. kinematic obstacles are followed from `from_time` in sub-steps, each starting from the last sub-step's
///     solution carried on along the secant of the last two and as long as keeps that start outside the obstacles
///     with a margin (contact::CCD_SEPARATION of its clearance): halved until it does, doubled after a success.
/// `capped`: a solve reaching the iteration cap counts as done (real-time mode). `substeps` counts the solves;
/// more than 64 fails the step (LINE_SEARCH_FAILED, with a warning).
solve::SolveReport solve_with_contact(const energy::ReducedObjective& objective, const ContactSolveHooks& hooks,
                                      double from_time, double to_time, const Eigen::VectorXd& q_previous, bool capped,
                                      const solve::NewtonOptions& options, solve::LinearSolver& solver,
                                      solve::NewtonWorkspace& workspace, Eigen::VectorXd& q_reduced, int& substeps);

} // namespace framesim::simulation
