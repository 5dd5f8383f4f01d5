#include "framesim/energy/mass_matrix.hpp"

#include <utility>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/energy/block_pattern.hpp"

namespace framesim::energy {

Eigen::SparseMatrix<double> mass_matrix(const kinematics::LinearMap& map, std::span<const double> masses,
                                        MassLumping lumping) {
  FRAMESIM_CHECK(masses.size() == map.point_count(), "{} masses for {} points", masses.size(), map.point_count());
  const int n = kinematics::dof_count(map.frame_type());
  const std::size_t n2 = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  if (lumping == MassLumping::CONSISTENT)
    for (std::size_t p = 0; p < map.point_count(); ++p)
      for (int a = 0; a < map.influence_count(p); ++a)
        for (int b = a + 1; b < map.influence_count(p); ++b)
          pairs.emplace_back(map.frame(p, a), map.frame(p, b));
  const BlockPattern pattern(map.frame_count(), n, pairs);
  std::vector<double> values(pattern.value_count(), 0.0);
  std::vector<kinematics::PointBlock> J;
  std::vector<double> w;
  for (std::size_t p = 0; p < map.point_count(); ++p) {
    const int k = map.influence_count(p);
    J.resize(static_cast<std::size_t>(k));
    for (int a = 0; a < k; ++a)
      J[static_cast<std::size_t>(a)] = map.point_block(p, a);
    for (int a = 0; a < k; ++a) {
      const kinematics::PointBlock& Ja = J[static_cast<std::size_t>(a)];
      if (lumping == MassLumping::BLOCK) {
        // J_a = w_a J̄_a, and w_a = J_a(0, 0) (the translation part is w_a I₃).
        const double wa = Ja(0, 0);
        if (wa <= 0.0)
          continue;
        const std::int64_t b = pattern.block(map.frame(p, a), map.frame(p, a));
        Eigen::Map<Eigen::MatrixXd>(values.data() + static_cast<std::size_t>(b) * n2, n, n).noalias() +=
            (masses[p] / wa) * Ja.transpose() * Ja;
        continue;
      }
      for (int c = 0; c < k; ++c) {
        const std::int64_t b = pattern.block(map.frame(p, a), map.frame(p, c));
        Eigen::Map<Eigen::MatrixXd>(values.data() + static_cast<std::size_t>(b) * n2, n, n).noalias() +=
            masses[p] * Ja.transpose() * J[static_cast<std::size_t>(c)];
      }
    }
  }
  return pattern.assemble(values);
}

} // namespace framesim::energy
