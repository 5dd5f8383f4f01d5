#pragma once
/// Eliminating fixed DOFs (clamped frames) from an objective, for Newton.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/coordinate_objective.hpp"
#include "framesim/energy/frame_coordinates.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/solve/objective.hpp"
#include "framesim/solve/sparse_patterns.hpp"

namespace framesim::energy {

/// DOF mask of `frame_count` frames of `type` with every DOF of `fixed_frames` fixed (1) and the others free (0).
std::vector<std::uint8_t> fixed_frame_mask(kinematics::FrameType type, std::int32_t frame_count,
                                           std::span<const std::int32_t> fixed_frames);

/// The objective restricted to the free DOFs (fixed DOFs eliminated; docs/derivations/time-stepping.md): E_r(q_r) = E(P
/// q_r + q_fixed), where the full DOFs take `full_values` at fixed entries and q_r at free ones (in increasing DOF
/// order). Its gradient and Hessian are the free rows (and columns) of the full ones; the Hessian pattern stays fixed.
/// hessian_into() has the full objective add its values straight into the free-DOF pattern (a scatter map from the
/// full pattern, rebuilt when the full pattern's version changes): no full matrix is formed. `full` must outlive
/// this object.
///
/// With `coordinates` (constrained frames: rigid, or affine in a quadratic model; energy/frame_coordinates.hpp) the
/// free DOFs are those of the solve coordinates z, and E_r(q_r) = E(g(P q_r + z_fixed)) through a CoordinateObjective;
/// to_full() and to_reduced() still speak the model's full DOFs, and set_full_values() re-centres the rigid frames'
/// rotations on the state it is given (the start of a solve).
class ReducedObjective final : public solve::Objective {
public:
  /// `fixed`: full.size() flags (non-zero = fixed). `full_values`: full.size() DOFs, of which the fixed entries are
  /// used (e.g. rest_dofs() to clamp, or a prescribed motion). `coordinates`, if not null and not empty, has
  /// full.size() full DOFs; a constrained frame is fixed whole or not at all (InputError otherwise).
  ReducedObjective(const solve::Objective& full, std::span<const std::uint8_t> fixed, Eigen::VectorXd full_values,
                   std::shared_ptr<FrameCoordinates> coordinates = nullptr);

  [[nodiscard]] Eigen::Index size() const override { return static_cast<Eigen::Index>(m_free.size()); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  void gradient_into(const Eigen::VectorXd& q, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  [[nodiscard]] std::uint64_t hessian_pattern_version() const override { return m_full->hessian_pattern_version(); }
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  void hessian_into(const Eigen::VectorXd& q, solve::Tangent tangent, Eigen::SparseMatrix<double>& H) const override;
  /// The full objective's bound along the full step (zero at the fixed DOFs).
  [[nodiscard]] double max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const override;
  [[nodiscard]] bool quadratic() const override { return m_full->quadratic(); }
  [[nodiscard]] bool hessian_products() const override { return m_full->hessian_products(); }
  /// The free rows of the full Hessian times v placed at the free DOFs (zero at the fixed ones).
  void hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, const Eigen::VectorXd& v,
                     Eigen::VectorXd& out) const override;

  /// The full DOFs for reduced `q`, full.size() entries.
  [[nodiscard]] Eigen::VectorXd to_full(const Eigen::VectorXd& q) const;
  /// The free entries of full DOFs `q_full`.
  [[nodiscard]] Eigen::VectorXd to_reduced(const Eigen::VectorXd& q_full) const;
  /// The same into `out` (resized; no allocation once sized).
  void to_full(const Eigen::VectorXd& q, Eigen::VectorXd& out) const;
  void to_reduced(const Eigen::VectorXd& q_full, Eigen::VectorXd& out) const;
  /// Sets the values the fixed DOFs take (prescribed motion), full.size() entries; free entries are ignored. With
  /// constrained frames, also re-centres the rigid frames' rotations there (FrameCoordinates::rebase).
  void set_full_values(const Eigen::VectorXd& full_values);
  /// The constrained frames' coordinates, or null.
  [[nodiscard]] const FrameCoordinates* coordinates() const { return m_coordinates.get(); }

private:
  /// Builds the free-DOF pattern and the full pattern's scatter map into it, if the full pattern changed.
  void bind() const;
  /// The full DOFs for reduced `q`, in m_full_q (no allocation once sized).
  const Eigen::VectorXd& full_of(const Eigen::VectorXd& q) const;

  std::shared_ptr<FrameCoordinates> m_coordinates;             ///< null without constrained frames
  std::unique_ptr<CoordinateObjective> m_coordinate_objective; ///< E(g(z)), with constrained frames
  const solve::Objective* m_full;      ///< the objective of the unreduced coordinates: E, or E(g(z))
  Eigen::Index m_model_size = 0;       ///< the model's full DOFs
  Eigen::VectorXd m_full_values;       ///< unreduced coordinates (z with constrained frames)
  mutable Eigen::VectorXd m_local;     ///< workspace of to_full / to_reduced
  std::vector<Eigen::Index> m_free;    ///< #free full index of each reduced DOF
  std::vector<Eigen::Index> m_reduced; ///< full.size() reduced index, −1 when fixed
  mutable bool m_bound = false;
  mutable std::uint64_t m_bound_version = 0;
  mutable Eigen::SparseMatrix<double> m_pattern;  ///< the free rows and columns of the full pattern
  mutable solve::Slots m_positions;               ///< full pattern entry → m_pattern entry, or −1
  mutable solve::Slots m_outer_slots, m_composed; ///< add_hessian_values: the caller's slots, composed
  mutable Eigen::VectorXd m_full_q, m_full_g, m_full_dq, m_full_hv; ///< workspaces
};

} // namespace framesim::energy
