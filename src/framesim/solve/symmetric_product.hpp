#pragma once
/// y = A x for a symmetric compressed matrix stored in full (both triangles), in parallel over columns with the
/// same bits for any number of threads: y_i = A(:, i) · x, since A(:, i) is row i (the conjugate-gradient products
/// of the lagged factorisation; Eigen's column-major product scatters and runs on one thread).
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace framesim::solve {

/// y (resized to A.rows(), no allocation when it has that size) = A x, A square, compressed, symmetric.
void symmetric_times(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& x, Eigen::VectorXd& y);

} // namespace framesim::solve
