#include "framesim/solve/linear_solver.hpp"

#include <algorithm>

#include "framesim/core/parse_name.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "framesim/core/error.hpp"
#include "framesim/solve/cholmod_memory.hpp"
#include "framesim/solve/sparse_patterns.hpp"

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

bool parse_linear_solver_kind(std::string_view name, LinearSolverKind& out) {
  static constexpr LinearSolverKind ALL_LINEAR_SOLVER_KIND[] = {
      LinearSolverKind::AUTO, LinearSolverKind::SIMPLICIAL_LDLT, LinearSolverKind::SUPERNODAL_LLT,
      LinearSolverKind::DENSE_LDLT};
  return parse_name<LinearSolverKind>(name, ALL_LINEAR_SOLVER_KIND, out);
}

namespace {
constexpr Eigen::Index DENSE_LIMIT = 200;

} // namespace

/// Installs the CHOLMOD block cache before the first CHOLMOD object exists (a member ahead of them in Impl).
struct CholmodMemory {
  CholmodMemory() { install_cholmod_block_cache(); }
};

struct LinearSolver::Impl {
  CholmodMemory memory;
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
  Eigen::SparseMatrix<double> factor; ///< the matrix of the last successful factorisation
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
  // The same matrix as the last successful factorisation (a linear law's constant Hessian, a repeated solve):
  // keep that factorisation. Comparing the values costs one pass, far less than factorising.
  if (s.factorized && s.factor.rows() == A.rows() && same_pattern(s.factor, A) &&
      std::equal(A.valuePtr(), A.valuePtr() + A.nonZeros(), s.factor.valuePtr())) {
    ++s.reused;
    return true;
  }
  s.factorized = false;
  ++s.numeric;
  if (s.used == LinearSolverKind::DENSE_LDLT) {
    s.dense_matrix = A;
    s.dense.compute(s.dense_matrix);
    s.factorized = s.dense.info() == Eigen::Success && s.dense.isPositive();
  } else {
    if (!s.analysed || !same_pattern(s.pattern, A)) { // A's pattern, compressed (same_pattern is false otherwise)
      if (s.used == LinearSolverKind::SIMPLICIAL_LDLT)
        s.ldlt.analyzePattern(A);
      else
        s.cholmod.analyzePattern(A);
      s.pattern = A;
      s.analysed = true;
      ++s.symbolic;
    }
    if (s.used == LinearSolverKind::SIMPLICIAL_LDLT) {
      s.ldlt.factorize(A);
      s.factorized = s.ldlt.info() == Eigen::Success && (s.ldlt.vectorD().array() > 0.0).all();
    } else {
      s.cholmod.factorize(A);
      s.factorized = s.cholmod.info() == Eigen::Success;
    }
  }
  if (s.factorized && A.isCompressed())
    s.factor = A; // same pattern as last time: a copy of the values, no allocation
  return s.factorized;
}

bool LinearSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  const Impl& s = *m_impl;
  if (!s.factorized)
    return false;
  switch (s.used) {
  case LinearSolverKind::DENSE_LDLT:
    x.resize(b.size());
    x = s.dense.solve(b);
    break;
  case LinearSolverKind::SIMPLICIAL_LDLT:
    x = s.ldlt.solve(b);
    break;
  default:
    x = s.cholmod.solve(b);
    break;
  }
  return x.allFinite();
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
