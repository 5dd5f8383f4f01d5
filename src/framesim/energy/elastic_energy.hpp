#pragma once
/// The elastic energy Σ_s V_s ψ_s(F_s(q)) of the integration samples.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/energy/block_pattern.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/quadrature/sample.hpp"

namespace framesim::energy {

struct ElasticEnergyOptions {
  constitutive::LawKind law = constitutive::LawKind::COROTATIONAL;
  /// Project each sample's 9×9 tangent ∂P/∂F to PSD before assembly (constitutive::project_psd), so the Hessian
  /// is PSD at every q (a Newton descent direction); off = the exact Hessian.
  bool project_psd = false;
};

/// E(q) = Σ_s V_s ψ_s(F_s(q)) (DESIGN.md §3 "Energy terms"; Faure et al. 2011 eq. 6 with one point per sample).
///
/// F_s = J_F,s q from a kinematics::LinearMap at the sample positions (MapOrder::DEFORMATION_GRADIENT, one slot per
/// Sample::influences entry); ψ_s is the law options.law with the sample's E and ν (from_youngs_modulus).
///   gradient = Σ_s V_s J_F,sᵀ vec(P_s)
///   Hessian  = Σ_s V_s Σ_{a,b} B_saᵀ (∂P/∂F)_s B_sb, B_sa = deformation_gradient_block(s, a), 9 × dof_count(type),
/// assembled into one dof_count(type)² block per pair of frames sharing a sample (pattern fixed at construction).
/// All three are parallel over samples (TBB) with cost linear in #samples·influences². The elaston moments
/// (∇F terms) are not integrated: each sample contributes V_s ψ(F(p_s)), exact for voxel samples. value() is
/// bitwise deterministic (deterministic reduce); hessian() sums thread-local blocks, so it may differ in the last
/// bits between runs.
class ElasticEnergy final : public EnergyTerm {
public:
  /// `frame_rest_positions`: #frames c_i, metres. `samples`: integration points (quadrature::build_samples),
  /// each with E > 0 and 0 <= ν < 0.5 (InputError otherwise) and influences naming frames in [0, #frames).
  ElasticEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                std::span<const quadrature::Sample> samples, const ElasticEnergyOptions& options = {});

  [[nodiscard]] Eigen::Index dof_count() const override { return m_map.dof_count(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;

  /// The map at the samples (F_s = deformation_gradients(q)[s]).
  [[nodiscard]] const kinematics::LinearMap& map() const { return m_map; }
  /// V_s ψ_s(F_s(q)) per sample, joules.
  [[nodiscard]] std::vector<double> sample_energies(const Eigen::VectorXd& q) const;

private:
  kinematics::LinearMap m_map;
  std::vector<constitutive::ConstitutiveLaw> m_laws; ///< #samples
  std::vector<double> m_volumes;                     ///< #samples V_s, m³
  bool m_project_psd = false;
  BlockPattern m_pattern;
  std::vector<std::size_t> m_pair_offsets{0}; ///< #samples + 1, into m_pair_blocks
  std::vector<std::int64_t> m_pair_blocks;    ///< per sample, influences² block indices (slot a row, slot b column)
};

} // namespace framesim::energy
