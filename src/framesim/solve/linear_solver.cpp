#include "framesim/solve/linear_solver.hpp"

#include <algorithm>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "framesim/core/error.hpp"
#include "framesim/solve/sparse_patterns.hpp"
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
  }
  return "?";
}

namespace {
constexpr Eigen::Index DENSE_LIMIT = 200;

} // namespace

struct LinearSolver::Impl {
  LinearSolverKind requested;
  LinearSolverKind used = LinearSolverKind::AUTO;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> cholmod;
  Eigen::LDLT<Eigen::MatrixXd> dense;
  Eigen::MatrixXd dense_matrix; ///< DENSE_LDLT: A as a dense matrix (kept, so no allocation per factorisation)
  Eigen::SparseMatrix<double> pattern;
  bool analysed = false;
  bool factorized = false;
  int symbolic = 0;
  int numeric = 0;
  int reused = 0;
  Eigen::SparseMatrix<double> factor;                   ///< the matrix of the last successful factorisation
  bool lagged = false;                                  ///< set_lagged_factorization()
  const Eigen::SparseMatrix<double>* pending = nullptr; ///< lagged: the matrix solve() works on, not factorised
  bool refresh = false;                                 ///< lagged: factorise at the next factorize()
  int lagged_solves = 0;
  int lagged_iterations = 0;
  Eigen::VectorXd r, z, p, Ap;     ///< CG workspaces
  bool negative_curvature = false; ///< the last CG met pᵀAp <= 0

  /// Numeric (and, for a new pattern, symbolic) factorisation of A.
  bool factor_now(const Eigen::SparseMatrix<double>& A);
  /// Preconditioned CG on `pending` from x = M⁻¹ b; false when it does not converge or meets negative curvature.
  bool conjugate_gradients(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  /// x = M⁻¹ b with the last factorisation.
  void direct_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
};

LinearSolver::LinearSolver(LinearSolverKind kind) : m_impl(std::make_unique<Impl>()) {
  m_impl->requested = kind;
}
LinearSolver::~LinearSolver() = default;
LinearSolver::LinearSolver(LinearSolver&&) noexcept = default;
LinearSolver& LinearSolver::operator=(LinearSolver&&) noexcept = default;

bool LinearSolver::factorize(const Eigen::SparseMatrix<double>& A) {
  FRAMESIM_CHECK(A.rows() == A.cols(), "matrix is {}x{}", A.rows(), A.cols());
  Impl& s = *m_impl;
  if (s.used == LinearSolverKind::AUTO)
    s.used = s.requested != LinearSolverKind::AUTO
                 ? s.requested
                 : (A.rows() < DENSE_LIMIT ? LinearSolverKind::DENSE_LDLT : LinearSolverKind::SUPERNODAL_LLT);
  s.pending = nullptr;
  // The same matrix as the last successful factorisation (a linear law's constant Hessian, a repeated solve):
  // keep that factorisation. Comparing the values costs one pass, far less than factorising.
  const bool same = s.factorized && same_pattern(s.factor, A);
  if (same && std::equal(A.valuePtr(), A.valuePtr() + A.nonZeros(), s.factor.valuePtr())) {
    ++s.reused;
    return true;
  }
  if (same && s.lagged && !s.refresh && s.used != LinearSolverKind::DENSE_LDLT && A.rows() >= LAGGED_MIN_UNKNOWNS) {
    s.pending = &A; // solve() runs CG on A, preconditioned by the factorisation of s.factor
    return true;
  }
  return s.factor_now(A);
}

bool LinearSolver::Impl::factor_now(const Eigen::SparseMatrix<double>& A) {
  factorized = false;
  pending = nullptr;
  refresh = false;
  ++numeric;
  if (used == LinearSolverKind::DENSE_LDLT) {
    dense_matrix = A;
    dense.compute(dense_matrix);
    factorized = dense.info() == Eigen::Success && dense.isPositive();
  } else {
    if (!analysed || !same_pattern(pattern, A)) { // A's pattern, compressed (same_pattern is false otherwise)
      if (used == LinearSolverKind::SIMPLICIAL_LDLT)
        ldlt.analyzePattern(A);
      else
        cholmod.analyzePattern(A);
      pattern = A;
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
  if (factorized && A.isCompressed())
    factor = A; // same pattern as last time: a copy of the values, no allocation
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

bool LinearSolver::Impl::conjugate_gradients(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const Eigen::SparseMatrix<double>& A = *pending;
  const double goal = LAGGED_TOLERANCE * b.norm();
  negative_curvature = false;
  direct_solve(b, x); // the old factorisation's answer: the start
  symmetric_times(A, x, r);
  r = b - r;
  double rz = 0.0;
  for (int it = 0; it <= LAGGED_MAX_ITERATIONS; ++it) {
    if (!(r.norm() > goal)) { // also ends on NaN, which the caller's allFinite() then reports
      ++lagged_solves;
      lagged_iterations += it;
      refresh = it > LAGGED_REFRESH_ITERATIONS;
      return true;
    }
    if (it == LAGGED_MAX_ITERATIONS)
      break;
    direct_solve(r, z);
    const double rz_new = r.dot(z);
    if (it == 0)
      p = z;
    else
      p = z + (rz_new / rz) * p;
    rz = rz_new;
    symmetric_times(A, p, Ap);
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
  if (!s.factorized)
    return false;
  if (s.pending != nullptr) {
    const Eigen::SparseMatrix<double>& A = *s.pending;
    if (s.conjugate_gradients(b, x))
      return x.allFinite();
    if (s.negative_curvature)
      return false; // a proof that A is not positive definite: no factorisation needed to say so
    // CG did not make it: factorise A itself, which also tells whether it is positive definite.
    if (!s.factor_now(A))
      return false;
  }
  s.direct_solve(b, x);
  return x.allFinite();
}

void LinearSolver::set_lagged_factorization(bool on) {
  m_impl->lagged = on;
  if (!on)
    m_impl->pending = nullptr;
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
