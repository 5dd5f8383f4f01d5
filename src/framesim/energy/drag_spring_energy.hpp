#pragma once
/// A zero-length spring pulling one material point towards a target (the viewer's mouse drag).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/core/error.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/kinematics/dqs_map.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/kinematics/point_influences.hpp"

namespace framesim::energy {

/// E(q) = ½ k |x(p; q) − target|². Gradient k J_xᵀ (x − target), Hessian k J_xᵀ J_x (constant; one block per
/// pair of frames influencing p). `frame_rest_positions`: #frames c_i, metres; `point`: the grabbed material point;
/// `stiffness`: k >= 0, N/m. The target starts at the rest position of `point` (zero force at rest).
///
/// With `dqs_rigid` (#frames flags of the frames dual-quaternion skinning blends) and a point that
/// kinematics::DqsMap::blends(), x is the blended position: the gradient is exact with J_x(q) at q and the Hessian
/// k J_x(q)ᵀ J_x(q) is Gauss–Newton (the term k (x − target)·∂²x/∂q² is dropped), on dense blocks of the point's
/// frames (the rigid frames' Jacobians reach their whole linear block).
class DragSpringEnergy final : public EnergyTerm {
public:
  DragSpringEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                   const kinematics::PointInfluences& point, double stiffness,
                   std::span<const std::uint8_t> dqs_rigid = {});

  [[nodiscard]] Eigen::Index dof_count() const override { return m_map.dof_count(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override {
    return m_dqs ? dqs_hessian(q) : m_hessian;
  }
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent /*tangent*/, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override {
    add_matrix_values(m_dqs ? dqs_hessian(q) : m_hessian, weight, slots, values);
  }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  [[nodiscard]] bool hessian_products() const override { return true; }
  void add_hessian_times(const Eigen::VectorXd& q, solve::Tangent /*tangent*/, double weight, const Eigen::VectorXd& v,
                         Eigen::VectorXd& out) const override {
    add_matrix_times(m_dqs ? dqs_hessian(q) : m_hessian, weight, v, out);
  }

  /// Current position x(p; q) of the grabbed point, metres.
  [[nodiscard]] Eigen::Vector3d point(const Eigen::VectorXd& q) const {
    return m_dqs ? m_dqs->points(q)[0] : m_map.points(q)[0];
  }
  void set_target(const Eigen::Vector3d& target) { m_target = target; }
  [[nodiscard]] const Eigen::Vector3d& target() const { return m_target; }
  void set_stiffness(double stiffness);
  [[nodiscard]] double stiffness() const { return m_stiffness; }

private:
  /// J_x(q) of the blended point, 3 × dof_count() dense.
  [[nodiscard]] Eigen::MatrixXd dqs_jacobian(const Eigen::VectorXd& q) const;
  /// k J_x(q)ᵀ J_x(q) on m_dqs_pattern.
  [[nodiscard]] Eigen::SparseMatrix<double> dqs_hessian(const Eigen::VectorXd& q) const;

  kinematics::LinearMap m_map;
  std::optional<kinematics::DqsMap> m_dqs; ///< the point, when dual-quaternion skinning moves it
  std::vector<Eigen::Index> m_dqs_dofs;    ///< the DOFs of its frames, sorted
  double m_stiffness = 0.0;
  Eigen::Vector3d m_target;
  Eigen::SparseMatrix<double> m_jacobian_gram; ///< J_xᵀ J_x
  Eigen::SparseMatrix<double> m_hessian;       ///< k J_xᵀ J_x
};

} // namespace framesim::energy
