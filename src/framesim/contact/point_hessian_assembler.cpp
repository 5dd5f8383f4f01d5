#include "framesim/contact/point_hessian_assembler.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/monomial_basis.hpp"

namespace framesim::contact {

namespace {

/// (K J_b)(r, DOF of D_g(s, m)) += K(r, s) φ_m into a 3 × n column-major block: DOF s for m = 0 (translation),
/// 3 + M s + m − 1 for Q(s, m − 1) (kinematics/jacobian_blocks.hpp).
template <int M>
void add_row_block(const Eigen::Matrix3d& K, const double* phi, double* values) {
  for (int s = 0; s < 3; ++s)
    for (int m = 0; m <= M; ++m) {
      const int dof = m == 0 ? s : 3 + M * s + m - 1;
      double* column = values + 3 * dof;
      for (int r = 0; r < 3; ++r)
        column[r] += K(r, s) * phi[m];
    }
}

/// (J_aᵀ K J)(DOF of D_f(r, i), c) += φ_i (K J)(r, c) into an n × n column-major block.
template <int M>
void add_frame_block(const double* phi, const double* kj_block, double* target) {
  constexpr int n = 3 * (1 + M);
  for (int c = 0; c < n; ++c) {
    double* column = target + c * n;
    const double* kj = kj_block + 3 * c;
    for (int r = 0; r < 3; ++r) {
      column[r] += phi[0] * kj[r];
      for (int i = 1; i <= M; ++i)
        column[3 + M * r + i - 1] += phi[i] * kj[r];
    }
  }
}

} // namespace

PointHessianAssembler::PointHessianAssembler(std::vector<const kinematics::LinearMap*> maps,
                                             std::vector<std::int32_t> frame_offsets)
    : m_maps(std::move(maps)), m_frame_offsets(std::move(frame_offsets)) {
  FRAMESIM_CHECK(m_maps.size() == m_frame_offsets.size(), "{} point maps for {} frame offsets", m_maps.size(),
                 m_frame_offsets.size());
  for (std::size_t b = 0; b < m_maps.size(); ++b) {
    FRAMESIM_CHECK(m_maps[b] != nullptr, "point map of body {} is missing", b);
    FRAMESIM_CHECK(m_maps[b]->frame_type() == m_maps.front()->frame_type(),
                   "body {} has another frame type than body 0", b);
    m_point_offsets.push_back(m_point_offsets.back() + m_maps[b]->point_count());
  }
  if (!m_maps.empty()) {
    m_monomials = kinematics::monomial_count(m_maps.front()->frame_type());
    m_frame_dofs = kinematics::dof_count(m_maps.front()->frame_type());
  }
  m_row.assign(m_point_offsets.back(), -1);
}

void PointHessianAssembler::clear() {
  for (const std::size_t point : m_used)
    m_row[point] = -1;
  m_used.clear();
  m_used_points.clear();
  m_contributions.clear();
}

std::size_t PointHessianAssembler::row_of(int body, std::size_t point) {
  FRAMESIM_DCHECK(body >= 0 && static_cast<std::size_t>(body) < m_maps.size(), "body {} out of range", body);
  const std::size_t global = m_point_offsets[static_cast<std::size_t>(body)] + point;
  FRAMESIM_DCHECK(global < m_point_offsets[static_cast<std::size_t>(body) + 1], "point {} of body {} out of range",
                  point, body);
  if (m_row[global] < 0) {
    m_row[global] = static_cast<std::int32_t>(m_used.size());
    m_used.push_back(global);
    m_used_points.emplace_back(body, point);
  }
  return static_cast<std::size_t>(m_row[global]);
}

void PointHessianAssembler::add(int body_a, std::size_t point_a, int body_b, std::size_t point_b,
                                const Eigen::Matrix3d& K) {
  FRAMESIM_DCHECK(body_b >= 0 && static_cast<std::size_t>(body_b) < m_maps.size() &&
                      point_b < m_maps[static_cast<std::size_t>(body_b)]->point_count(),
                  "point {} of body {} out of range", point_b, body_b);
  m_contributions.push_back({row_of(body_a, point_a), body_b, point_b, K});
}

void PointHessianAssembler::add_to(const energy::BlockPattern& pattern, std::span<double> blocks) {
  const int n = m_frame_dofs;
  FRAMESIM_CHECK(m_used.empty() || pattern.block_size() == n, "pattern blocks of {} DOFs for frames of {}",
                 pattern.block_size(), n);
  FRAMESIM_CHECK(blocks.size() == pattern.value_count(), "{} block values for a pattern of {}", blocks.size(),
                 pattern.value_count());
  if (m_used.empty())
    return;
  const auto n2 = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  const auto n3 = static_cast<std::size_t>(3 * n);
  const kinematics::FrameType type = m_maps.front()->frame_type();
  const std::size_t rows = m_used.size();

  // Stage 1, K J, in parallel over rows: the contributions grouped by row (stable: each row sums in add() order).
  m_row_start.assign(rows + 1, 0);
  for (const Contribution& c : m_contributions)
    ++m_row_start[c.row + 1];
  for (std::size_t r = 0; r < rows; ++r)
    m_row_start[r + 1] += m_row_start[r];
  m_order.resize(m_contributions.size());
  {
    std::vector<std::size_t> next(m_row_start.begin(), m_row_start.end() - 1);
    for (std::size_t k = 0; k < m_contributions.size(); ++k)
      m_order[next[m_contributions[k].row]++] = k;
  }
  if (m_entries.size() < rows)
    m_entries.resize(rows);
  if (m_values.size() < rows)
    m_values.resize(rows);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 8), [&](const auto& range) {
    for (std::size_t row = range.begin(); row != range.end(); ++row) {
      std::vector<Entry>& entries = m_entries[row];
      std::vector<double>& values = m_values[row];
      entries.clear();
      values.clear();
      for (std::size_t i = m_row_start[row]; i < m_row_start[row + 1]; ++i) {
        const Contribution& c = m_contributions[m_order[i]];
        const kinematics::LinearMap& map = *m_maps[static_cast<std::size_t>(c.body)];
        for (int t = 0; t < map.influence_count(c.point); ++t) {
          const std::int32_t frame = m_frame_offsets[static_cast<std::size_t>(c.body)] + map.frame(c.point, t);
          auto it = std::find_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.frame == frame; });
          if (it == entries.end()) {
            entries.push_back({frame, values.size()});
            values.resize(values.size() + n3, 0.0);
            it = entries.end() - 1;
          }
          const double* phi = map.point_coefficients(c.point, t);
          double* target = values.data() + it->values;
          kinematics::with_basis(type, [&]<class Basis>(Basis) { add_row_block<Basis::MONOMIALS>(c.K, phi, target); });
        }
      }
    }
  });

  // Stage 2, Jᵀ (K J), in parallel over the column frame g: each task writes only blocks (·, g), in a fixed order.
  m_by_frame.resize(static_cast<std::size_t>(pattern.frame_count()));
  for (auto& list : m_by_frame)
    list.clear();
  for (std::size_t row = 0; row < rows; ++row)
    for (const Entry& e : m_entries[row]) {
      FRAMESIM_CHECK(e.frame >= 0 && e.frame < pattern.frame_count(), "frame {} outside a pattern of {}", e.frame,
                     pattern.frame_count());
      m_by_frame[static_cast<std::size_t>(e.frame)].emplace_back(row, e.values);
    }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_by_frame.size(), 1), [&](const auto& range) {
    for (std::size_t g = range.begin(); g != range.end(); ++g)
      for (const auto& [row, offset] : m_by_frame[g]) {
        const auto [body, point] = m_used_points[row];
        const kinematics::LinearMap& map = *m_maps[static_cast<std::size_t>(body)];
        const double* values = m_values[row].data() + offset;
        for (int s = 0; s < map.influence_count(point); ++s) {
          const std::int32_t frame = m_frame_offsets[static_cast<std::size_t>(body)] + map.frame(point, s);
          const std::int64_t block = pattern.block(frame, static_cast<std::int32_t>(g));
          FRAMESIM_CHECK(block >= 0, "frames {} and {} are not coupled in the contact pattern", frame, g);
          double* target = blocks.data() + static_cast<std::size_t>(block) * n2;
          const double* phi = map.point_coefficients(point, s);
          kinematics::with_basis(type,
                                 [&]<class Basis>(Basis) { add_frame_block<Basis::MONOMIALS>(phi, values, target); });
        }
      }
  });
}

} // namespace framesim::contact
