#pragma once
/// Eliminating fixed DOFs (clamped frames) from an objective, for Newton.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/sparse_sum.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/solve/objective.hpp"

namespace framesim::energy {

/// DOF mask of `frame_count` frames of `type` with every DOF of `fixed_frames` fixed (1) and the others free (0).
std::vector<std::uint8_t> fixed_frame_mask(kinematics::FrameType type, std::int32_t frame_count,
                                           std::span<const std::int32_t> fixed_frames);

/// The objective restricted to the free DOFs (DESIGN.md §3 "fixed frames eliminated"): E_r(q_r) = E(P q_r + q_fixed),
/// where the full DOFs take `full_values` at fixed entries and q_r at free ones (in increasing DOF order). Its
/// gradient and Hessian are the free rows (and columns) of the full ones; the Hessian pattern stays fixed.
/// `full` must outlive this object.
class ReducedObjective final : public solve::Objective {
public:
  /// `fixed`: full.size() flags (non-zero = fixed). `full_values`: full.size() DOFs, of which the fixed entries are
  /// used (e.g. rest_dofs() to clamp, or a prescribed motion).
  ReducedObjective(const solve::Objective& full, std::span<const std::uint8_t> fixed, Eigen::VectorXd full_values);

  [[nodiscard]] Eigen::Index size() const override { return static_cast<Eigen::Index>(m_free.size()); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;

  /// The full DOFs for reduced `q`, full.size() entries.
  [[nodiscard]] Eigen::VectorXd to_full(const Eigen::VectorXd& q) const;
  /// The free entries of full DOFs `q_full`.
  [[nodiscard]] Eigen::VectorXd to_reduced(const Eigen::VectorXd& q_full) const;
  /// Sets the values the fixed DOFs take (prescribed motion), full.size() entries; free entries are ignored.
  void set_full_values(const Eigen::VectorXd& full_values);

private:
  const solve::Objective* m_full;
  Eigen::VectorXd m_full_values;
  std::vector<Eigen::Index> m_free;    ///< #free full index of each reduced DOF
  std::vector<Eigen::Index> m_reduced; ///< full.size() reduced index, −1 when fixed
  std::shared_ptr<SparseRestriction> m_restriction = std::make_shared<SparseRestriction>(); ///< cached sub-pattern
};

} // namespace framesim::energy
