#include "framesim/solve/conjugate_gradient.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/core/parse_name.hpp"
#include "framesim/solve/symmetric_product.hpp"

namespace framesim::solve {

std::string_view to_string(Preconditioner kind) {
  switch (kind) {
  case Preconditioner::INCOMPLETE_CHOLESKY:
    return "incomplete_cholesky";
  case Preconditioner::BLOCK_JACOBI:
    return "block_jacobi";
  }
  return "?";
}

bool parse_preconditioner(std::string_view name, Preconditioner& out) {
  static constexpr Preconditioner ALL_PRECONDITIONER[] = {Preconditioner::INCOMPLETE_CHOLESKY,
                                                          Preconditioner::BLOCK_JACOBI};
  return parse_name<Preconditioner>(name, ALL_PRECONDITIONER, out);
}

namespace {
constexpr Eigen::Index BLOCK = 3;
constexpr Eigen::Index GRAIN = 4096;
} // namespace

struct ConjugateGradient::Impl {
  ConjugateGradientOptions options;
  const Eigen::SparseMatrix<double>* A = nullptr;
  /// INCOMPLETE_CHOLESKY (Eigen's solvers can be neither copied nor assigned: made anew for each compute())
  std::unique_ptr<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>> ichol;
  std::vector<Eigen::Matrix3d> block_inverses; ///< BLOCK_JACOBI: #blocks inverses (the last block may be smaller)
  Eigen::VectorXd r, z, p, Ap;
  int iterations = 0;
  double residual = 0.0;
  bool negative = false;

  bool build_block_jacobi();
  void precondition(const Eigen::VectorXd& in, Eigen::VectorXd& out) const;
};

bool ConjugateGradient::Impl::build_block_jacobi() {
  const Eigen::Index n = A->rows();
  const Eigen::Index blocks = (n + BLOCK - 1) / BLOCK;
  block_inverses.assign(static_cast<std::size_t>(blocks), Eigen::Matrix3d::Identity());
  bool ok = true;
  for (Eigen::Index b = 0; b < blocks && ok; ++b) {
    const Eigen::Index first = b * BLOCK;
    const Eigen::Index size = std::min(BLOCK, n - first);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    for (Eigen::Index c = first; c < first + size; ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(*A, c); it; ++it)
        if (it.row() >= first && it.row() < first + size)
          D(it.row() - first, c - first) = it.value();
    const Eigen::LLT<Eigen::Matrix3d> llt(D);
    ok = llt.info() == Eigen::Success;
    if (ok)
      block_inverses[static_cast<std::size_t>(b)] = llt.solve(Eigen::Matrix3d::Identity());
  }
  return ok;
}

void ConjugateGradient::Impl::precondition(const Eigen::VectorXd& in, Eigen::VectorXd& out) const {
  if (options.preconditioner == Preconditioner::INCOMPLETE_CHOLESKY) {
    out = ichol->solve(in);
    return;
  }
  const Eigen::Index n = in.size();
  out.resize(n);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, static_cast<Eigen::Index>(block_inverses.size()), GRAIN),
                    [&](const tbb::blocked_range<Eigen::Index>& range) {
                      for (Eigen::Index b = range.begin(); b != range.end(); ++b) {
                        const Eigen::Index first = b * BLOCK;
                        const Eigen::Index size = std::min(BLOCK, n - first);
                        const Eigen::Matrix3d& inverse = block_inverses[static_cast<std::size_t>(b)];
                        if (size == BLOCK) {
                          out.segment<3>(first).noalias() = inverse * in.segment<3>(first);
                        } else {
                          out.segment(first, size).noalias() =
                              inverse.topLeftCorner(size, size) * in.segment(first, size);
                        }
                      }
                    });
}

ConjugateGradient::ConjugateGradient(const ConjugateGradientOptions& options) : m_impl(std::make_unique<Impl>()) {
  set_options(options);
}
ConjugateGradient::~ConjugateGradient() = default;
ConjugateGradient::ConjugateGradient(ConjugateGradient&&) noexcept = default;
ConjugateGradient& ConjugateGradient::operator=(ConjugateGradient&&) noexcept = default;

void ConjugateGradient::set_options(const ConjugateGradientOptions& options) {
  FRAMESIM_CHECK(options.tolerance > 0.0 && options.tolerance < 1.0 && options.max_iterations > 0,
                 "conjugate gradients: tolerance {} (in (0, 1)), max_iterations {} (> 0)", options.tolerance,
                 options.max_iterations);
  m_impl->options = options;
}
const ConjugateGradientOptions& ConjugateGradient::options() const {
  return m_impl->options;
}

bool ConjugateGradient::compute(const Eigen::SparseMatrix<double>& A) {
  FRAMESIM_CHECK(A.rows() == A.cols() && A.isCompressed(), "conjugate gradients: a {}x{} matrix (compressed: {})",
                 A.rows(), A.cols(), A.isCompressed());
  Impl& s = *m_impl;
  s.A = &A;
  if (s.options.preconditioner == Preconditioner::BLOCK_JACOBI) {
    s.ichol.reset();
    if (s.build_block_jacobi())
      return true;
  } else {
    s.block_inverses = {};
    s.ichol.reset(); // before the new one: two factors are never held at once
    s.ichol = std::make_unique<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>();
    s.ichol->compute(A); // reads the lower triangle
    if (s.ichol->info() == Eigen::Success)
      return true;
  }
  s.A = nullptr;
  return false;
}

bool ConjugateGradient::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  Impl& s = *m_impl;
  FRAMESIM_CHECK(s.A != nullptr && b.size() == s.A->rows(),
                 "conjugate gradients: no preconditioner, or {} entries "
                 "for {} unknowns",
                 b.size(), s.A ? s.A->rows() : 0);
  const Eigen::SparseMatrix<double>& A = *s.A;
  s.iterations = 0;
  s.negative = false;
  x.setZero(b.size());
  s.r = b;
  const double b_norm = b.norm();
  s.residual = b_norm > 0.0 ? 1.0 : 0.0;
  if (!(b_norm > 0.0))
    return b_norm == 0.0;
  const double goal = s.options.tolerance * b_norm;
  double rz = 0.0;
  for (int it = 0; it < s.options.max_iterations; ++it) {
    s.precondition(s.r, s.z);
    const double rz_new = s.r.dot(s.z);
    if (it == 0)
      s.p = s.z;
    else
      s.p = s.z + (rz_new / rz) * s.p;
    rz = rz_new;
    symmetric_times(A, s.p, s.Ap);
    const double curvature = s.p.dot(s.Ap);
    if (!(curvature > 0.0)) {
      s.negative = true;
      return false;
    }
    const double alpha = rz / curvature;
    x.noalias() += alpha * s.p;
    s.r.noalias() -= alpha * s.Ap;
    s.iterations = it + 1;
    const double r_norm = s.r.norm();
    s.residual = r_norm / b_norm;
    if (!std::isfinite(r_norm))
      return false;
    if (r_norm <= goal) {
      // The recurrence's residual drifts from b − A x over thousands of iterations: confirm with the true one.
      symmetric_times(A, x, s.Ap);
      s.r = b - s.Ap;
      const double true_norm = s.r.norm();
      s.residual = true_norm / b_norm;
      if (true_norm <= goal)
        return x.allFinite();
    }
  }
  return false;
}

int ConjugateGradient::iterations() const {
  return m_impl->iterations;
}
double ConjugateGradient::relative_residual() const {
  return m_impl->residual;
}
bool ConjugateGradient::negative_curvature() const {
  return m_impl->negative;
}

} // namespace framesim::solve
