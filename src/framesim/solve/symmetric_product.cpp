#include "framesim/solve/symmetric_product.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"

namespace framesim::solve {

namespace {
constexpr Eigen::Index SERIAL_ENTRIES = 20000; ///< below this many entries one thread is faster
constexpr Eigen::Index GRAIN_COLUMNS = 64;
} // namespace

void symmetric_times(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  FRAMESIM_CHECK(A.rows() == A.cols() && A.cols() == x.size() && A.isCompressed(),
                 "symmetric_times: a {}x{} matrix (compressed: {}) times {} entries", A.rows(), A.cols(),
                 A.isCompressed(), x.size());
  y.resize(A.rows());
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  const double* xs = x.data();
  double* ys = y.data();
  const auto columns = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index i = begin; i < end; ++i) {
      double sum = 0.0;
      for (int k = outer[i]; k < outer[i + 1]; ++k)
        sum += values[k] * xs[inner[k]];
      ys[i] = sum;
    }
  };
  if (A.nonZeros() < SERIAL_ENTRIES) {
    columns(0, A.cols());
    return;
  }
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, A.cols(), GRAIN_COLUMNS),
                    [&](const tbb::blocked_range<Eigen::Index>& r) { columns(r.begin(), r.end()); });
}

} // namespace framesim::solve
