#include "framesim/quadrature/region_fit.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "framesim/core/error.hpp"
#include "framesim/shape_functions/normalization.hpp"

namespace framesim::quadrature {

namespace {

// Coordinates are normalised to [-1, 1] per axis, so a spanned direction has a variance of order 1 (at least
// ~1/N² for N voxels); 1e-10 only rejects directions the voxel centres do not span at all.
constexpr double SPAN_TOLERANCE = 1e-10;
// Relative smallest eigenvalue of the normalised quadratic Gram matrix below which the quadratic is undetermined.
constexpr double QUADRATIC_CONDITION = 1e-9;
// Partition-of-unity check on a quadratic fit (SOFA uses 1e-2; ours is exact up to the Gram matrix's round-off).
constexpr double PARTITION_TOLERANCE = 1e-8;

constexpr int QUADRATIC_TERMS = 10;

// 1, x, y, z, x², y², z², xy, yz, xz
Eigen::Matrix<double, QUADRATIC_TERMS, 1> quadratic_basis(const Eigen::Vector3d& x) {
  Eigen::Matrix<double, QUADRATIC_TERMS, 1> q;
  q << 1.0, x.x(), x.y(), x.z(), x.x() * x.x(), x.y() * x.y(), x.z() * x.z(), x.x() * x.y(), x.y() * x.z(),
      x.x() * x.z();
  return q;
}

// Quadratic fit in normalised coordinates; returns false when the region does not determine it.
bool quadratic_fit(const Eigen::MatrixXd& X, const Eigen::MatrixXd& W, Eigen::MatrixXd& C) {
  const Eigen::Index n = X.rows();
  if (n < QUADRATIC_TERMS)
    return false;
  Eigen::Matrix<double, QUADRATIC_TERMS, QUADRATIC_TERMS> G =
      Eigen::Matrix<double, QUADRATIC_TERMS, QUADRATIC_TERMS>::Zero();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(QUADRATIC_TERMS, W.cols());
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Matrix<double, QUADRATIC_TERMS, 1> q = quadratic_basis(X.row(v).transpose());
    G.noalias() += q * q.transpose();
    B.noalias() += q * W.row(v);
  }
  G /= static_cast<double>(n);
  B /= static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, QUADRATIC_TERMS, QUADRATIC_TERMS>> eig(
      G, Eigen::EigenvaluesOnly);
  const auto& lambda = eig.eigenvalues(); // increasing
  if (!(lambda[0] > QUADRATIC_CONDITION * lambda[QUADRATIC_TERMS - 1]))
    return false;
  C = G.ldlt().solve(B);
  const Eigen::VectorXd sums = C.rowwise().sum();
  if (std::abs(sums[0] - 1.0) > PARTITION_TOLERANCE ||
      sums.tail(QUADRATIC_TERMS - 1).cwiseAbs().maxCoeff() > PARTITION_TOLERANCE)
    return false;
  return (C.row(0).array() >= 0.0).all();
}

} // namespace

RegionFit fit_region(const shape_functions::ShapeFunctions& sf, std::span<const std::int64_t> voxels,
                     const Eigen::Vector3d& centroid, int max_order) {
  FRAMESIM_CHECK(!voxels.empty(), "fit_region: empty region");
  FRAMESIM_CHECK(max_order == 1 || max_order == 2, "fit_region: max_order = {}", max_order);
  const geometry::VoxelGrid& grid = sf.grid;
  const Eigen::Vector3d h = grid.spacing;
  const auto n = static_cast<Eigen::Index>(voxels.size());

  // The region's frames: the union of the voxels' influence sets, sorted.
  std::vector<std::int32_t> frames;
  for (std::int64_t v : voxels)
    for (int s = 0, k = sf.count(v); s < k; ++s)
      frames.push_back(sf.frames[sf.slot(v, s)]);
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  FRAMESIM_CHECK(!frames.empty(), "fit_region: no frame influences the region of {} voxels", voxels.size());
  const auto f_count = static_cast<Eigen::Index>(frames.size());

  // Voxel data: weights (N × F), mean stored gradients and Hessians per frame, offsets from the centroid.
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, f_count);
  Eigen::MatrixXd mean_gradient = Eigen::MatrixXd::Zero(3, f_count);
  std::vector<Eigen::Matrix3d> mean_hessian(frames.size(), Eigen::Matrix3d::Zero());
  Eigen::MatrixXd X(n, 3);
  Eigen::Vector3d half_extent = Eigen::Vector3d::Zero();
  for (Eigen::Index r = 0; r < n; ++r) {
    const std::int64_t v = voxels[static_cast<std::size_t>(r)];
    const Eigen::Vector3d d = grid.centre(v) - centroid;
    X.row(r) = d.transpose();
    half_extent = half_extent.cwiseMax(d.cwiseAbs());
    for (int s = 0, k = sf.count(v); s < k; ++s) {
      const std::size_t slot = sf.slot(v, s);
      const auto c =
          static_cast<Eigen::Index>(std::lower_bound(frames.begin(), frames.end(), sf.frames[slot]) - frames.begin());
      W(r, c) = sf.weights[slot];
      mean_gradient.col(c) += sf.gradients[slot];
      if (sf.has_hessians)
        mean_hessian[static_cast<std::size_t>(c)] += sf.hessians[slot];
    }
  }
  mean_gradient /= static_cast<double>(n);
  for (auto& H : mean_hessian)
    H /= static_cast<double>(n);

  // Normalised coordinates x̂ = S⁻¹ d, S = diag(scale): a direction of the region spans [-1, 1].
  const Eigen::Vector3d scale = half_extent.cwiseMax(0.5 * h);
  X = X * scale.cwiseInverse().asDiagonal();

  // Affine fit about the centroid: Σ x̂ = 0, so the constant is the mean and the slope solves the covariance.
  const Eigen::RowVectorXd mean_weight = W.colwise().mean();
  const Eigen::Matrix3d D = X.transpose() * X / static_cast<double>(n);
  const Eigen::MatrixXd B = X.transpose() * W / static_cast<double>(n); // 3 × F
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(D);
  Eigen::MatrixXd slope = Eigen::MatrixXd::Zero(3, f_count); // normalised: ĝ = S ∇w
  Eigen::Matrix3d unspanned = Eigen::Matrix3d::Zero();
  int spanned = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = eig.eigenvectors().col(i);
    if (eig.eigenvalues()[i] > SPAN_TOLERANCE) {
      slope += e * (e.transpose() * B) / eig.eigenvalues()[i];
      ++spanned;
    } else {
      unspanned += e * e.transpose();
    }
  }
  const Eigen::MatrixXd residual = W - Eigen::VectorXd::Ones(n) * mean_weight - X * slope;

  RegionFit fit;
  fit.linear_error = residual.squaredNorm() * grid.voxel_volume();
  fit.influences.resize(frames.size());
  const Eigen::Matrix3d S = scale.asDiagonal();
  const Eigen::Matrix3d S_inv = scale.cwiseInverse().asDiagonal();

  Eigen::MatrixXd C;
  if (max_order == 2 && spanned == 3 && quadratic_fit(X, W, C)) {
    fit.order = 2;
    for (Eigen::Index c = 0; c < f_count; ++c) {
      shape_functions::Influence& f = fit.influences[static_cast<std::size_t>(c)];
      f.frame = frames[static_cast<std::size_t>(c)];
      f.weight = C(0, c);
      f.gradient = S_inv * C.block<3, 1>(1, c);
      Eigen::Matrix3d H;
      H << 2.0 * C(4, c), C(7, c), C(9, c), C(7, c), 2.0 * C(5, c), C(8, c), C(9, c), C(8, c), 2.0 * C(6, c);
      f.hessian = S_inv * H * S_inv;
    }
  } else {
    fit.order = spanned > 0 ? 1 : 0;
    for (Eigen::Index c = 0; c < f_count; ++c) {
      shape_functions::Influence& f = fit.influences[static_cast<std::size_t>(c)];
      f.frame = frames[static_cast<std::size_t>(c)];
      f.weight = mean_weight[c];
      f.gradient = S_inv * (slope.col(c) + unspanned * (S * mean_gradient.col(c)));
      f.hessian = mean_hessian[static_cast<std::size_t>(c)];
    }
  }

  double sum = 0.0;
  for (const shape_functions::Influence& f : fit.influences)
    sum += f.weight;
  FRAMESIM_CHECK(sum > 0.0, "fit_region: fitted weights sum to {}", sum);
  for (shape_functions::Influence& f : fit.influences)
    f.weight /= sum;
  shape_functions::enforce_derivative_partition(fit.influences, true);
  std::stable_sort(
      fit.influences.begin(), fit.influences.end(),
      [](const shape_functions::Influence& a, const shape_functions::Influence& b) { return a.weight > b.weight; });
  return fit;
}

} // namespace framesim::quadrature
