#include "framesim/energy/mass_matrix.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/energy/block_pattern.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/kinematics/monomial_basis.hpp"

namespace framesim::energy {

namespace {

/// True when points p and p − 1 have the same frames in the same order.
bool same_frames(const kinematics::LinearMap& map, std::size_t p) {
  const int k = map.influence_count(p);
  if (p == 0 || map.influence_count(p - 1) != k)
    return false;
  return std::equal(map.frames(p), map.frames(p) + k, map.frames(p - 1));
}

/// The consistent mass matrix Σ_p m_p J_pᵀ J_p from its Kronecker structure (as energy/hessian_blocks.hpp does for
/// the Hessian): x(p) depends on frame a through D_a φ_a (φ_a: 1 + M coefficients), so row r of J_a holds φ_a at
/// DOFs r and 3 + M r + j, and J_aᵀ J_c = the (1+M)² moment S_ac = φ_a φ_cᵀ placed once per coordinate r. The
/// moments are summed over runs of consecutive points with the same frames (neighbouring voxels mostly share them)
/// and added to the blocks once per run: no dense 3n products, no pattern lookup per point.
template <int M>
Eigen::SparseMatrix<double> consistent_mass(const kinematics::LinearMap& map, std::span<const double> masses) {
  constexpr int R = 1 + M;
  constexpr int n = 3 + 3 * M;
  constexpr std::size_t n2 = static_cast<std::size_t>(n) * n;
  using Moment = Eigen::Matrix<double, R, R>;
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (std::size_t p = 0; p < map.point_count(); ++p)
    if (!same_frames(map, p))
      for (int a = 0; a < map.influence_count(p); ++a)
        for (int b = a + 1; b < map.influence_count(p); ++b)
          pairs.emplace_back(map.frame(p, a), map.frame(p, b));
  const BlockPattern pattern(map.frame_count(), n, pairs);
  std::vector<double> values(pattern.value_count(), 0.0);
  std::vector<Moment> S; // k² moments of the current run, slot a row, slot c column, at a·k + c
  const auto dof = [](int r, int alpha) { return alpha == 0 ? r : 3 + M * r + alpha - 1; };
  const auto flush = [&](std::size_t p) { // adds the run ending before point p, whose frames are those of p − 1
    const int k = map.influence_count(p - 1);
    const std::int32_t* frames = map.frames(p - 1);
    for (int a = 0; a < k; ++a)
      for (int c = 0; c < k; ++c) {
        if (frames[a] > frames[c])
          continue; // upper blocks only; mirrored below
        const Moment& Sac = S[static_cast<std::size_t>(a * k + c)];
        double* block = values.data() + static_cast<std::size_t>(pattern.block(frames[a], frames[c])) * n2;
        for (int r = 0; r < 3; ++r)
          for (int beta = 0; beta < R; ++beta)
            for (int alpha = 0; alpha < R; ++alpha)
              block[dof(r, alpha) + n * dof(r, beta)] += Sac(alpha, beta); // column-major n × n
      }
  };
  for (std::size_t p = 0; p < map.point_count(); ++p) {
    const int k = map.influence_count(p);
    if (!same_frames(map, p)) {
      if (p > 0)
        flush(p);
      S.assign(static_cast<std::size_t>(k) * static_cast<std::size_t>(k), Moment::Zero());
    }
    for (int a = 0; a < k; ++a) {
      const Eigen::Map<const Eigen::Matrix<double, R, 1>> phi_a(map.point_coefficients(p, a));
      for (int c = 0; c < k; ++c) {
        const Eigen::Map<const Eigen::Matrix<double, R, 1>> phi_c(map.point_coefficients(p, c));
        S[static_cast<std::size_t>(a * k + c)].noalias() += masses[p] * phi_a * phi_c.transpose();
      }
    }
  }
  if (map.point_count() > 0)
    flush(map.point_count());
  pattern.mirror_upper(values);
  return pattern.assemble(values);
}

} // namespace

Eigen::SparseMatrix<double> mass_matrix(const kinematics::LinearMap& map, std::span<const double> masses,
                                        MassLumping lumping) {
  FRAMESIM_CHECK(masses.size() == map.point_count(), "{} masses for {} points", masses.size(), map.point_count());
  if (lumping == MassLumping::CONSISTENT)
    return kinematics::with_basis(map.frame_type(),
                                  [&]<class Basis>(Basis) { return consistent_mass<Basis::MONOMIALS>(map, masses); });
  const int n = kinematics::dof_count(map.frame_type());
  const std::size_t n2 = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  const BlockPattern pattern(map.frame_count(), n, std::span<const std::pair<std::int32_t, std::int32_t>>{});
  std::vector<double> values(pattern.value_count(), 0.0);
  std::vector<kinematics::PointBlock> J;
  for (std::size_t p = 0; p < map.point_count(); ++p) {
    const int k = map.influence_count(p);
    J.resize(static_cast<std::size_t>(k));
    for (int a = 0; a < k; ++a)
      J[static_cast<std::size_t>(a)] = map.point_block(p, a);
    for (int a = 0; a < k; ++a) {
      const kinematics::PointBlock& Ja = J[static_cast<std::size_t>(a)];
      // BLOCK lumping: J_a = w_a J̄_a, and w_a = J_a(0, 0) (the translation part is w_a I₃).
      const double wa = Ja(0, 0);
      if (wa <= 0.0)
        continue;
      const std::int64_t b = pattern.block(map.frame(p, a), map.frame(p, a));
      Eigen::Map<Eigen::MatrixXd>(values.data() + static_cast<std::size_t>(b) * n2, n, n).noalias() +=
          (masses[p] / wa) * Ja.transpose() * Ja;
    }
  }
  return pattern.assemble(values);
}

MassPoints mass_points(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf) {
  FRAMESIM_CHECK(material.grid.dims == sf.grid.dims && material.grid.spacing == sf.grid.spacing &&
                     material.grid.origin == sf.grid.origin,
                 "material and shape functions have different grids");
  MassPoints out;
  const double volume = material.grid.voxel_volume();
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    if (!material.inside[u])
      continue;
    kinematics::PointInfluences p{material.grid.centre(v), sf.at(v)};
    FRAMESIM_CHECK(!p.influences.empty(), "inside voxel {} has no influence", v);
    out.points.push_back(std::move(p));
    out.masses.push_back(material.density[u] * volume);
    out.volumes.push_back(volume);
    out.voxels.push_back(v);
  }
  return out;
}

} // namespace framesim::energy
