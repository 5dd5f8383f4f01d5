#include "framesim/solve/linear_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/memory.hpp"
#include "framesim/solve/supernodal_llt.hpp"
#include "framesim/solve/symmetric_product.hpp"

namespace framesim::solve {

std::string_view to_string(LinearSolverKind kind) {
  switch (kind) {
  case LinearSolverKind::AUTO:
    return "auto";
  case LinearSolverKind::SIMPLICIAL_LDLT:
    return "simplicial_ldlt";
  case LinearSolverKind::SUPERNODAL_LLT:
    return "cholmod";
  case LinearSolverKind::DENSE_LDLT:
    return "dense_ldlt";
  case LinearSolverKind::TWO_LEVEL_CG:
    return "two_level_cg";
  }
  return "?";
}

namespace {
constexpr Eigen::Index DENSE_LIMIT = 200;
constexpr int PROGRESS_ITERATIONS = 25; ///< a long CG solve logs its residual this often ...
constexpr int PROGRESS_SECONDS = 5;     ///< ... once it has run this long

/// 64-bit mixing of a word sequence (splitmix64's finaliser per word): equal inputs give equal fingerprints, and
/// a change anywhere changes it but with probability 2⁻⁶⁴.
struct Fingerprint {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  void add(std::uint64_t w) {
    w += 0x9e3779b97f4a7c15ULL + h;
    w = (w ^ (w >> 30)) * 0xbf58476d1ce4e5b9ULL;
    w = (w ^ (w >> 27)) * 0x94d049bb133111ebULL;
    h = w ^ (w >> 31);
  }
  template <class T>
  void add_all(const T* p, Eigen::Index n) {
    for (Eigen::Index i = 0; i < n; ++i) {
      std::uint64_t w = 0;
      std::memcpy(&w, p + i, sizeof(T));
      add(w);
    }
  }
};

/// What identifies a compressed matrix's pattern, and its values.
struct MatrixPrint {
  Eigen::Index rows = -1;
  Eigen::Index entries = -1;
  std::uint64_t pattern = 0;
  std::uint64_t values = 0;
  bool same_pattern(const MatrixPrint& o) const {
    return rows == o.rows && entries == o.entries && pattern == o.pattern;
  }
};

MatrixPrint print_of(const Eigen::SparseMatrix<double>& A) {
  MatrixPrint p;
  if (!A.isCompressed())
    return p; // never equal to a compressed one's
  p.rows = A.rows();
  p.entries = A.nonZeros();
  Fingerprint pattern;
  pattern.add_all(A.outerIndexPtr(), A.outerSize() + 1);
  pattern.add_all(A.innerIndexPtr(), A.nonZeros());
  Fingerprint values;
  values.add_all(A.valuePtr(), A.nonZeros());
  p.pattern = pattern.h;
  p.values = values.h;
  return p;
}

} // namespace

struct LinearSolver::Impl {
  LinearSolverKind requested;
  LinearSolverKind used = LinearSolverKind::AUTO;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  SupernodalLLT cholmod;
  Eigen::LDLT<Eigen::MatrixXd> dense;
  Eigen::MatrixXd dense_matrix; ///< DENSE_LDLT: A as a dense matrix (kept, so no allocation per factorisation)
  TwoLevelPreconditioner two_level;
  std::optional<CoarseSpace> coarse_space;
  MatrixPrint analysed_print; ///< the pattern of the last symbolic analysis
  bool analysed = false;
  bool factorized = false;
  int symbolic = 0;
  int numeric = 0;
  int reused = 0;
  MatrixPrint factor_print;                             ///< the matrix of the last successful factorisation
  bool lagged = false;                                  ///< set_lagged_factorization()
  const Eigen::SparseMatrix<double>* pending = nullptr; ///< lagged: the matrix solve() works on, not factorised
  bool refresh = false;                                 ///< lagged: factorise at the next factorize()
  int lagged_solves = 0;
  int lagged_iterations = 0;
  Eigen::VectorXd r, z, p, Ap; ///< CG workspaces
  /// `pending` as an Operator.
  struct PendingOperator final : Operator {
    const Impl* impl = nullptr;
    void apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const override {
      symmetric_times(*impl->pending, v, out);
    }
  };
  PendingOperator pending_operator;
  bool negative_curvature = false; ///< the last CG met pᵀAp <= 0
  bool last_iterative = false;     ///< the last solve() was CG meeting its tolerance

  /// Numeric (and, for a new pattern, symbolic) factorisation of A, whose fingerprints are `print`.
  bool factor_now(const Eigen::SparseMatrix<double>& A, const MatrixPrint& print);
  /// Preconditioned CG on `A` (by default `pending`) from x = M⁻¹ b (M: the last factorisation, or the two-level
  /// cycle), to a relative residual `tolerance` within `max_iterations`; false when it does not converge or meets
  /// negative curvature. A solve that needed more than `refresh_after` iterations makes a fresh factorisation due.
  bool conjugate_gradients(const Operator& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance,
                           int max_iterations, int refresh_after);
  /// x = M⁻¹ b.
  void precondition(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  /// x = A⁻¹ b with the last factorisation (direct kinds).
  void direct_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
};

LinearSolver::LinearSolver(LinearSolverKind kind) : m_impl(std::make_unique<Impl>()) {
  m_impl->requested = kind;
  m_impl->pending_operator.impl = m_impl.get();
}
LinearSolver::~LinearSolver() = default;
LinearSolver::LinearSolver(LinearSolver&&) noexcept = default;
LinearSolver& LinearSolver::operator=(LinearSolver&&) noexcept = default;

bool LinearSolver::factorize(const Eigen::SparseMatrix<double>& A) {
  FRAMESIM_CHECK(A.rows() == A.cols(), "matrix is {}x{}", A.rows(), A.cols());
  Impl& s = *m_impl;
  if (s.used == LinearSolverKind::AUTO) {
    if (s.requested != LinearSolverKind::AUTO)
      s.used = s.requested;
    else if (A.rows() < DENSE_LIMIT)
      s.used = LinearSolverKind::DENSE_LDLT;
    else if (s.coarse_space && A.rows() >= TWO_LEVEL_MIN_UNKNOWNS)
      s.used = LinearSolverKind::TWO_LEVEL_CG;
    else
      s.used = LinearSolverKind::SUPERNODAL_LLT;
  }
  s.pending = nullptr;
  // The same matrix as the last successful factorisation (a linear law's constant Hessian, a repeated solve):
  // keep that factorisation. Fingerprinting the matrix costs one pass, far less than factorising.
  const MatrixPrint print = print_of(A);
  const bool same = s.factorized && print.same_pattern(s.factor_print);
  if (same && print.values == s.factor_print.values) {
    ++s.reused;
    if (s.used == LinearSolverKind::TWO_LEVEL_CG)
      s.pending = &A;
    return true;
  }
  if (same && s.lagged && !s.refresh && s.used != LinearSolverKind::DENSE_LDLT &&
      s.used != LinearSolverKind::TWO_LEVEL_CG && A.rows() >= LAGGED_MIN_UNKNOWNS) {
    s.pending = &A; // solve() runs CG on A, preconditioned by the last factorisation
    return true;
  }
  return s.factor_now(A, print);
}

bool LinearSolver::Impl::factor_now(const Eigen::SparseMatrix<double>& A, const MatrixPrint& print) {
  factorized = false;
  pending = nullptr;
  refresh = false;
  ++numeric;
  if (used == LinearSolverKind::DENSE_LDLT) {
    dense_matrix = A;
    dense.compute(dense_matrix);
    factorized = dense.info() == Eigen::Success && dense.isPositive();
  } else if (used == LinearSolverKind::TWO_LEVEL_CG) {
    FRAMESIM_CHECK(coarse_space.has_value(), "the two-level solver has no coarse space");
    FRAMESIM_CHECK(A.isCompressed(), "the two-level solver needs a compressed matrix");
    factorized = two_level.compute(A, *coarse_space);
    if (factorized)
      pending = &A;
  } else {
    if (!analysed || !print.same_pattern(analysed_print)) { // A's pattern, compressed (never equal otherwise)
      if (used == LinearSolverKind::SIMPLICIAL_LDLT)
        ldlt.analyzePattern(A);
      else {
        cholmod.analyzePattern(A);
        require_memory(fmt::format("the sparse Cholesky factor of {} unknowns", A.rows()),
                       cholmod.planned_factor_bytes(),
                       "use a coarser grid (/grid/voxel_size) or fewer frames, for the FEM /solver/linear_solver "
                       "\"two_level_cg\" (no factor of the whole system), or raise --max-memory");
      }
      analysed_print = print;
      analysed = true;
      ++symbolic;
    }
    if (used == LinearSolverKind::SIMPLICIAL_LDLT) {
      ldlt.factorize(A);
      factorized = ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0.0).all();
    } else {
      cholmod.factorize(A);
      factorized = cholmod.info() == Eigen::Success;
    }
  }
  if (factorized)
    factor_print = print;
  return factorized;
}

void LinearSolver::Impl::direct_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  switch (used) {
  case LinearSolverKind::DENSE_LDLT:
    x.resize(b.size());
    x = dense.solve(b);
    break;
  case LinearSolverKind::SIMPLICIAL_LDLT:
    x = ldlt.solve(b);
    break;
  default:
    x = cholmod.solve(b);
    break;
  }
}

void LinearSolver::Impl::precondition(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  if (used == LinearSolverKind::TWO_LEVEL_CG)
    two_level.apply(*pending, b, x);
  else
    direct_solve(b, x);
}

bool LinearSolver::Impl::conjugate_gradients(const Operator& A, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                             double tolerance, int max_iterations, int refresh_after) {
  const double goal = tolerance * b.norm();
  negative_curvature = false;
  precondition(b, x); // the start: the old factorisation's answer, or one two-level cycle
  A.apply(x, r);
  r = b - r;
  double rz = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int it = 0; it <= max_iterations; ++it) {
    if (it > 0 && it % PROGRESS_ITERATIONS == 0 &&
        std::chrono::steady_clock::now() - start > std::chrono::seconds(PROGRESS_SECONDS))
      logger().info("{} CG: iteration {}, relative residual {:.2e} (goal {:.0e})", to_string(used), it,
                    r.norm() / b.norm(), tolerance);
    if (!(r.norm() > goal)) { // also ends on NaN, which the caller's allFinite() then reports
      ++lagged_solves;
      lagged_iterations += it;
      refresh = it > refresh_after;
      return true;
    }
    if (it == max_iterations)
      break;
    precondition(r, z);
    const double rz_new = r.dot(z);
    if (it == 0)
      p = z;
    else
      p = z + (rz_new / rz) * p;
    rz = rz_new;
    A.apply(p, Ap);
    const double curvature = p.dot(Ap);
    if (!(curvature > 0.0)) {
      negative_curvature = true; // pᵀAp <= 0: A is not positive definite (or NaN crept in)
      return false;
    }
    const double alpha = rz / curvature;
    x.noalias() += alpha * p;
    r.noalias() -= alpha * Ap;
  }
  return false;
}

bool LinearSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  Impl& s = *m_impl;
  s.last_iterative = false;
  if (!s.factorized)
    return false;
  if (s.used == LinearSolverKind::TWO_LEVEL_CG) {
    if (s.pending == nullptr)
      return false;
    s.last_iterative = s.conjugate_gradients(s.pending_operator, b, x, TWO_LEVEL_TOLERANCE, TWO_LEVEL_MAX_ITERATIONS,
                                             TWO_LEVEL_MAX_ITERATIONS) &&
                       x.allFinite();
    return s.last_iterative;
  }
  if (s.pending != nullptr) {
    const Eigen::SparseMatrix<double>& A = *s.pending;
    if (s.conjugate_gradients(s.pending_operator, b, x, LAGGED_TOLERANCE, LAGGED_MAX_ITERATIONS,
                              LAGGED_REFRESH_ITERATIONS)) {
      s.last_iterative = x.allFinite();
      return s.last_iterative;
    }
    if (s.negative_curvature)
      return false; // a proof that A is not positive definite: no factorisation needed to say so
    // CG did not make it: factorise A itself, which also tells whether it is positive definite.
    if (!s.factor_now(A, print_of(A)))
      return false;
  }
  s.direct_solve(b, x);
  return x.allFinite();
}

bool LinearSolver::can_precondition(Eigen::Index n) const {
  const Impl& s = *m_impl;
  return s.factorized && !s.refresh && s.used != LinearSolverKind::TWO_LEVEL_CG && s.factor_print.rows == n;
}

bool LinearSolver::solve_preconditioned(const Operator& A, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  Impl& s = *m_impl;
  s.last_iterative = false;
  FRAMESIM_CHECK(can_precondition(b.size()), "no factorisation of {} unknowns to precondition with", b.size());
  const bool converged =
      s.conjugate_gradients(A, b, x, PRODUCTS_TOLERANCE, PRODUCTS_MAX_ITERATIONS, PRODUCTS_REFRESH_ITERATIONS) &&
      x.allFinite();
  if (!converged)
    s.refresh = true; // the caller assembles A: factorise it afresh, not CG on it again
  s.last_iterative = converged;
  return converged;
}

void LinearSolver::set_coarse_space(CoarseSpace space) {
  m_impl->coarse_space = std::move(space);
  m_impl->factorized = false; // a preconditioner set up on the old space must not be kept
}
bool LinearSolver::has_coarse_space() const {
  return m_impl->coarse_space.has_value();
}

void LinearSolver::set_lagged_factorization(bool on) {
  m_impl->lagged = on;
  if (!on)
    m_impl->pending = nullptr;
}
void LinearSolver::discard_factorization() {
  m_impl->factorized = false;
  m_impl->pending = nullptr;
  m_impl->refresh = false;
  m_impl->negative_curvature = false;
  m_impl->last_iterative = false;
}
bool LinearSolver::last_solve_iterative() const {
  return m_impl->last_iterative;
}
int LinearSolver::lagged_solves() const {
  return m_impl->lagged_solves;
}
int LinearSolver::lagged_iterations() const {
  return m_impl->lagged_iterations;
}

LinearSolverKind LinearSolver::kind() const {
  return m_impl->used;
}
int LinearSolver::symbolic_factorizations() const {
  return m_impl->symbolic;
}
int LinearSolver::numeric_factorizations() const {
  return m_impl->numeric;
}
int LinearSolver::reused_factorizations() const {
  return m_impl->reused;
}

} // namespace framesim::solve
