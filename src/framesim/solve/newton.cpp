#include "framesim/solve/newton.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "framesim/core/log.hpp"

namespace framesim::solve {

std::string_view to_string(SolveStatus status) {
  switch (status) {
  case SolveStatus::CONVERGED_GRADIENT:
    return "converged (gradient)";
  case SolveStatus::CONVERGED_STEP:
    return "converged (step)";
  case SolveStatus::CONVERGED_ROUNDOFF:
    return "converged (round-off)";
  case SolveStatus::MAX_ITERATIONS:
    return "iteration cap reached";
  case SolveStatus::LINE_SEARCH_FAILED:
    return "line search failed";
  case SolveStatus::NOT_FINITE:
    return "NaN or inf";
  case SolveStatus::LINEAR_SOLVE_FAILED:
    return "linear solve failed";
  }
  return "?";
}

std::string SolveReport::summary() const {
  return fmt::format("{} after {} iterations, energy {:.6g} -> {:.6g}, |gradient| {:.3g} -> {:.3g}, last |step| {:.3g}",
                     to_string(status), iterations, initial_energy, energy, initial_gradient_norm, gradient_norm,
                     step_norm);
}

namespace {

/// Relative size of energy changes that are round-off (a few ulps of the sums of many terms).
constexpr double ROUNDOFF = 1e-13;
/// Largest Newton step (relative to max(1, |q|)) the round-off convergence rule accepts as converged.
constexpr double ROUNDOFF_STEP = 1e-6;
/// A line-search fraction this small means the step made no progress; that many such iterations end the solve.
constexpr double STALLED_ALPHA = 1e-6;
constexpr int STALLED_ITERATIONS = 3;
/// Iterations that take the projected Hessian at once after the configured one failed (NewtonWorkspace).
constexpr int PROJECTED_STREAK = 4;

/// The objective's Hessian at q as a linear operator (products only).
class HessianOperator final : public LinearSolver::Operator {
public:
  HessianOperator(const Objective& objective, const Eigen::VectorXd& q, Tangent tangent)
      : m_objective(objective), m_q(q), m_tangent(tangent) {}
  void apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const override {
    m_objective.hessian_times(m_q, m_tangent, v, out);
  }

private:
  const Objective& m_objective;
  const Eigen::VectorXd& m_q;
  Tangent m_tangent;
};

/// Where each diagonal entry of H sits among its values (−1 when the pattern lacks it).
void find_diagonal(const Eigen::SparseMatrix<double>& H, std::vector<std::int32_t>& diagonal) {
  diagonal.assign(static_cast<std::size_t>(H.cols()), -1);
  for (Eigen::Index c = 0; c < H.cols(); ++c) {
    const int* first = H.innerIndexPtr() + H.outerIndexPtr()[c];
    const int* last = H.innerIndexPtr() + H.outerIndexPtr()[c + 1];
    const int* it = std::lower_bound(first, last, static_cast<int>(c));
    if (it != last && *it == c)
      diagonal[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(it - H.innerIndexPtr());
  }
}

/// H + shift·I in place (values saved in `unshifted` on the first shift), or false when the pattern lacks a
/// diagonal entry.
bool shift_in_place(NewtonWorkspace& ws, double shift) {
  if (std::find(ws.diagonal.begin(), ws.diagonal.end(), -1) != ws.diagonal.end())
    return false;
  double* values = ws.H.valuePtr();
  for (std::size_t c = 0; c < ws.diagonal.size(); ++c)
    values[ws.diagonal[c]] = ws.unshifted[static_cast<std::size_t>(ws.diagonal[c])] + shift;
  return true;
}

} // namespace

SolveReport newton(const Objective& objective, Eigen::VectorXd& q, const NewtonOptions& options, LinearSolver* solver,
                   NewtonWorkspace* workspace) {
  // Local ones only when the caller keeps none (constructing either allocates).
  std::optional<LinearSolver> local;
  if (solver == nullptr)
    local.emplace(options.linear_solver);
  LinearSolver& linear = solver ? *solver : *local;
  linear.set_lagged_factorization(options.lagged_factorization);
  std::optional<NewtonWorkspace> local_workspace;
  if (workspace == nullptr)
    local_workspace.emplace();
  NewtonWorkspace& ws = workspace ? *workspace : *local_workspace;
  SolveReport report;
  double energy = objective.value(q);
  Eigen::VectorXd& g = ws.g;
  Eigen::VectorXd& dq = ws.dq;
  objective.gradient_into(q, g);
  ws.trial_g.resize(g.size()); // sized with the others, not on the first round-off line search (an allocation)
  report.initial_energy = report.energy = energy;
  report.initial_gradient_norm = report.gradient_norm = g.norm();
  if (!std::isfinite(energy) || !g.allFinite()) {
    report.status = SolveStatus::NOT_FINITE;
    return report;
  }
  const double gradient_goal = options.gradient_tolerance * std::max(1.0, report.initial_gradient_norm);
  // Once the gradient is this far down, a line search that cannot lower the energy beyond round-off means the
  // gradient left is round-off of the force sums (stiff inclusions put it far above the tolerance: the finger
  // example floors at |g| = 7e-8 with forces of 5e5 N/m per sample), not an unfinished solve.
  // Relative to the start only (no max(1, ·)), so that the rule does not depend on the units of the gradient.
  const double noise_goal = std::sqrt(options.gradient_tolerance) * report.initial_gradient_norm;
  if (report.gradient_norm <= gradient_goal) {
    report.status = SolveStatus::CONVERGED_GRADIENT;
    return report;
  }

  double last_shift = 0.0;
  int stalled = 0; // consecutive iterations stalled at round-off
  for (int it = 0; it < options.max_iterations; ++it) {
    report.iterations = it + 1;
    // Newton direction from the configured Hessian; if it does not factorise or gives no descent direction, the
    // projected one (options.projected_fallback), then shifts of its diagonal, starting near the last shift that
    // worked (indefinite regions tend to persist over a few iterations).
    ws.rhs = -g;
    const auto direction = [&](double shift) {
      if (shift > 0.0) {
        if (!shift_in_place(ws, shift)) {
          Eigen::SparseMatrix<double> I(ws.H.rows(), ws.H.cols());
          I.setIdentity();
          Eigen::SparseMatrix<double> shifted = ws.H + shift * I;
          return linear.factorize(shifted) && linear.solve(ws.rhs, dq) && g.dot(dq) < 0.0;
        }
      }
      return linear.factorize(ws.H) && linear.solve(ws.rhs, dq) && g.dot(dq) < 0.0;
    };
    const auto take_hessian = [&](Tangent tangent) { objective.hessian_into(q, tangent, ws.H); };
    // Right after the configured Hessian failed, the next PROJECTED_STREAK iterations (of this solve and the next
    // ones with the same workspace) take the projected one at once: where the exact Hessian stays indefinite, that
    // saves assembling and trying it every time; then it is tried again.
    const bool projected_first = options.projected_fallback && ws.projected_ahead > 0;
    if (projected_first)
      --ws.projected_ahead;
    double shift = 0.0;
    bool ok = false;
    const Tangent first_tangent = projected_first ? Tangent::PROJECTED : Tangent::CONFIGURED;
    // Matrix-free: CG on products of the Hessian, preconditioned by the last factorisation. When it fails
    // (indefinite, or too slow: the factorisation is stale), the Hessian is assembled and factorised below.
    const bool products = options.lagged_factorization && options.hessian_products && objective.hessian_products() &&
                          linear.can_precondition(objective.size());
    if (products) {
      const HessianOperator hessian(objective, q, first_tangent);
      ok = linear.solve_preconditioned(hessian, ws.rhs, dq) && g.dot(dq) < 0.0;
    }
    if (!ok) {
      take_hessian(first_tangent);
      ok = direction(0.0);
    }
    if (ok && projected_first)
      ++report.projected_iterations;
    if (!ok && options.projected_fallback && !projected_first) {
      take_hessian(Tangent::PROJECTED);
      ok = direction(0.0);
      if (ok) {
        ++report.projected_iterations;
        ws.projected_ahead = PROJECTED_STREAK;
      }
    }
    if (!ok) {
      find_diagonal(ws.H, ws.diagonal);
      ws.unshifted.assign(ws.H.valuePtr(), ws.H.valuePtr() + ws.H.nonZeros());
      const double scale = std::max(1e-300, ws.H.diagonal().cwiseAbs().maxCoeff());
      for (int attempt = 0; attempt < 30 && !ok; ++attempt) {
        shift = shift == 0.0 ? std::max(1e-8 * scale, 0.25 * last_shift) : shift * 4.0;
        ok = direction(shift);
      }
    }
    last_shift = shift;
    if (!ok) {
      report.status = SolveStatus::LINEAR_SOLVE_FAILED;
      return report;
    }
    // The step of the objective's own Hessian by conjugate gradients that met their relative residual.
    const bool iterative_step = shift == 0.0 && linear.last_solve_iterative();
    if (shift > 0.0)
      ++report.regularisations;

    const double slope = g.dot(dq);
    const double resolvable = ROUNDOFF * std::max(std::abs(energy), std::abs(report.initial_energy));

    // Backtracking line search (Armijo), from the longest step the objective admits (contact's continuous
    // collision bound; 1 without contact).
    const double alpha_max = objective.max_step(q, dq);
    if (!(alpha_max > 0.0)) {
      report.status = SolveStatus::LINE_SEARCH_FAILED;
      return report;
    }
    double alpha = std::min(1.0, alpha_max);
    Eigen::VectorXd& trial = ws.trial;
    double trial_energy = 0.0;
    bool accepted = false;
    for (int ls = 0; ls < options.max_line_search_steps; ++ls) {
      trial = q;
      trial.noalias() += alpha * dq;
      trial_energy = objective.value(trial);
      if (std::isfinite(trial_energy) && trial_energy <= energy + options.armijo * alpha * slope) {
        accepted = true;
        break;
      }
      // Near the solution the energy change drops below round-off and Armijo becomes a coin toss; there a full
      // step that does not raise the energy beyond round-off and reduces the gradient is taken instead.
      if (alpha == 1.0 && std::isfinite(trial_energy) && trial_energy <= energy + resolvable) {
        objective.gradient_into(trial, ws.trial_g);
        if (ws.trial_g.norm() < report.gradient_norm) {
          accepted = true;
          break;
        }
      }
      alpha *= options.backtrack;
      ++report.line_search_backtracks;
    }
    report.step_norm = alpha * dq.norm();
    if (!accepted) {
      // At round-off level the energy cannot decrease any more: converged if the full step was tiny, or if the
      // gradient has dropped far enough that what is left of it is round-off.
      if (dq.norm() <= options.step_tolerance * std::max(1.0, q.norm())) {
        report.status = SolveStatus::CONVERGED_STEP;
        return report;
      }
      if (report.gradient_norm <= noise_goal) {
        report.status = SolveStatus::CONVERGED_ROUNDOFF;
        return report;
      }
      report.status = SolveStatus::LINE_SEARCH_FAILED;
      return report;
    }
    // Stalled at round-off: only a vanishing fraction of the step was accepted, it changed the energy by no more
    // than round-off, and either the Newton model promises a decrease (−½ g·Δq) the energy cannot resolve with a
    // small step, or the gradient has already dropped to noise_goal; STALLED_ITERATIONS times in a row. Round-off
    // in stiff samples can floor |g| above the gradient tolerance; a load step that starts at the previous
    // equilibrium would otherwise crawl to the iteration cap with steps of 1e-19.
    const bool unresolvable_model = -0.5 * slope <= resolvable && dq.norm() <= ROUNDOFF_STEP * std::max(1.0, q.norm());
    const bool stalled_now = alpha < STALLED_ALPHA && energy - trial_energy <= resolvable &&
                             (unresolvable_model || report.gradient_norm <= noise_goal);
    stalled = stalled_now ? stalled + 1 : 0;
    q = trial;
    energy = trial_energy;
    objective.gradient_into(q, g);
    report.energy = energy;
    report.gradient_norm = g.norm();
    logger().debug("newton {}: energy {:.10g}, |g| {:.3e}, |step| {:.3e}, alpha {}", it + 1, energy,
                   report.gradient_norm, report.step_norm, alpha);
    if (!g.allFinite()) {
      report.status = SolveStatus::NOT_FINITE;
      return report;
    }
    if (report.gradient_norm <= gradient_goal) {
      report.status = SolveStatus::CONVERGED_GRADIENT;
      return report;
    }
    // One exact Newton step solves a quadratic objective. After a full step solved by CG to its relative residual,
    // the gradient left is that residual plus the round-off of evaluating the forces (stiff inclusions floor it
    // above the tolerance); a further iteration would be a whole iterative solve spent on round-off (a linear FEM
    // of 500,000 unknowns took three where one gave the solution to 1e-8 of |q|). Taken once the gradient is down
    // to noise_goal, so that a Hessian that is not the objective's still iterates.
    if (iterative_step && alpha == 1.0 && objective.quadratic() && report.gradient_norm <= noise_goal) {
      report.status = SolveStatus::CONVERGED_STEP;
      return report;
    }
    if (stalled >= STALLED_ITERATIONS) {
      report.status = SolveStatus::CONVERGED_ROUNDOFF;
      return report;
    }
    // The full Newton step estimates the distance to the solution: once it is below the tolerance the iterate is
    // converged even when the line search shortened it (at round-off level the energy barely changes).
    if (dq.norm() <= options.step_tolerance * std::max(1.0, q.norm()) ||
        (options.step_converged && options.step_converged(dq))) {
      report.status = SolveStatus::CONVERGED_STEP;
      return report;
    }
  }
  report.status = SolveStatus::MAX_ITERATIONS;
  return report;
}

} // namespace framesim::solve
