#include "framesim/quadrature/cubature.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "framesim/core/error.hpp"

namespace framesim::quadrature {

namespace {

std::vector<shape_functions::Influence> shifted_influences(const std::vector<shape_functions::Influence>& influences,
                                                           const Eigen::Vector3d& delta) {
  std::vector<shape_functions::Influence> out = influences;
  for (shape_functions::Influence& i : out) {
    const Eigen::Vector3d hd = i.hessian * delta;
    i.weight += i.gradient.dot(delta) + 0.5 * delta.dot(hd);
    i.gradient += hd;
  }
  return out;
}

} // namespace

std::vector<CubaturePoint> moment_cubature(const Sample& sample, double degenerate_tolerance) {
  const double V = sample.volume;
  FRAMESIM_CHECK(V > 0.0, "moment_cubature: sample volume {} <= 0", V);
  const Eigen::Vector3d c = sample.moments.first / V;
  Eigen::Matrix3d M = sample.moments.second - V * (c * c.transpose());
  M = 0.5 * (M + M.transpose());
  // An axis-aligned M (every voxel, and boxes of voxels) keeps the axes as its eigenvectors, so a voxel's points
  // are its face centres even though its eigenvalues are equal (where any basis would be an eigenbasis).
  Eigen::Vector3d lambda = M.diagonal();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  const double off_diagonal = std::max({std::abs(M(0, 1)), std::abs(M(0, 2)), std::abs(M(1, 2))});
  if (off_diagonal > 1e-14 * M.diagonal().cwiseAbs().maxCoeff()) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
    lambda = eig.eigenvalues();
    axes = eig.eigenvectors();
  }
  const double largest = std::max(lambda.maxCoeff(), 0.0);

  std::vector<Eigen::Vector3d> offsets; // δ_j about p_s
  std::vector<double> volumes;
  double centre_volume = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (lambda[k] <= degenerate_tolerance * largest || lambda[k] <= 0.0) {
      centre_volume += V / 3.0;
      continue;
    }
    const Eigen::Vector3d a = std::sqrt(3.0 * lambda[k] / V) * axes.col(k);
    offsets.push_back(c + a);
    offsets.push_back(c - a);
    volumes.push_back(V / 6.0);
    volumes.push_back(V / 6.0);
  }
  if (centre_volume > 0.0) {
    offsets.push_back(c);
    volumes.push_back(centre_volume);
  }

  // E_j = E + g·(δ_j − c): Σ V_j E_j = E V by construction; Σ V_j E_j (δ_j − c) = M g must equal the E-weighted
  // first moment about the centroid, ∫E (p − p_s) dV − c E V.
  const double E = sample.youngs_modulus;
  const Eigen::Vector3d e_first = sample.youngs_modulus_moments.first - c * (E * V);
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    if (lambda[k] > degenerate_tolerance * largest && lambda[k] > 0.0)
      g += axes.col(k) * (axes.col(k).dot(e_first) / lambda[k]);
  bool positive = true;
  for (const Eigen::Vector3d& d : offsets)
    positive = positive && E + g.dot(d - c) > 0.0;
  if (!positive)
    g.setZero();

  std::vector<CubaturePoint> points(offsets.size());
  for (std::size_t j = 0; j < offsets.size(); ++j) {
    CubaturePoint& p = points[j];
    p.position = sample.position + offsets[j];
    p.volume = volumes[j];
    p.youngs_modulus = E + g.dot(offsets[j] - c);
    p.poisson_ratio = sample.poisson_ratio;
    p.influences = shifted_influences(sample.influences, offsets[j]);
  }
  return points;
}

std::vector<std::uint8_t> cubature_samples(std::span<const Sample> samples, const shape_functions::ShapeFunctions& sf,
                                           std::int64_t min_cell_voxels) {
  std::vector<std::int64_t> cell(static_cast<std::size_t>(sf.frame_count()), 0);
  for (std::int64_t v = 0; v < sf.grid.voxel_count(); ++v) {
    const std::int32_t owner = sf.frames[sf.slot(v, 0)];
    if (owner >= 0)
      ++cell[static_cast<std::size_t>(owner)];
  }
  std::vector<std::uint8_t> out(samples.size(), 1);
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Sample& sample = samples[s];
    if (sample.voxel_count != 1 || sample.influences.empty())
      continue;
    const std::int32_t owner = sample.influences.front().frame;
    if (owner >= 0 && owner < sf.frame_count() && cell[static_cast<std::size_t>(owner)] >= min_cell_voxels)
      out[s] = 0;
  }
  return out;
}

} // namespace framesim::quadrature
