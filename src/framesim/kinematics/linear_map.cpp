#include "framesim/kinematics/linear_map.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/jacobian_blocks.hpp"
#include "framesim/kinematics/local_coefficients.hpp"
#include "framesim/kinematics/monomial_basis.hpp"

namespace framesim::kinematics {

namespace {

/// Copies a fixed-size column-major matrix into flat storage at `out`.
template <class Matrix>
void store(const Matrix& m, double* out) {
  Eigen::Map<Matrix> target(out);
  target = m;
}

template <int M, int K>
Eigen::Matrix<double, 1 + M, K> load(const double* data) {
  return Eigen::Map<const Eigen::Matrix<double, 1 + M, K>>(data);
}

} // namespace

LinearMap::LinearMap(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                     std::span<const PointInfluences> points, MapOrder order)
    : m_type(type), m_order(order), m_frame_count(static_cast<std::int32_t>(frame_rest_positions.size())) {
  m_rest_positions.reserve(points.size());
  m_offsets.reserve(points.size() + 1);
  for (std::size_t p = 0; p < points.size(); ++p) {
    m_rest_positions.push_back(points[p].rest_position);
    const std::size_t first = m_frames.size();
    for (const shape_functions::Influence& influence : points[p].influences) {
      if (influence.frame < 0)
        continue;
      FRAMESIM_CHECK(influence.frame < m_frame_count, "point {} is influenced by frame {}, but there are {} frames", p,
                     influence.frame, m_frame_count);
      FRAMESIM_CHECK(std::find(m_frames.begin() + static_cast<std::ptrdiff_t>(first), m_frames.end(),
                               influence.frame) == m_frames.end(),
                     "point {} lists frame {} twice", p, influence.frame);
      m_frames.push_back(influence.frame);
    }
    m_offsets.push_back(m_frames.size());
  }

  with_basis(type, [&]<class Basis>(Basis) {
    constexpr int R = 1 + Basis::MONOMIALS;
    const std::size_t slots = m_frames.size();
    m_phi.resize(slots * R);
    if (order >= MapOrder::DEFORMATION_GRADIENT)
      m_G.resize(slots * R * 3);
    if (order >= MapOrder::DEFORMATION_GRADIENT_DERIVATIVE)
      m_H.resize(slots * R * 9);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256), [&](const auto& range) {
      for (std::size_t p = range.begin(); p != range.end(); ++p) {
        std::size_t slot = m_offsets[p];
        for (const shape_functions::Influence& influence : points[p].influences) {
          if (influence.frame < 0)
            continue;
          const Eigen::Vector3d u = points[p].rest_position - frame_rest_positions[influence.frame];
          const auto c = local_coefficients<Basis>(influence, u);
          store(c.phi, m_phi.data() + slot * R);
          if (order >= MapOrder::DEFORMATION_GRADIENT)
            store(c.G, m_G.data() + slot * R * 3);
          if (order >= MapOrder::DEFORMATION_GRADIENT_DERIVATIVE)
            store(c.H, m_H.data() + slot * R * 9);
          ++slot;
        }
      }
    });
  });
}

Eigen::Index LinearMap::dof_count() const {
  return static_cast<Eigen::Index>(m_frame_count) * kinematics::dof_count(m_type);
}

const double* LinearMap::coefficients(int K, std::size_t slot) const {
  const std::size_t R = static_cast<std::size_t>(1 + monomial_count(m_type));
  switch (K) {
  case 1:
    return m_phi.data() + slot * R;
  case 3:
    return m_G.data() + slot * R * 3;
  default:
    return m_H.data() + slot * R * 9;
  }
}

void LinearMap::check_order(MapOrder needed, const char* what) const {
  FRAMESIM_CHECK(m_order >= needed, "{} needs a LinearMap built with order {} or higher (it has {})", what,
                 static_cast<int>(needed), static_cast<int>(m_order));
}

PointBlock LinearMap::point_block(std::size_t point, int slot) const {
  FRAMESIM_DCHECK(slot >= 0 && slot < influence_count(point), "slot {} of point {} out of range", slot, point);
  return with_basis(m_type, [&]<class Basis>(Basis) -> PointBlock {
    constexpr int M = Basis::MONOMIALS;
    return point_jacobian_block(load<M, 1>(coefficients(1, m_offsets[point] + slot)));
  });
}

DeformationGradientBlock LinearMap::deformation_gradient_block(std::size_t point, int slot) const {
  check_order(MapOrder::DEFORMATION_GRADIENT, "deformation_gradient_block");
  FRAMESIM_DCHECK(slot >= 0 && slot < influence_count(point), "slot {} of point {} out of range", slot, point);
  return with_basis(m_type, [&]<class Basis>(Basis) -> DeformationGradientBlock {
    constexpr int M = Basis::MONOMIALS;
    return deformation_gradient_jacobian_block(load<M, 3>(coefficients(3, m_offsets[point] + slot)));
  });
}

DeformationGradientDerivativeBlock LinearMap::deformation_gradient_derivative_block(std::size_t point, int slot) const {
  check_order(MapOrder::DEFORMATION_GRADIENT_DERIVATIVE, "deformation_gradient_derivative_block");
  FRAMESIM_DCHECK(slot >= 0 && slot < influence_count(point), "slot {} of point {} out of range", slot, point);
  return with_basis(m_type, [&]<class Basis>(Basis) -> DeformationGradientDerivativeBlock {
    constexpr int M = Basis::MONOMIALS;
    return deformation_gradient_derivative_jacobian_block(load<M, 9>(coefficients(9, m_offsets[point] + slot)));
  });
}

Eigen::VectorXd rest_dofs(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions) {
  const int n = dof_count(type);
  const int m = monomial_count(type);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(frame_rest_positions.size()) * n);
  for (std::size_t i = 0; i < frame_rest_positions.size(); ++i) {
    auto qi = q.segment(static_cast<Eigen::Index>(i) * n, n);
    qi.head<3>() = frame_rest_positions[i];
    for (int r = 0; r < 3 && m > 0; ++r)
      qi[3 + m * r + r] = 1.0; // Q(r, r) = 1: the linear part is the identity
  }
  return q;
}

} // namespace framesim::kinematics
