#include "framesim/solve/two_level_preconditioner.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/solve/symmetric_product.hpp"

namespace framesim::solve {

namespace {
constexpr int POWER_ITERATIONS = 20;
constexpr double LAMBDA_SAFETY = 1.1; ///< λ̂ raised by this: the power iteration approaches λ_max from below
constexpr double WEIGHT = 1.1;        ///< ω = WEIGHT / λ̂, below the bound 2 / λ_max
} // namespace

struct TwoLevelPreconditioner::Coarse {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt;
};

TwoLevelPreconditioner::TwoLevelPreconditioner() : m_coarse(std::make_unique<Coarse>()) {}
TwoLevelPreconditioner::~TwoLevelPreconditioner() = default;
TwoLevelPreconditioner::TwoLevelPreconditioner(TwoLevelPreconditioner&&) noexcept = default;
TwoLevelPreconditioner& TwoLevelPreconditioner::operator=(TwoLevelPreconditioner&&) noexcept = default;

bool TwoLevelPreconditioner::compute(const Eigen::SparseMatrix<double>& A, const CoarseSpace& space) {
  const Eigen::Index n = A.rows();
  FRAMESIM_CHECK(A.cols() == n && A.isCompressed(), "a compressed square matrix is needed ({}x{})", A.rows(), A.cols());
  FRAMESIM_CHECK(space.prolongation.rows() == n, "a coarse space of {} rows for {} unknowns", space.prolongation.rows(),
                 n);
  // Smoother blocks and their inverses.
  m_block_start.assign(1, 0);
  if (space.blocks.empty()) {
    for (Eigen::Index i = 0; i < n; ++i)
      m_block_start.push_back(i + 1);
  } else {
    for (const std::int8_t size : space.blocks) {
      FRAMESIM_CHECK(size >= 1 && size <= 3, "smoother block of size {}", static_cast<int>(size));
      m_block_start.push_back(m_block_start.back() + size);
    }
    FRAMESIM_CHECK(m_block_start.back() == n, "smoother blocks cover {} of {} unknowns", m_block_start.back(), n);
  }
  const std::size_t blocks = m_block_start.size() - 1;
  m_block_inverse.assign(blocks, Eigen::Matrix3d::Zero());
  std::vector<std::uint8_t> ok(blocks, 1);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const Eigen::Index first = m_block_start[b];
    const auto size = static_cast<int>(m_block_start[b + 1] - first);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    for (int c = 0; c < size; ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, first + c); it; ++it)
        if (it.row() >= first && it.row() < first + size)
          D(it.row() - first, c) = it.value();
    const Eigen::LLT<Eigen::Matrix3d> llt(D);
    if (llt.info() != Eigen::Success || !(D.diagonal().array() > 0.0).all()) {
      ok[b] = 0;
      return;
    }
    m_block_inverse[b] = llt.solve(Eigen::Matrix3d::Identity());
    for (int r = size; r < 3; ++r)
      m_block_inverse[b].row(r).setZero(), m_block_inverse[b].col(r).setZero();
  });
  if (std::find(ok.begin(), ok.end(), std::uint8_t{0}) != ok.end())
    return false;

  // λ_max(D⁻¹ A) by power iteration on y = D⁻¹ A x. With C = D^-½ A D^-½ and u = D^½ x the quotient
  // (A x)ᵀ y / xᵀ A x = uᵀC²u / uᵀCu lies below λ_max(C) = λ_max(D⁻¹A) and tends to it.
  Eigen::VectorXd x(n), Ax, y;
  for (Eigen::Index i = 0; i < n; ++i)
    x[i] = 1.0 + 0.5 * std::sin(0.7 * static_cast<double>(i)); // deterministic, no symmetry of a lattice
  double lambda = 0.0;
  for (int it = 0; it < POWER_ITERATIONS; ++it) {
    symmetric_times(A, x, Ax);
    smooth(Ax, y);
    const double xAx = x.dot(Ax);
    const double norm = y.norm();
    if (!(xAx > 0.0) || !(norm > 0.0) || !std::isfinite(norm))
      return false;
    lambda = Ax.dot(y) / xAx;
    x = y / norm;
  }
  m_omega = WEIGHT / (LAMBDA_SAFETY * lambda);

  // Galerkin coarse operator.
  m_P = space.prolongation;
  m_P.makeCompressed();
  m_Pt = m_P.transpose();
  const Eigen::SparseMatrix<double> AP = A * m_P;
  Eigen::SparseMatrix<double> Ac = m_P.transpose() * AP;
  Ac = 0.5 * (Ac + Eigen::SparseMatrix<double>(Ac.transpose()));
  Ac.makeCompressed();
  m_coarse->llt.compute(Ac);
  return m_coarse->llt.info() == Eigen::Success;
}

void TwoLevelPreconditioner::smooth(const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
  z.resize(r.size());
  const std::size_t blocks = m_block_start.size() - 1;
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const Eigen::Index first = m_block_start[b];
    const Eigen::Index size = m_block_start[b + 1] - first;
    if (size == 3) {
      z.segment<3>(first) = m_block_inverse[b] * r.segment<3>(first);
    } else {
      for (Eigen::Index i = 0; i < size; ++i)
        z[first + i] = m_block_inverse[b].row(i).head(size).dot(r.segment(first, size));
    }
  });
}

void TwoLevelPreconditioner::apply(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& r,
                                   Eigen::VectorXd& z) const {
  FRAMESIM_CHECK(r.size() == m_P.rows() && A.rows() == m_P.rows(), "apply() before compute() or of the wrong size");
  smooth(r, z);
  z *= m_omega;
  symmetric_times(A, z, m_Az);
  m_t = r - m_Az;
  m_rc.resize(m_Pt.rows());
  tbb::parallel_for(Eigen::Index{0}, m_Pt.rows(), [&](Eigen::Index i) { m_rc[i] = m_Pt.row(i).dot(m_t); });
  m_yc = m_coarse->llt.solve(m_rc);
  z.noalias() += m_P * m_yc;
  symmetric_times(A, z, m_Az);
  m_t = r - m_Az;
  smooth(m_t, m_Az); // m_Az reused as the smoothed residual
  z.noalias() += m_omega * m_Az;
}

} // namespace framesim::solve
