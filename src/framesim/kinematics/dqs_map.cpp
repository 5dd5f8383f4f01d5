#include "framesim/kinematics/dqs_map.hpp"

#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/dual_quaternion.hpp"
#include "framesim/kinematics/rotation_derivatives.hpp"

namespace framesim::kinematics {

namespace {

constexpr std::size_t GRAIN = 64;

bool is_rigid(std::int32_t frame, std::span<const std::uint8_t> rigid) {
  return frame >= 0 && static_cast<std::size_t>(frame) < rigid.size() && rigid[static_cast<std::size_t>(frame)] != 0;
}

/// vee(skew(X)) = ½ (X₂₁ − X₁₂, X₀₂ − X₂₀, X₁₀ − X₀₁).
Eigen::Vector3d skew_vector(const Eigen::Matrix3d& X) {
  return 0.5 * Eigen::Vector3d(X(2, 1) - X(1, 2), X(0, 2) - X(2, 0), X(1, 0) - X(0, 1));
}

} // namespace

Eigen::Matrix<double, 6, Eigen::Dynamic> rigid_tangent_projection(FrameType type, const Eigen::Matrix3d& R) {
  FRAMESIM_CHECK(type == FrameType::AFFINE || type == FrameType::QUADRATIC, "rigid frames of type {}",
                 frame_type_name(type));
  const int M = monomial_count(type);
  Eigen::Matrix<double, 6, Eigen::Dynamic> P = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, dof_count(type));
  P.topLeftCorner<3, 3>().setIdentity();
  // Q(r, j) sits at DOF 3 + M r + j (frame_matrix.hpp); its linear block is j < 3.
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < 3; ++j) {
      Eigen::Matrix3d dA = Eigen::Matrix3d::Zero();
      dA(r, j) = 1.0;
      P.block<3, 1>(3, 3 + M * r + j) = skew_vector(dA * R.transpose());
    }
  return P;
}

bool DqsMap::blended(const shape_functions::Influence& influence, std::span<const std::uint8_t> rigid) {
  return is_rigid(influence.frame, rigid) && influence.weight > 0.0;
}

bool DqsMap::blends(const PointInfluences& point, std::span<const std::uint8_t> rigid) {
  int count = 0;
  for (const shape_functions::Influence& influence : point.influences)
    count += blended(influence, rigid) ? 1 : 0;
  return count >= 2;
}

DqsMap::DqsMap(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
               std::span<const std::uint8_t> rigid, std::span<const PointInfluences> points)
    : m_type(type), m_rest_centres(frame_rest_positions.begin(), frame_rest_positions.end()),
      m_rigid(rigid.begin(), rigid.end()) {
  FRAMESIM_CHECK(type == FrameType::AFFINE || type == FrameType::QUADRATIC, "dual-quaternion blending of {} frames",
                 frame_type_name(type));
  FRAMESIM_CHECK(m_rigid.size() == m_rest_centres.size(), "{} rigid flags for {} frames", m_rigid.size(),
                 m_rest_centres.size());
  std::vector<PointInfluences> deformable(points.size());
  m_rigid_parts.resize(points.size());
  m_frames.resize(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    m_rigid_parts[p].rest_position = points[p].rest_position;
    deformable[p].rest_position = points[p].rest_position;
    for (const shape_functions::Influence& influence : points[p].influences) {
      if (influence.frame < 0)
        continue;
      FRAMESIM_CHECK(influence.frame < frame_count(), "point {} names frame {} of {}", p, influence.frame,
                     frame_count());
      (blended(influence, m_rigid) ? m_rigid_parts[p] : deformable[p]).influences.push_back(influence);
    }
    for (const shape_functions::Influence& influence : m_rigid_parts[p].influences)
      m_frames[p].push_back(influence.frame);
    for (const shape_functions::Influence& influence : deformable[p].influences)
      m_frames[p].push_back(influence.frame);
  }
  m_deformable = LinearMap(type, frame_rest_positions, deformable, MapOrder::DEFORMATION_GRADIENT);
}

Eigen::Index DqsMap::dof_count() const {
  return static_cast<Eigen::Index>(m_rest_centres.size()) * kinematics::dof_count(m_type);
}

std::vector<RigidTransform> DqsMap::rigid_states(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == dof_count(), "{} DOFs for a map of {}", q.size(), dof_count());
  const int N = kinematics::dof_count(m_type);
  const int M = monomial_count(m_type);
  std::vector<RigidTransform> states(m_rest_centres.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (m_rigid[i] == 0) {
      states[i] = RigidTransform::rest(m_rest_centres[i]);
      continue;
    }
    const double* qi = q.data() + static_cast<Eigen::Index>(i) * N;
    Eigen::Matrix3d A;
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 3; ++j)
        A(r, j) = qi[3 + M * r + j];
    states[i] = RigidTransform(Eigen::Vector3d(qi[0], qi[1], qi[2]), Eigen::Quaterniond(nearest_rotation(A)));
  }
  return states;
}

void DqsMap::evaluate(std::size_t point, std::span<const RigidTransform> states, const Eigen::VectorXd& q,
                      bool jacobians, Evaluation& out) const {
  const int N = kinematics::dof_count(m_type);
  const int rigid = static_cast<int>(m_rigid_parts[point].influences.size());
  std::optional<DualQuaternionSkinning> dqs;
  if (rigid > 0) {
    dqs.emplace(states, m_rest_centres, m_rigid_parts[point]);
    out.x = dqs->point();
    out.F = dqs->deformation_gradient();
  } else {
    out.x.setZero();
    out.F.setZero();
  }
  const int deformable = m_deformable.influence_count(point);
  if (jacobians) {
    out.point_blocks.resize(static_cast<std::size_t>(rigid + deformable));
    out.gradient_blocks.resize(out.point_blocks.size());
  }
  for (int s = 0; s < rigid; ++s) {
    if (!jacobians)
      break;
    const RigidTransform& state = states[static_cast<std::size_t>(dqs->frame(s))];
    const Eigen::Matrix<double, 6, Eigen::Dynamic> P = rigid_tangent_projection(m_type, state.rotation_matrix());
    out.point_blocks[static_cast<std::size_t>(s)] = dqs->point_jacobian(s) * P;
    out.gradient_blocks[static_cast<std::size_t>(s)] = dqs->deformation_gradient_jacobian(s) * P;
  }
  for (int s = 0; s < deformable; ++s) {
    const Eigen::Index offset = static_cast<Eigen::Index>(m_deformable.frame(point, s)) * N;
    const Eigen::VectorXd qi = q.segment(offset, N);
    const PointBlock Jx = m_deformable.point_block(point, s);
    const DeformationGradientBlock JF = m_deformable.deformation_gradient_block(point, s);
    out.x += Jx * qi;
    const Eigen::Matrix<double, 9, 1> f = JF * qi;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out.F(r, c) += f[3 * r + c];
    if (jacobians) {
      out.point_blocks[static_cast<std::size_t>(rigid + s)] = Jx;
      out.gradient_blocks[static_cast<std::size_t>(rigid + s)] = JF;
    }
  }
}

namespace {

/// get(evaluation) at every point of `map` at q, in parallel over points.
template <class T, class Get>
std::vector<T> at_every_point(const DqsMap& map, const Eigen::VectorXd& q, Get get) {
  const std::vector<RigidTransform> states = map.rigid_states(q);
  std::vector<T> out(map.point_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), GRAIN),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      DqsMap::Evaluation e;
                      for (std::size_t p = r.begin(); p != r.end(); ++p) {
                        map.evaluate(p, states, q, false, e);
                        out[p] = get(e);
                      }
                    });
  return out;
}

} // namespace

std::vector<Eigen::Vector3d> DqsMap::points(const Eigen::VectorXd& q) const {
  return at_every_point<Eigen::Vector3d>(*this, q, [](const Evaluation& e) { return e.x; });
}

std::vector<Eigen::Matrix3d> DqsMap::deformation_gradients(const Eigen::VectorXd& q) const {
  return at_every_point<Eigen::Matrix3d>(*this, q, [](const Evaluation& e) { return e.F; });
}

SkinningMap::SkinningMap(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                         std::span<const PointInfluences> points, MapOrder order,
                         std::span<const std::uint8_t> dqs_rigid)
    : m_linear(type, frame_rest_positions, points, order) {
  if (dqs_rigid.empty())
    return;
  std::vector<PointInfluences> blended;
  for (std::size_t p = 0; p < points.size(); ++p)
    if (DqsMap::blends(points[p], dqs_rigid)) {
      m_blended.push_back(p);
      blended.push_back(points[p]);
    }
  if (!m_blended.empty())
    m_dqs = DqsMap(type, frame_rest_positions, dqs_rigid, blended);
}

std::vector<Eigen::Vector3d> SkinningMap::points(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Vector3d> x = m_linear.points(q);
  if (!m_blended.empty()) {
    const std::vector<Eigen::Vector3d> blended = m_dqs.points(q);
    for (std::size_t k = 0; k < m_blended.size(); ++k)
      x[m_blended[k]] = blended[k];
  }
  return x;
}

std::vector<Eigen::Matrix3d> SkinningMap::deformation_gradients(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Matrix3d> F = m_linear.deformation_gradients(q);
  if (!m_blended.empty()) {
    const std::vector<Eigen::Matrix3d> blended = m_dqs.deformation_gradients(q);
    for (std::size_t k = 0; k < m_blended.size(); ++k)
      F[m_blended[k]] = blended[k];
  }
  return F;
}

} // namespace framesim::kinematics
