/// LinearMap export to Eigen sparse matrices, written straight into compressed row storage.
#include <algorithm>
#include <limits>
#include <numeric>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/kinematics/monomial_basis.hpp"

namespace framesim::kinematics {

namespace {

/// Output Y = D C is 3×K; local row `row` of a point (0..3K−1) holds Y(r, col). K = 1, 3: row = K r + col
/// (x, row-major F). K = 9: row = 9k + 3r + c with col = 3k + c (∂F/∂p_k stacked, each row-major).
template <int K>
std::pair<int, int> row_to_entry(int row) {
  if constexpr (K == 9)
    return {(row % 9) / 3, 3 * (row / 9) + row % 3};
  else
    return {row / K, row % K};
}

/// J with 3K rows per point. Row (r, col) of point p depends on row r of each influencing frame matrix:
/// DOFs i·N + r (value C(0, col)) and i·N + 3 + M r + j (value C(1 + j, col)), listed by increasing frame, so
/// every row has #influences·(1+M) entries, in increasing column order.
template <int M, int K>
SparseRowMatrix assemble(const std::vector<std::size_t>& offsets, const std::vector<std::int32_t>& frames,
                         const double* data, Eigen::Index dofs) {
  constexpr int R = 1 + M;
  constexpr int N = 3 * R;
  const std::size_t count = offsets.size() - 1;
  const std::size_t nnz = frames.size() * static_cast<std::size_t>(3 * K * R);
  FRAMESIM_CHECK(nnz < static_cast<std::size_t>(std::numeric_limits<int>::max()),
                 "{} non-zeros overflow Eigen's int indices", nnz);

  SparseRowMatrix J(static_cast<Eigen::Index>(3 * K * count), dofs);
  J.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = J.outerIndexPtr();
  int* inner = J.innerIndexPtr();
  double* values = J.valuePtr();

  int k = 0;
  Eigen::Index row_index = 0;
  std::vector<std::size_t> order;
  outer[0] = 0;
  for (std::size_t p = 0; p < count; ++p) {
    order.resize(offsets[p + 1] - offsets[p]);
    std::iota(order.begin(), order.end(), offsets[p]);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return frames[a] < frames[b]; });
    for (int row = 0; row < 3 * K; ++row) {
      const auto [r, col] = row_to_entry<K>(row);
      for (const std::size_t s : order) {
        const double* C = data + s * static_cast<std::size_t>(R * K) + static_cast<std::size_t>(col * R);
        const int base = frames[s] * N;
        inner[k] = base + r;
        values[k++] = C[0];
        for (int j = 0; j < M; ++j) {
          inner[k] = base + 3 + M * r + j;
          values[k++] = C[1 + j];
        }
      }
      outer[++row_index] = k;
    }
  }
  return J;
}

} // namespace

SparseRowMatrix LinearMap::point_matrix() const {
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return assemble<Basis::MONOMIALS, 1>(m_offsets, m_frames, m_phi.data(), dof_count());
  });
}

SparseRowMatrix LinearMap::deformation_gradient_matrix() const {
  check_order(MapOrder::DEFORMATION_GRADIENT, "deformation_gradient_matrix");
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return assemble<Basis::MONOMIALS, 3>(m_offsets, m_frames, m_G.data(), dof_count());
  });
}

SparseRowMatrix LinearMap::deformation_gradient_derivative_matrix() const {
  check_order(MapOrder::DEFORMATION_GRADIENT_DERIVATIVE, "deformation_gradient_derivative_matrix");
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return assemble<Basis::MONOMIALS, 9>(m_offsets, m_frames, m_H.data(), dof_count());
  });
}

} // namespace framesim::kinematics
