#pragma once
/// Contact of one body's collision points with rigid (possibly moving) obstacles: IPC barrier and lagged friction.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/contact/collision_points.hpp"
#include "framesim/contact/obstacle.hpp"
#include "framesim/contact/point_hessian_assembler.hpp"
#include "framesim/energy/block_pattern.hpp"
#include "framesim/energy/energy_term.hpp"

namespace framesim::contact {

/// The contact model's parameters (docs/scene-format.md "/contact" gives their defaults from the scene scale).
struct ContactParameters {
  double dhat = 1e-3;               ///< d̂, metres > 0: the barrier acts on points closer than this
  double stiffness = 1e8;           ///< κ, Pa/m > 0: the barrier's pressure is −κ b'(d)
  double friction_smoothing = 1e-6; ///< ε_u, metres > 0: slip per step below which friction sticks (a spring)
};

/// One obstacle with its Coulomb coefficient against the body.
struct ObstacleContact {
  std::shared_ptr<const Obstacle> obstacle;
  double friction = 0.0; ///< μ >= 0
};

/// Contact forces at a state (ContactEnergy::forces()).
struct ContactForces {
  std::vector<Eigen::Vector3d> normal;      ///< #points, N: the barrier's force on each point (−∂E_b/∂x)
  std::vector<Eigen::Vector3d> friction;    ///< #points, N: the lagged friction force on each point (−∂D/∂x)
  std::vector<double> distance;             ///< #points, metres: smallest signed distance to any obstacle
  std::vector<Eigen::Vector3d> on_obstacle; ///< #obstacles, N: total force the body exerts on each obstacle
  Eigen::Vector3d total_normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d total_friction = Eigen::Vector3d::Zero();
  std::int64_t active = 0; ///< point–obstacle pairs closer than d̂
};

/// E(q) = Σ_p Σ_o [ κ a_p b(d_o(x_p(q), t)) + μ_o λ_po f₀(|u_po|) ]: the IPC barrier (contact/barrier.hpp) on each
/// collision point's signed distance d_o to each obstacle o at the solve time t, weighted by the point's area a_p,
/// plus IPC's lagged, smoothed friction potential (Li et al. 2020 §5): λ_po = −κ a_p b'(d) is the normal force of
/// the lagged state (lag_friction()), u_po = P_po (x_p − x̄_po) the sliding since then in the lagged tangent plane
/// P = I − n nᵀ, relative to the obstacle's own motion over the step (x̄ = the lagged point carried by the
/// obstacle), f₀ the C¹ Coulomb profile with ε_u (contact/friction_smoothing.hpp). Both are conservative within a
/// solve; friction dissipates across steps.
///
/// Gradient J_xᵀ ∂E/∂x; Hessian J_xᵀ K_p J_x with each point's 3×3 K_p projected to PSD (the barrier's b' ∇²d part
/// is indefinite on curved obstacles; friction's part is PSD already), so Newton's direction is a descent one.
/// The pattern couples the frames that share a collision point (fixed). max_step() is the continuous collision
/// bound of the line search (contact/conservative_advancement.hpp), so no iterate crosses an obstacle.
class ObstacleContactEnergy final : public energy::EnergyTerm {
public:
  /// `points`: the body's collision points; `obstacles`: each non-null; parameters positive (InternalError
  /// otherwise: the scene layer validates user values).
  ObstacleContactEnergy(CollisionPoints points, std::vector<ObstacleContact> obstacles, ContactParameters parameters);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_points.map.dof_count(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  [[nodiscard]] double max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const override;

  /// The time the obstacles are placed at for value(), gradient(), ... (seconds); also moves the lagged friction
  /// references with the obstacles' motion since the lag time.
  void set_time(double time);
  [[nodiscard]] double time() const { return m_time; }
  /// Lags friction at state `q` with the obstacles at `time`: normal forces, tangent planes and the points'
  /// positions there. Pairs farther than d̂ get no friction.
  void lag_friction(const Eigen::VectorXd& q, double time);
  /// No friction until the next lag_friction().
  void clear_friction();
  /// Smallest signed distance of any point to any obstacle at `q` (metres; +inf without obstacles or points).
  [[nodiscard]] double min_distance(const Eigen::VectorXd& q) const;
  /// The forces at `q` (time()).
  [[nodiscard]] ContactForces forces(const Eigen::VectorXd& q) const;
  /// The barrier part of value() (J): the potential energy stored in contact.
  [[nodiscard]] double barrier_energy(const Eigen::VectorXd& q) const;

  [[nodiscard]] const CollisionPoints& points() const { return m_points; }
  [[nodiscard]] const std::vector<ObstacleContact>& obstacles() const { return m_obstacles; }
  [[nodiscard]] const ContactParameters& parameters() const { return m_parameters; }

private:
  struct Lagged {
    std::int32_t point = 0;
    std::int32_t obstacle = 0;
    double normal_force = 0.0;                              ///< λ, N
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();       ///< n (unit)
    Eigen::Vector3d lagged_point = Eigen::Vector3d::Zero(); ///< x_p at the lag
    Eigen::Vector3d reference = Eigen::Vector3d::Zero();    ///< x̄: lagged_point carried to time()
  };
  /// Per point: ∂E/∂x (3) when `force_gradient` is non-null and, when `K` is, ∂²E/∂x² (3×3, PSD-projected); returns E.
  /// Uses the friction pairs of the point, [begin, end) of m_lagged.
  double point_terms(std::size_t p, const Eigen::Vector3d& x, Eigen::Vector3d* force_gradient, Eigen::Matrix3d* K,
                     double* barrier_part) const;

  CollisionPoints m_points;
  std::vector<ObstacleContact> m_obstacles;
  ContactParameters m_parameters;
  double m_time = 0.0;
  double m_lag_time = 0.0;
  std::vector<Lagged> m_lagged;            ///< sorted by point
  std::vector<std::size_t> m_lagged_start; ///< #points + 1: first m_lagged entry of each point
  energy::BlockPattern m_pattern;
  std::vector<std::int32_t> m_positions; ///< block value → index in the assembled pattern
  // add_hessian_values' workspace.
  mutable std::vector<double> m_blocks;           ///< block values
  mutable std::vector<Eigen::Matrix3d> m_point_K; ///< per point, ∂²E/∂x²
  mutable PointHessianAssembler m_assembler;      ///< Jᵀ K J per point (rebuilt when m_points moved)
};

} // namespace framesim::contact
