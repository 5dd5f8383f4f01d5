#pragma once
/// The elastic energy Σ_s V_s ψ_s(F_s(q)) of the integration samples.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/rotation_variant_svd.hpp"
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
  /// Integrate each sample with its moment-matching cubature (quadrature::moment_cubature: up to 6 points that
  /// reproduce the sample's volume, first and second moments, with Taylor-shifted weights), so that the strain
  /// varying inside a sample (bending across a region or an elaston) is integrated; off = one point V_s ψ(F(p_s)).
  /// Off by default until decided; with REGION samples it is the configuration docs/design/004-locking-study.md
  /// proposes (the one-point region rule misses the bending strain across a region and is unstable).
  bool moment_integration = false;
  /// #samples, or empty: when given, sample s takes the cubature iff sample_cubature[s] != 0, whatever
  /// moment_integration says (quadrature::cubature_samples() picks them by frame density).
  std::vector<std::uint8_t> sample_cubature = {};
  /// With moment_integration: selective reduced integration of the shear strains. Each cubature point's F keeps
  /// its diagonal and skew parts, its symmetric off-diagonal (shear) part is the sample centre's one-point F:
  /// F_j' = F_j + S(F_s − F_j), S(X) = offdiag(sym X). Normal strains (bending) are integrated by the cubature,
  /// shear by one point per sample, against the spurious shear of blended affine frames (docs/derivations/quadrature.md
  /// "Locking"; measured to over-soften at 20 frames, docs/design/004-locking-study.md). Exact split for the
  /// linear law (ψ = ψ_normal + ψ_shear); for nonlinear laws a small-strain device (rigid motions still give zero
  /// energy, since then F_j = F_s). No effect without moment_integration.
  bool reduced_shear = false;
  /// Stiffening of the samples lying in a rigid region (quadrature::Sample::rigid_frame >= 0): their E becomes
  /// max(E, factor · min(E, E_stiff)), E_stiff the largest E of the other samples (factor · E unless the region is
  /// stiffer than all deformable material already, then at most factor · E_stiff, which bounds the conditioning).
  /// 1 = off, > 0.
  /// Why: a region-sourced frame's region is a rigid body in the weights (w = 1, ∇w = 0 there), but its samples
  /// still see F = A_r, so a free region frame (a loaded end) can stretch its own region through A_r at the
  /// material's cost, which softens the model and couples A_r to the translation (tests/energy/bar_statics_test.cpp:
  /// 1.5e-5 at the tip, 1.1e-3 at worst with a factor 1). A penalty on the region's deformation makes it rigid in the
  /// energy as well; rotations stay free with the rotation-invariant laws. A prescribed region frame (clamped or
  /// driven) is unaffected: its A_r is fixed, so the stiffened samples' energy is a constant.
  double rigid_stiffening = 1e6;
  /// #frames flags, or empty: frames that move rigidly (placement::FrameMotion::RIGID). A sample lying in such a
  /// frame's region (Sample::rigid_frame) has F = R at every state, so its energy is the law's constant ψ(I): it gets
  /// no integration point. Its stiffened ψ(R) would add nothing but round-off (at 10⁶ stiffening about 10⁻¹² J on a
  /// finger's bone, which floors the line search's resolution).
  std::vector<std::uint8_t> rigid_frames = {};
};

/// E(q) = Σ_s Σ_{j in s} V_j ψ_j(F_j(q)) (Faure et al. 2011 eq. 6).
///
/// Integration points j: one per sample (p_s, V_s; the default), or with options.moment_integration the
/// quadrature::moment_cubature points of each sample (≤ 6, Σ V_j = V_s, same frames as the sample).
/// F_j = J_F,j q from a kinematics::LinearMap at the points (MapOrder::DEFORMATION_GRADIENT, one slot per
/// influence); ψ_j is the law options.law with the point's E and ν (from_youngs_modulus).
///   gradient = Σ_j V_j J_F,jᵀ vec(P_j)
///   Hessian  = Σ_j V_j Σ_{a,b} B_jaᵀ (∂P/∂F)_j B_jb, B_ja = deformation_gradient_block(j, a), 9 × dof_count(type),
/// assembled into one dof_count(type)² block per pair of frames sharing a sample (pattern fixed at construction,
/// the same with or without moment integration). All three are parallel over points (TBB) with cost linear in
/// #points·influences². The one-point rule is exact for voxel samples; the cubature is exact for integrands
/// quadratic in p over any sample. All three are bitwise deterministic, the same for any number of threads: value()
/// uses a deterministic reduction; the gradient and the Hessian accumulate a fixed partition of the samples (up to
/// two chunks of equal point counts, independent of the thread count) into one array each, summed in order.
///
/// The term keeps the state of its last q (F_j, V_j ψ_j and V_j P_j at every point, computed together with one SVD
/// per point for the corotational law), so that value(), gradient() and the Hessian at the same q (what Newton
/// asks for: the energy of a line-search trial, then its gradient, then its Hessian) share one evaluation of the law
/// and of F. With the linear law the Hessian is constant: it is assembled once and kept. Workspaces are kept between
/// calls (no allocation once warm), so calls must not overlap.
class ElasticEnergy final : public EnergyTerm {
public:
  /// Most influences of one integration point (checked at construction: the Hessian assembly's and the products'
  /// per-point workspaces are that large).
  static constexpr int MAX_INFLUENCES = 64;

  /// `frame_rest_positions`: #frames c_i, metres. `samples`: integration points (quadrature::build_samples),
  /// each with E > 0 and 0 <= ν < 0.5 (InputError otherwise) and influences naming frames in [0, #frames).
  /// Samples with rigid_frame >= 0 use E · options.rigid_stiffening (InputError unless finite and > 0).
  ElasticEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                std::span<const quadrature::Sample> samples, const ElasticEnergyOptions& options = {});

  [[nodiscard]] Eigen::Index dof_count() const override { return m_map.dof_count(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  /// solve::Tangent::PROJECTED projects every point's ∂P/∂F to PSD, whatever options.project_psd says.
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  /// Matrix-free unless the law is linear (whose Hessian is assembled once and kept): every point's tangent
  /// V_j ∂P/∂F at q is computed once and kept while q stays, then each product is
  /// Σ_j J_F,jᵀ vec(V_j ∂P/∂F : (J_F,j v)), linear in #points·influences like the gradient.
  [[nodiscard]] bool hessian_products() const override { return !m_constant_tangent; }
  /// With the same bits for any number of threads (the gradient's fixed partition of the samples).
  void add_hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, double weight, const Eigen::VectorXd& v,
                         Eigen::VectorXd& out) const override;

  /// The map at the integration points (F_j = deformation_gradients(q)[j]): the samples themselves unless
  /// moment_integration, then the cubature points of sample s at indices [point_offset(s), point_offset(s + 1)).
  [[nodiscard]] const kinematics::LinearMap& map() const { return m_map; }
  /// Number of samples (not points).
  [[nodiscard]] std::size_t sample_count() const { return m_point_offsets.size() - 1; }
  /// First integration point of sample `s` (s in [0, sample_count()]).
  [[nodiscard]] std::size_t point_offset(std::size_t s) const { return m_point_offsets[s]; }
  /// Volume V_j of integration point j, m³.
  [[nodiscard]] double point_volume(std::size_t j) const { return m_volumes[j]; }
  /// The energy of each sample, Σ_{j in s} V_j ψ_j(F_j(q)), joules, sample_count() values.
  [[nodiscard]] std::vector<double> sample_energies(const Eigen::VectorXd& q) const;
  /// Sample s's stiffness at rest: the Hessian of its points' energy at F = I, K = Σ_{j in s} V_j B_jᵀ C_j B_j with
  /// C_j the point's tangent there (for the corotational law the linear law's), on the DOFs of the sample's frames
  /// (`frames`, the sample's slot order; frame by frame, dof_count(type) each). Empty for a sample without points.
  struct SampleStiffness {
    std::vector<std::int32_t> frames;
    Eigen::MatrixXd K;
  };
  [[nodiscard]] SampleStiffness sample_stiffness(std::size_t s) const;

private:
  /// What the term knows about its last q; every vector keeps its capacity between calls.
  struct Workspace {
    Eigen::VectorXd q;                                 ///< the q of F (empty: none yet)
    bool has_stress = false;                           ///< psi and P are those of q
    std::vector<Eigen::Matrix3d> F;                    ///< #points F_j' (F_j, or with reduced shear the mixed F)
    std::vector<Eigen::Matrix3d> centre_F;             ///< reduced shear: #samples F at the sample centres
    std::vector<double> psi;                           ///< #points V_j ψ_j(F_j')
    std::vector<Eigen::Matrix3d> P;                    ///< #points V_j P_j(F_j')
    std::vector<constitutive::RotationVariantSvd> svd; ///< corotational: #points SVD of F_j', with psi and P
    std::vector<Eigen::Matrix3d> centre_P;             ///< reduced shear: #samples, the shear stress sent to the centre
    std::vector<Eigen::VectorXd> gradients;            ///< #chunks partial gradients
    std::vector<std::vector<double>> blocks;    ///< #chunks partial block arrays (m_pattern blocks; see m_csc_index)
    std::vector<std::vector<double>> kronecker; ///< #chunks Kronecker workspaces
    std::vector<std::vector<double>> sample_blocks;     ///< #chunks, one sample's blocks (cubature points)
    std::vector<std::vector<std::int64_t>> local_pairs; ///< #chunks, slot pair -> its index in sample_blocks
    std::vector<std::vector<kinematics::DeformationGradientBlock>> dense_blocks; ///< #chunks, reduced shear
    bool constant_blocks = false;    ///< blocks[0] holds the constant Hessian of a linear law (any q)
    std::vector<Matrix9d> tangents;  ///< add_hessian_times: #points V_j ∂P/∂F at q, symmetrised ...
    bool has_tangents = false;       ///< ... computed for this q ...
    bool projected_tangents = false; ///< ... and projected to PSD or not
  };

  /// S(X) = the symmetric off-diagonal (shear) part of X (reduced shear).
  static Eigen::Matrix3d shear_part(const Eigen::Matrix3d& X);
  /// Fills m_chunk_offsets: the samples in up to HESSIAN_CHUNKS contiguous ranges of about equal point counts.
  void partition_samples();
  /// Builds m_pattern, m_pair_offsets, m_pair_blocks and m_csc_index once (the block pattern of the frame pairs that
  /// share a sample, each sample's block indices, each block value's place in the assembled matrix).
  void build_hessian_structure() const;
  /// The workspace with F (and, if `stress`, ψ and P) at q, recomputed only when q differs from the last call's.
  Workspace& state(const Eigen::VectorXd& q, bool stress) const;
  /// out += weight · Σ_j ∂F_j'/∂qᵀ vec(M_j) for #points matrices M (the stresses V_j P_j, or their changes), in the
  /// fixed partition of the samples (the same bits for any number of threads).
  void add_transpose_times(std::span<const Eigen::Matrix3d> M, double weight, Eigen::VectorXd& out) const;
  /// The Hessian's block values (m_pattern's blocks, mirrored; the DOF order inside a block is row-interleaved
  /// except with reduced shear, see m_csc_index) at q, in m_workspace.blocks[0].
  const std::vector<double>& hessian_blocks(const Eigen::VectorXd& q, bool project) const;

  kinematics::LinearMap m_map;
  kinematics::LinearMap m_centre_map; ///< reduced_shear: the one-point map at the sample positions
  bool m_reduced_shear = false;
  std::vector<constitutive::ConstitutiveLaw> m_laws; ///< #points
  std::vector<double> m_volumes;                     ///< #points V_j, m³
  std::vector<std::size_t> m_point_offsets{0};       ///< #samples + 1, first point of each sample
  std::vector<std::int32_t> m_point_sample;          ///< #points, the sample of each point
  bool m_project_psd = false;
  // The Hessian structure, built by build_hessian_structure() on the first Hessian asked for: an energy asked only
  // for values and gradients (the per-sample energies of the output) never holds it.
  mutable bool m_hessian_ready = false;
  mutable BlockPattern m_pattern;
  mutable std::vector<std::size_t> m_pair_offsets{0}; ///< #samples + 1, into m_pair_blocks
  mutable std::vector<std::int64_t>
      m_pair_blocks; ///< per sample, influences² block indices (slot a row, slot b column)
  std::vector<std::size_t> m_chunk_offsets{0, 0}; ///< #chunks + 1, sample ranges of the Hessian assembly
  bool m_corotational = false;     ///< every point has the corotational law: the Hessian reuses the stress's SVD
  bool m_constant_tangent = false; ///< every point has the linear law: ∂P/∂F and so the Hessian do not depend on q
  /// m_pattern.value_count(): each block value's index in hessian_pattern(); with the Kronecker assembly (no reduced
  /// shear) the block's rows and columns are in the row-interleaved order of energy/hessian_blocks.hpp.
  mutable std::vector<std::int32_t> m_csc_index;
  mutable Workspace m_workspace;
};

} // namespace framesim::energy
