#pragma once
/// CHOLMOD's supernodal LLᵀ (through Eigen's CholmodSupport), with the memory its symbolic analysis plans for the
/// numeric factorisation, so that callers can check it (require_memory) before the factor is allocated.
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

namespace framesim::solve {

class SupernodalLLT : public Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> {
public:
  /// Bytes the numeric factorisation will hold after the last analyzePattern(): the supernodes' values and row
  /// indices and the largest update matrix (CHOLMOD's own plan: L->xsize, L->ssize, L->maxcsize); for a simplicial
  /// factor, its nonzeros. 0 before any analysis.
  [[nodiscard]] double planned_factor_bytes() {
    const cholmod_factor* L = m_cholmodFactor;
    if (L == nullptr)
      return 0.0;
    if (L->is_super == 0)
      return static_cast<double>(cholmod().lnz) * (sizeof(double) + sizeof(int));
    return static_cast<double>(L->xsize) * sizeof(double) + static_cast<double>(L->ssize) * sizeof(int) +
           static_cast<double>(L->maxcsize) * sizeof(double);
  }
};

} // namespace framesim::solve
