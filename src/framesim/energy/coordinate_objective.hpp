#pragma once
/// An objective of the model's full DOFs seen through the solve coordinates of constrained frames (rigid, or affine
/// in a quadratic model): E_z(z) = E(g(z)) (docs/derivations/rigid-frames.md, "Coordinates of a solve").
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/frame_coordinates.hpp"
#include "framesim/solve/objective.hpp"

namespace framesim::energy {

/// E_z(z) = E(g(z)) with ∇E_z = Gᵀ ∇E and ∇²E_z = Gᵀ ∇²E G + Σ_k (∇E)_k ∂²g_k/∂z², G = ∂g/∂z: exact at every z (the
/// second term is the rotation's curvature, on each rigid frame's θθ block; with Tangent::PROJECTED it is projected
/// to PSD per block, so that a projected full Hessian gives a PSD one here). The Hessian pattern is Gᵀ P G for the
/// full pattern P, rebuilt when the full one changes. Hessian products are G^T (∇²E (G v)) plus the curvature's, so
/// matrix-free solves stay matrix-free. max_step() bounds the chord g(z + Δz) − g(z) of the full objective, which for a
/// rigid frame differs from the arc by O(|Δθ|²) of its arms: contact's line search still rejects an inadmissible
/// end state by its energy. `full` and `coordinates` must outlive this object.
class CoordinateObjective final : public solve::Objective {
public:
  CoordinateObjective(const solve::Objective& full, const FrameCoordinates& coordinates);

  [[nodiscard]] Eigen::Index size() const override { return m_coordinates->local_size(); }
  [[nodiscard]] double value(const Eigen::VectorXd& z) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& z) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& z) const override;
  void gradient_into(const Eigen::VectorXd& z, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  [[nodiscard]] std::uint64_t hessian_pattern_version() const override { return m_full->hessian_pattern_version(); }
  void add_hessian_values(const Eigen::VectorXd& z, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  void hessian_into(const Eigen::VectorXd& z, solve::Tangent tangent, Eigen::SparseMatrix<double>& H) const override;
  [[nodiscard]] double max_step(const Eigen::VectorXd& z, const Eigen::VectorXd& dz) const override;
  [[nodiscard]] bool quadratic() const override { return !m_coordinates->nonlinear() && m_full->quadratic(); }
  [[nodiscard]] bool hessian_products() const override { return m_full->hessian_products(); }
  void hessian_times(const Eigen::VectorXd& z, solve::Tangent tangent, const Eigen::VectorXd& v,
                     Eigen::VectorXd& out) const override;

private:
  void bind() const;
  /// g(z) in m_q and G(z) in m_G.
  void evaluate_map(const Eigen::VectorXd& z) const;

  const solve::Objective* m_full;
  const FrameCoordinates* m_coordinates;
  mutable bool m_bound = false;
  mutable std::uint64_t m_bound_version = 0;
  mutable Eigen::SparseMatrix<double> m_pattern; ///< Gᵀ P G ∪ the curvature blocks
  mutable Eigen::SparseMatrix<double> m_G, m_full_H, m_H;
  mutable std::vector<Eigen::Triplet<double>> m_curvature;
  mutable Eigen::VectorXd m_q, m_q_end, m_full_g, m_full_v, m_full_hv;
};

} // namespace framesim::energy
