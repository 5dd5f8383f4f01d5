#pragma once
/// The elastic energy of the samples that dual-quaternion skinning moves: Σ_j V_j ψ_j(F_j(q)) with F_j from
/// kinematics::DqsMap, beside ElasticEnergy, which keeps the samples that DQS and linear blending move alike.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/energy/block_pattern.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/kinematics/dqs_map.hpp"
#include "framesim/quadrature/sample.hpp"

namespace framesim::energy {

/// E(q) = Σ_s Σ_{j in s} V_j ψ_j(F_j(q)), F_j = F_DQS(q) at the integration points (one per sample, or with
/// moment integration the sample's quadrature::moment_cubature points, as ElasticEnergy).
///   gradient = Σ_j V_j J_F,j(q)ᵀ vec(P_j)                   (exact: J_F,j(q) = ∂F_j/∂q, kinematics::DqsMap)
///   Hessian  = Σ_j V_j J_F,j(q)ᵀ (∂P/∂F)_j J_F,j(q)          (Gauss–Newton: the term P : ∂²F/∂q² is dropped)
/// The Gauss–Newton Hessian is PSD wherever ∂P/∂F is (always with solve::Tangent::PROJECTED or
/// ElasticEnergyOptions::project_psd), so Newton directions descend, and a solve converges to the exact stationary
/// point of the DQS energy because the gradient is exact. Pattern: one dof_count(type)² block per pair of frames
/// sharing a sample, fixed at construction.
///
/// options: law, project_psd, moment_integration and sample_cubature as for ElasticEnergy (reduced_shear is an
/// InputError: its one-point shear rule is made of the linear map's blocks). Samples must not lie in a region
/// (Sample::rigid_frame < 0: InternalError), since a region's samples have a single influence.
class DqsElasticEnergy final : public EnergyTerm {
public:
  /// `rigid`: #frames flags; the samples are those whose centre kinematics::DqsMap::blends().
  DqsElasticEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                   std::span<const std::uint8_t> rigid, std::span<const quadrature::Sample> samples,
                   const ElasticEnergyOptions& options);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_map.dof_count(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;

  [[nodiscard]] const kinematics::DqsMap& map() const { return m_map; }
  [[nodiscard]] std::size_t sample_count() const { return m_point_offsets.size() - 1; }
  /// Σ_{j in s} V_j ψ_j(F_j(q)) per sample, joules.
  [[nodiscard]] std::vector<double> sample_energies(const Eigen::VectorXd& q) const;

private:
  /// ψ_j V_j per point at q (+inf where the law is undefined).
  [[nodiscard]] std::vector<double> point_energies(const Eigen::VectorXd& q) const;
  /// The Hessian's block values (m_pattern's layout) at q.
  [[nodiscard]] std::vector<double> hessian_blocks(const Eigen::VectorXd& q, bool project) const;

  kinematics::DqsMap m_map;
  std::vector<constitutive::ConstitutiveLaw> m_laws; ///< #points
  std::vector<double> m_volumes;                     ///< #points V_j, m³
  std::vector<std::size_t> m_point_offsets{0};       ///< #samples + 1
  bool m_project_psd = false;
  BlockPattern m_pattern;
  std::vector<std::int32_t> m_positions; ///< m_pattern.assembled_positions()
};

} // namespace framesim::energy
