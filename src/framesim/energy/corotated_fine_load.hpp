#pragma once
/// A dead load on the fine field of the corotated relaxed stiffness: its work through the fluctuation turned with
/// each part (docs/derivations/relaxed-stiffness.md, "Corotation").
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/corotated_parts_energy.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/energy/relaxed_field.hpp"

namespace framesim::energy {

/// E(q) = −fᵀ u(q) for fine nodal forces f (newtons) and the corotated fine field
/// u(q) = Φ Δq + R_p v(R_pᵀ q − q_rest) at the nodes of part p (RelaxedField::rotated_fine_displacement):
///
///     E(q) = −(Φᵀ f)ᵀ Δq − Σ_p (R_pᵀ f_p)ᵀ V (R_pᵀ q − q_rest),
///
/// the part's forces turned into its frame, against its unrotated fluctuation. At small rotations it is the
/// linear relaxed load −(Xᵀ f)ᵀ Δq. The gradient is exact (through R_p's derivative); the Hessian, of the order of
/// the rotation times the fluctuation's share of the load, is left out (an empty pattern).
class CorotatedFineLoad final : public EnergyTerm {
public:
  CorotatedFineLoad(kinematics::FrameType type, Eigen::VectorXd rest, std::shared_ptr<const CorotatedPartsEnergy> parts,
                    const RelaxedField& field, const Eigen::VectorXd& fine_force);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_rest.size(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  /// The Hessian left out (empty) has the zero product.
  [[nodiscard]] bool hessian_products() const override { return true; }
  void add_hessian_times(const Eigen::VectorXd& /*q*/, solve::Tangent /*tangent*/, double /*weight*/,
                         const Eigen::VectorXd& /*v*/, Eigen::VectorXd& /*out*/) const override {}
  /// Xᵀ f: the linear relaxed load's generalised force (its gradient at rest is minus this).
  [[nodiscard]] const Eigen::VectorXd& linear_force() const { return m_linear; }

private:
  kinematics::FrameType m_type;
  Eigen::VectorXd m_rest;
  std::shared_ptr<const CorotatedPartsEnergy> m_parts;
  Eigen::VectorXd m_frames_force;                                 ///< Φᵀ f
  Eigen::VectorXd m_linear;                                       ///< Xᵀ f
  std::vector<std::pair<std::int32_t, Eigen::MatrixXd>> m_turned; ///< RelaxedField::turned_fluctuation_forces
  mutable Eigen::VectorXd m_y, m_z;                               ///< workspaces (dof_count() entries)
  mutable Eigen::Matrix<double, 9, 1> m_s;
};

} // namespace framesim::energy
