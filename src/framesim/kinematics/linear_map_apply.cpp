/// LinearMap evaluation (q → x, F, ∇F) and its transposes (forces → generalised forces).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/frame_matrix.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/kinematics/monomial_basis.hpp"

namespace framesim::kinematics {

namespace {

constexpr std::size_t GRAIN = 512; // points per task: ~10 µs of work, well above TBB's scheduling cost

/// Coefficient matrix C ((1+M)×K) of global slot `slot` in flat storage `data`.
template <int M, int K>
Eigen::Map<const Eigen::Matrix<double, 1 + M, K>> coefficient(const double* data, std::size_t slot) {
  return Eigen::Map<const Eigen::Matrix<double, 1 + M, K>>(data + slot * static_cast<std::size_t>((1 + M) * K));
}

/// Y(p) = Σ_s D_frame(s) C_s (3×K) at every point, converted to the output type by `convert`.
template <int M, int K, class Result, class Convert>
std::vector<Result> evaluate(const std::vector<std::size_t>& offsets, const std::vector<std::int32_t>& frames,
                             const double* data, const Eigen::VectorXd& q, Convert convert) {
  const std::vector<FrameMatrix<M>> D = frame_matrices<M>(q);
  const std::size_t count = offsets.size() - 1;
  std::vector<Result> out(count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, GRAIN), [&](const auto& range) {
    for (std::size_t p = range.begin(); p != range.end(); ++p) {
      Eigen::Matrix<double, 3, K> Y = Eigen::Matrix<double, 3, K>::Zero();
      for (std::size_t s = offsets[p]; s != offsets[p + 1]; ++s)
        Y.noalias() += D[static_cast<std::size_t>(frames[s])] * coefficient<M, K>(data, s);
      out[p] = convert(Y);
    }
  });
  return out;
}

/// F(p) = Σ_s D_frame(s) G_s at every point into `out`, reading D_i = [t_i | Q_i] straight from q (no frame
/// matrices stored, no allocation).
template <int M>
void deformation_gradients_into(const std::vector<std::size_t>& offsets, const std::vector<std::int32_t>& frames,
                                const double* data, const Eigen::VectorXd& q, std::span<Eigen::Matrix3d> out) {
  constexpr int N = 3 + 3 * M;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), GRAIN), [&](const auto& range) {
    for (std::size_t p = range.begin(); p != range.end(); ++p) {
      Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
      for (std::size_t s = offsets[p]; s != offsets[p + 1]; ++s) {
        const double* qi = q.data() + static_cast<Eigen::Index>(frames[s]) * N;
        const auto G = coefficient<M, 3>(data, s);
        const Eigen::Map<const Eigen::Vector3d> t(qi);
        const Eigen::Map<const Eigen::Matrix<double, 3, M, Eigen::RowMajor>> Q(qi + 3);
        F.noalias() += t * G.row(0);
        F.noalias() += Q * G.template bottomRows<M>();
      }
      out[p] = F;
    }
  });
}

/// gradient += Σ_s ∂(D C_s)/∂q ᵀ Ȳ over the slots of one point: ∂/∂D_i = Ȳ C_sᵀ.
template <int M, int K, class Gradient>
void add_transpose(std::size_t begin, std::size_t end, const std::vector<std::int32_t>& frames, const double* data,
                   const Eigen::Matrix<double, 3, K>& Y_bar, Gradient& gradient) {
  for (std::size_t s = begin; s != end; ++s) {
    const FrameMatrix<M> dD = Y_bar * coefficient<M, K>(data, s).transpose();
    add_frame_matrix_gradient<M>(dD, frames[s], gradient);
  }
}

/// Σ_p J(p)ᵀ Ȳ(p), deterministic (fixed split and reduction order) so results do not vary between runs.
template <int M, int K, class Input, class ToMatrix>
Eigen::VectorXd transpose_times(const std::vector<std::size_t>& offsets, const std::vector<std::int32_t>& frames,
                                const double* data, std::span<const Input> input, Eigen::Index dofs,
                                ToMatrix to_matrix) {
  const std::size_t count = offsets.size() - 1;
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, count, 4 * GRAIN), Eigen::VectorXd(Eigen::VectorXd::Zero(dofs)),
      [&](const tbb::blocked_range<std::size_t>& range, Eigen::VectorXd sum) {
        for (std::size_t p = range.begin(); p != range.end(); ++p)
          add_transpose<M, K>(offsets[p], offsets[p + 1], frames, data, to_matrix(input[p]), sum);
        return sum;
      },
      [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) -> Eigen::VectorXd { return a + b; });
}

/// [Π_0 | Π_1 | Π_2], 3×9, the layout of H's output Y.
Eigen::Matrix<double, 3, 9> stack(const DeformationGradientDerivative& Pi) {
  Eigen::Matrix<double, 3, 9> Y;
  Y << Pi[0], Pi[1], Pi[2];
  return Y;
}

} // namespace

std::vector<Eigen::Vector3d> LinearMap::points(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == dof_count(), "q has {} entries, the map has {} DOFs", q.size(), dof_count());
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return evaluate<Basis::MONOMIALS, 1, Eigen::Vector3d>(m_offsets, m_frames, m_phi.data(), q,
                                                          [](const Eigen::Vector3d& Y) { return Y; });
  });
}

std::vector<Eigen::Matrix3d> LinearMap::deformation_gradients(const Eigen::VectorXd& q) const {
  check_order(MapOrder::DEFORMATION_GRADIENT, "deformation_gradients");
  FRAMESIM_CHECK(q.size() == dof_count(), "q has {} entries, the map has {} DOFs", q.size(), dof_count());
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return evaluate<Basis::MONOMIALS, 3, Eigen::Matrix3d>(m_offsets, m_frames, m_G.data(), q,
                                                          [](const Eigen::Matrix3d& Y) { return Y; });
  });
}

void LinearMap::deformation_gradients(const Eigen::VectorXd& q, std::span<Eigen::Matrix3d> out) const {
  check_order(MapOrder::DEFORMATION_GRADIENT, "deformation_gradients");
  FRAMESIM_CHECK(q.size() == dof_count(), "q has {} entries, the map has {} DOFs", q.size(), dof_count());
  FRAMESIM_CHECK(out.size() == point_count(), "{} outputs for {} points", out.size(), point_count());
  with_basis(m_type, [&]<class Basis>(Basis) {
    deformation_gradients_into<Basis::MONOMIALS>(m_offsets, m_frames, m_G.data(), q, out);
  });
}

std::vector<DeformationGradientDerivative> LinearMap::deformation_gradient_derivatives(const Eigen::VectorXd& q) const {
  check_order(MapOrder::DEFORMATION_GRADIENT_DERIVATIVE, "deformation_gradient_derivatives");
  FRAMESIM_CHECK(q.size() == dof_count(), "q has {} entries, the map has {} DOFs", q.size(), dof_count());
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return evaluate<Basis::MONOMIALS, 9, DeformationGradientDerivative>(
        m_offsets, m_frames, m_H.data(), q, [](const Eigen::Matrix<double, 3, 9>& Y) {
          return DeformationGradientDerivative{Y.leftCols<3>(), Y.middleCols<3>(3), Y.rightCols<3>()};
        });
  });
}

Eigen::VectorXd LinearMap::points_transpose_times(std::span<const Eigen::Vector3d> f) const {
  FRAMESIM_CHECK(f.size() == point_count(), "{} forces for {} points", f.size(), point_count());
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return transpose_times<Basis::MONOMIALS, 1>(m_offsets, m_frames, m_phi.data(), f, dof_count(),
                                                [](const Eigen::Vector3d& v) { return v; });
  });
}

Eigen::VectorXd LinearMap::deformation_gradients_transpose_times(std::span<const Eigen::Matrix3d> P) const {
  check_order(MapOrder::DEFORMATION_GRADIENT, "deformation_gradients_transpose_times");
  FRAMESIM_CHECK(P.size() == point_count(), "{} stresses for {} points", P.size(), point_count());
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return transpose_times<Basis::MONOMIALS, 3>(m_offsets, m_frames, m_G.data(), P, dof_count(),
                                                [](const Eigen::Matrix3d& v) { return v; });
  });
}

Eigen::VectorXd
LinearMap::deformation_gradient_derivatives_transpose_times(std::span<const DeformationGradientDerivative> Pi) const {
  check_order(MapOrder::DEFORMATION_GRADIENT_DERIVATIVE, "deformation_gradient_derivatives_transpose_times");
  FRAMESIM_CHECK(Pi.size() == point_count(), "{} stress moments for {} points", Pi.size(), point_count());
  return with_basis(m_type, [&]<class Basis>(Basis) {
    return transpose_times<Basis::MONOMIALS, 9>(m_offsets, m_frames, m_H.data(), Pi, dof_count(), stack);
  });
}

void LinearMap::add_point_transpose_times(std::size_t point, const Eigen::Vector3d& f,
                                          Eigen::Ref<Eigen::VectorXd> gradient) const {
  FRAMESIM_DCHECK(gradient.size() == dof_count(), "gradient has {} entries, expected {}", gradient.size(), dof_count());
  with_basis(m_type, [&]<class Basis>(Basis) {
    add_transpose<Basis::MONOMIALS, 1>(m_offsets[point], m_offsets[point + 1], m_frames, m_phi.data(), f, gradient);
  });
}

void LinearMap::add_deformation_gradient_transpose_times(std::size_t point, const Eigen::Matrix3d& P,
                                                         Eigen::Ref<Eigen::VectorXd> gradient) const {
  check_order(MapOrder::DEFORMATION_GRADIENT, "add_deformation_gradient_transpose_times");
  FRAMESIM_DCHECK(gradient.size() == dof_count(), "gradient has {} entries, expected {}", gradient.size(), dof_count());
  with_basis(m_type, [&]<class Basis>(Basis) {
    add_transpose<Basis::MONOMIALS, 3>(m_offsets[point], m_offsets[point + 1], m_frames, m_G.data(), P, gradient);
  });
}

void LinearMap::add_deformation_gradient_derivative_transpose_times(std::size_t point,
                                                                    const DeformationGradientDerivative& Pi,
                                                                    Eigen::Ref<Eigen::VectorXd> gradient) const {
  check_order(MapOrder::DEFORMATION_GRADIENT_DERIVATIVE, "add_deformation_gradient_derivative_transpose_times");
  FRAMESIM_DCHECK(gradient.size() == dof_count(), "gradient has {} entries, expected {}", gradient.size(), dof_count());
  with_basis(m_type, [&]<class Basis>(Basis) {
    add_transpose<Basis::MONOMIALS, 9>(m_offsets[point], m_offsets[point + 1], m_frames, m_H.data(), stack(Pi),
                                       gradient);
  });
}

} // namespace framesim::kinematics
