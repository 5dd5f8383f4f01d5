#pragma once
/// The one finite-difference harness (docs/conventions.md, "Tests"): central differences of a vector function.
#include <functional>

#include <Eigen/Core>

namespace framesim::testing {

/// Central-difference Jacobian of f at x: column j = (f(x + h e_j) - f(x - h e_j)) / (2h).
/// Truncation error is O(h² f'''), round-off O(eps |f| / h); h = 1e-6 balances both for O(1) inputs
/// (error about 1e-10 relative), which is why callers compare at tolerances around 1e-6.
Eigen::MatrixXd finite_difference_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                           const Eigen::VectorXd& x, double h = 1e-6);

/// Central-difference gradient of a scalar function.
Eigen::VectorXd finite_difference_gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                           const Eigen::VectorXd& x, double h = 1e-6);

/// Second-difference Hessian of a scalar function at x: H_jk = [f(x + h e_j + h e_k) − f(x + h e_j − h e_k)
/// − f(x − h e_j + h e_k) + f(x − h e_j − h e_k)] / (4h²), needing f only. Truncation is O(h² f⁗), round-off
/// O(eps |f| / h²); h = 1e-4 balances both for O(1) inputs (error about 1e-8 relative per entry).
Eigen::MatrixXd finite_difference_hessian(const std::function<double(const Eigen::VectorXd&)>& f,
                                          const Eigen::VectorXd& x, double h = 1e-4);

/// Relative difference |a - b| / max(|a|, |b|, floor), for comparing analytic and numeric derivatives.
double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor = 1e-8);

} // namespace framesim::testing
