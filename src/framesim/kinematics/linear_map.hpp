#pragma once
/// The kinematic map of linear frame types: q → points x, deformation gradients F and their derivatives ∇F; and
/// the rest DOFs q0, which map every point to itself.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/point_influences.hpp"

namespace framesim::kinematics {

/// Which outputs a LinearMap precomputes: x only (mass, visual and collision points), x and F (samples),
/// or x, F and ∇F (elastons; needs the weight Hessians). Higher orders store more per (point, frame):
/// (1+M)·{1, 4, 13} doubles.
enum class MapOrder { POINT = 0, DEFORMATION_GRADIENT = 1, DEFORMATION_GRADIENT_DERIVATIVE = 2 };

/// ∇F at one point: {∂F/∂p_0, ∂F/∂p_1, ∂F/∂p_2}, each 3×3, 1/m.
using DeformationGradientDerivative = std::array<Eigen::Matrix3d, 3>;

/// Dense per (point, frame) Jacobian blocks, 3 / 9 / 27 rows by dof_count(type) columns, on the stack.
using PointBlock = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, MAX_FRAME_DOFS>;
using DeformationGradientBlock = Eigen::Matrix<double, 9, Eigen::Dynamic, 0, 9, MAX_FRAME_DOFS>;
using DeformationGradientDerivativeBlock = Eigen::Matrix<double, 27, Eigen::Dynamic, 0, 27, MAX_FRAME_DOFS>;

using SparseRowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// Frames → points map for AFFINE and QUADRATIC frames (docs/derivations/kinematics.md; Faure et al. 2011 eqs. 1–3):
///
///     x(p)    = Σ_i w_i [t_i + Q_i m(p − c_i)]
///     F(p)    = Σ_i [(t_i + Q_i m) ∇w_iᵀ + w_i Q_i ∂m/∂p]
///     ∂F/∂p_k = Σ_i [(t_i + Q_i m) ∂_k∇w_iᵀ + Q_i ∂_k m ∇w_iᵀ + ∂_k w_i Q_i ∂m/∂p + w_i Q_i ∂_k ∂m/∂p]
///
/// (affine: Q = A, m = u, ∂m/∂p = I). All three are linear in q, so the map stores, once, the constant
/// coefficients of each (point, frame) pair (LocalCoefficients) and evaluates x = Σ D_i φ_i, F = Σ D_i G_i,
/// ∇F = Σ D_i H_i from the frame matrices D_i(q). Cost and memory are linear in #points · influences.
/// Slot s of a point is its s-th listed influence (frame −1 entries dropped), in input order.
class LinearMap {
public:
  LinearMap() = default;

  /// `frame_rest_positions`: #frames c_i, metres. `points`: #points rest positions and influences.
  /// Throws InternalError when an influence names a frame outside [0, #frames) or a frame twice in one point.
  LinearMap(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
            std::span<const PointInfluences> points, MapOrder order = MapOrder::DEFORMATION_GRADIENT);

  [[nodiscard]] FrameType frame_type() const { return m_type; }
  [[nodiscard]] MapOrder order() const { return m_order; }
  [[nodiscard]] std::size_t point_count() const { return m_rest_positions.size(); }
  [[nodiscard]] std::int32_t frame_count() const { return m_frame_count; }
  /// Columns of every Jacobian: #frames · dof_count(type).
  [[nodiscard]] Eigen::Index dof_count() const;
  [[nodiscard]] int influence_count(std::size_t point) const {
    return static_cast<int>(m_offsets[point + 1] - m_offsets[point]);
  }
  [[nodiscard]] std::int32_t frame(std::size_t point, int slot) const { return m_frames[m_offsets[point] + slot]; }
  /// The influence_count(point) frames of `point`, in slot order.
  [[nodiscard]] const std::int32_t* frames(std::size_t point) const { return m_frames.data() + m_offsets[point]; }
  [[nodiscard]] const Eigen::Vector3d& rest_position(std::size_t point) const { return m_rest_positions[point]; }

  /// x(p) at every point, #points, metres. `q`: dof_count() stacked frame DOFs. Parallel over points.
  [[nodiscard]] std::vector<Eigen::Vector3d> points(const Eigen::VectorXd& q) const;
  /// F(p) at every point, #points 3×3, dimensionless. Needs order >= DEFORMATION_GRADIENT.
  [[nodiscard]] std::vector<Eigen::Matrix3d> deformation_gradients(const Eigen::VectorXd& q) const;
  /// The same into `out` (point_count() matrices), without allocating: for the Newton loop.
  void deformation_gradients(const Eigen::VectorXd& q, std::span<Eigen::Matrix3d> out) const;
  /// ∇F(p) at every point, #points × 3 × 3×3, 1/m. Needs order DEFORMATION_GRADIENT_DERIVATIVE.
  [[nodiscard]] std::vector<DeformationGradientDerivative>
  deformation_gradient_derivatives(const Eigen::VectorXd& q) const;

  /// J_xᵀ f: the generalised force of point forces `f` (#points, newtons), dof_count() entries.
  [[nodiscard]] Eigen::VectorXd points_transpose_times(std::span<const Eigen::Vector3d> f) const;
  /// J_Fᵀ vec(P) summed over points: `P` is #points 3×3 (e.g. V_s times the first Piola stress, N·m).
  [[nodiscard]] Eigen::VectorXd deformation_gradients_transpose_times(std::span<const Eigen::Matrix3d> P) const;
  /// J_∇Fᵀ vec(Π) summed over points: `Pi` is #points × 3 × 3×3, Π_k the gradient with respect to ∂F/∂p_k.
  [[nodiscard]] Eigen::VectorXd
  deformation_gradient_derivatives_transpose_times(std::span<const DeformationGradientDerivative> Pi) const;

  /// gradient += J_x(point)ᵀ f. `gradient`: dof_count() entries.
  void add_point_transpose_times(std::size_t point, const Eigen::Vector3d& f,
                                 Eigen::Ref<Eigen::VectorXd> gradient) const;
  /// gradient += J_F(point)ᵀ vec(P).
  void add_deformation_gradient_transpose_times(std::size_t point, const Eigen::Matrix3d& P,
                                                Eigen::Ref<Eigen::VectorXd> gradient) const;
  /// gradient += J_∇F(point)ᵀ vec(Π).
  void add_deformation_gradient_derivative_transpose_times(std::size_t point, const DeformationGradientDerivative& Pi,
                                                           Eigen::Ref<Eigen::VectorXd> gradient) const;

  /// The coefficients φ of x's dependence on frame(point, slot): 1 + M values, so that x = Σ_slots D_i φ.
  [[nodiscard]] const double* point_coefficients(std::size_t point, int slot) const {
    return coefficients(1, m_offsets[point] + static_cast<std::size_t>(slot));
  }
  /// The coefficients G of F's dependence on frame(point, slot): (1 + M) × 3, column-major, so that
  /// F = Σ_slots D_i G (jacobian_blocks.hpp). Needs order >= DEFORMATION_GRADIENT.
  [[nodiscard]] const double* gradient_coefficients(std::size_t point, int slot) const {
    return coefficients(3, m_offsets[point] + static_cast<std::size_t>(slot));
  }
  /// ∂x(point)/∂q_i for i = frame(point, slot): 3 × dof_count(type); affine [w I₃ | I₃ ⊗ (w u)ᵀ].
  [[nodiscard]] PointBlock point_block(std::size_t point, int slot) const;
  /// ∂vec(F)/∂q_i, 9 × dof_count(type), rows row-major F(r, c) at 3r + c.
  [[nodiscard]] DeformationGradientBlock deformation_gradient_block(std::size_t point, int slot) const;
  /// ∂vec(∇F)/∂q_i, 27 × dof_count(type), ∂F(r, c)/∂p_k at row 9k + 3r + c.
  [[nodiscard]] DeformationGradientDerivativeBlock deformation_gradient_derivative_block(std::size_t point,
                                                                                         int slot) const;

  /// J_x as a sparse matrix, 3·#points × dof_count(); rows 3p..3p+2 are x(p). Columns sorted within each row.
  [[nodiscard]] SparseRowMatrix point_matrix() const;
  /// J_F, 9·#points × dof_count(); row 9p + 3r + c is F(r, c) at point p.
  [[nodiscard]] SparseRowMatrix deformation_gradient_matrix() const;
  /// J_∇F, 27·#points × dof_count(); row 27p + 9k + 3r + c is ∂F(r, c)/∂p_k at point p.
  [[nodiscard]] SparseRowMatrix deformation_gradient_derivative_matrix() const;

private:
  /// Coefficients of slot `slot` (global index) for output width K = 1 (φ), 3 (G) or 9 (H), column-major.
  [[nodiscard]] const double* coefficients(int K, std::size_t slot) const;
  void check_order(MapOrder needed, const char* what) const;

  FrameType m_type = FrameType::AFFINE;
  MapOrder m_order = MapOrder::POINT;
  std::int32_t m_frame_count = 0;
  std::vector<Eigen::Vector3d> m_rest_positions; ///< #points p, metres
  std::vector<std::size_t> m_offsets{0};         ///< #points + 1, first slot of each point
  std::vector<std::int32_t> m_frames;            ///< #slots frame index
  std::vector<double> m_phi;                     ///< #slots · (1+M)      φ
  std::vector<double> m_G;                       ///< #slots · (1+M) · 3  G (column-major (1+M)×3)
  std::vector<double> m_H;                       ///< #slots · (1+M) · 9  H (column-major (1+M)×9)
};

/// Stacked rest DOFs, #frames·dof_count(type): t_i = c_i and Q_i = [I | 0] (A_i = I for affine frames), so
/// that x(p) = p and F = I at every point whose weights are a partition of unity (docs/derivations/kinematics.md).
/// `frame_rest_positions`: #frames rest positions c_i, metres.
Eigen::VectorXd rest_dofs(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions);

} // namespace framesim::kinematics
