#pragma once
/// Lagged, smoothed Coulomb friction between the surfaces of different bodies (the body–body sibling of the
/// obstacle contact's friction).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/contact/body_contact_energy.hpp"
#include "framesim/energy/energy_term.hpp"

namespace framesim::contact {

/// D(q) = Σ_k μ λ_k f₀(|u_k|) over the point–triangle pairs within d̂ at the lag (IPC's lagged friction, Li et al.
/// 2020 §5): λ_k the pair's barrier force then, and u_k = P_k Γ_k (X_k(q) − X_k(q_lag)) the relative sliding of
/// the point against the closest point of the triangle (fixed barycentric β), Γ = [I, −β_a I, −β_b I, −β_c I],
/// X = [x_p, x_a, x_b, x_c], P = I − n nᵀ in the lagged tangent plane; f₀ as in contact/friction_smoothing.hpp.
/// Gradient Γᵀ (μλ f₁(y)/y) u per pair; Hessian Γᵀ μλ [f₁/y P + (f₁'y − f₁)/y³ u uᵀ] Γ, PSD. Shares the body
/// contact's Hessian pattern. `contact` must outlive this term.
class BodyFrictionEnergy final : public energy::EnergyTerm {
public:
  /// `friction`: μ >= 0 between every pair of bodies; `epsilon`: ε_u > 0, metres.
  BodyFrictionEnergy(const BodyContactEnergy& contact, double friction, double epsilon);
  /// μ per pair of bodies: `friction` is #bodies × #bodies, row-major, symmetric, every entry >= 0 (the diagonal is
  /// not used: a body does not touch itself).
  BodyFrictionEnergy(const BodyContactEnergy& contact, std::vector<double> friction, double epsilon);
  /// μ between bodies `a` and `b`.
  [[nodiscard]] double friction(int a, int b) const {
    return m_friction[static_cast<std::size_t>(a) * m_bodies + static_cast<std::size_t>(b)];
  }

  [[nodiscard]] Eigen::Index dof_count() const override { return m_contact->dof_count(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;

  /// Lags the friction at the stacked DOFs `q`: the active pairs, their normal forces, tangent planes, barycentric
  /// points and positions.
  void lag(const Eigen::VectorXd& q);
  [[nodiscard]] std::size_t lagged_pairs() const { return m_lagged.size(); }
  /// The friction force on every collision point at `q` (#bodies × #points, N) and its sum per body.
  [[nodiscard]] std::vector<Eigen::Vector3d> totals(const Eigen::VectorXd& q) const;

private:
  struct Lagged {
    std::array<std::pair<std::int32_t, std::int32_t>, 4> corners; ///< (body, point) of x_p, x_a, x_b, x_c
    std::array<double, 4> gamma{};                                ///< 1, −β_a, −β_b, −β_c
    double mu_lambda = 0.0;                                       ///< μ λ, N
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity();              ///< tangent projector
    Eigen::Vector3d reference = Eigen::Vector3d::Zero();          ///< Γ X at the lag
  };
  /// Body b's point positions at `q`.
  [[nodiscard]] std::vector<std::vector<Eigen::Vector3d>> positions(const Eigen::VectorXd& q) const;
  /// u of pair `l` at positions `x`.
  [[nodiscard]] Eigen::Vector3d sliding(const Lagged& l, const std::vector<std::vector<Eigen::Vector3d>>& x) const;

  const BodyContactEnergy* m_contact;
  std::size_t m_bodies = 0;
  std::vector<double> m_friction; ///< #bodies², μ per (point body, triangle body)
  double m_epsilon = 0.0;
  std::vector<Lagged> m_lagged;
  std::vector<std::int32_t> m_positions; ///< block value → index in the assembled pattern
  mutable std::vector<double> m_blocks;
};

} // namespace framesim::contact
