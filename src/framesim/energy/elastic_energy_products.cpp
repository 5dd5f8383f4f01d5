// ElasticEnergy's matrix-free Hessian products (docs/design/018-matrix-free-newton.md).
#include <algorithm>
#include <array>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/constitutive/corotational.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/kinematics/monomial_basis.hpp"

namespace framesim::energy {

namespace {

/// Points per task of the tangents' pass.
constexpr std::size_t GRAIN = 256;

/// F of the frame field v at one point: Σ_slots [t_i | Q_i] G_i (kinematics/linear_map.hpp), N = 3 + 3M DOFs per
/// frame, G_i column-major (1+M)×3. `v`: the DOFs of frame `frames[a]` at v + frames[a]·N, or with `frames` null
/// those of slot a at v + a·N (a sample's gathered DOFs).
template <int M>
Eigen::Matrix3d point_deformation(const kinematics::LinearMap& map, std::size_t point, const double* v,
                                  const std::int32_t* frames) {
  constexpr int N = 3 + 3 * M;
  constexpr int SLOT = 3 * (1 + M);
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
  const int k = map.influence_count(point);
  const double* coefficients = k > 0 ? map.gradient_coefficients(point, 0) : nullptr; // slots are consecutive
  for (int a = 0; a < k; ++a) {
    const double* vi = v + static_cast<std::ptrdiff_t>(frames != nullptr ? frames[a] : a) * N;
    const Eigen::Map<const Eigen::Matrix<double, 1 + M, 3>> G(coefficients + a * SLOT);
    F.noalias() += Eigen::Map<const Eigen::Vector3d>(vi) * G.row(0);
    F.noalias() += Eigen::Map<const Eigen::Matrix<double, 3, M, Eigen::RowMajor>>(vi + 3) * G.template bottomRows<M>();
  }
  return F;
}

/// out += J_F(point)ᵀ vec(P): ∂/∂t_i = P G_i(0, :)ᵀ, ∂/∂Q_i = P G_i(1.., :)ᵀ; `out` addressed like point_deformation's
/// `v`.
template <int M>
void add_point_transpose(const kinematics::LinearMap& map, std::size_t point, const Eigen::Matrix3d& P, double* out,
                         const std::int32_t* frames) {
  constexpr int N = 3 + 3 * M;
  constexpr int SLOT = 3 * (1 + M);
  const int k = map.influence_count(point);
  const double* coefficients = k > 0 ? map.gradient_coefficients(point, 0) : nullptr;
  for (int a = 0; a < k; ++a) {
    double* oi = out + static_cast<std::ptrdiff_t>(frames != nullptr ? frames[a] : a) * N;
    const Eigen::Map<const Eigen::Matrix<double, 1 + M, 3>> G(coefficients + a * SLOT);
    Eigen::Map<Eigen::Vector3d>(oi).noalias() += P * G.row(0).transpose();
    Eigen::Map<Eigen::Matrix<double, 3, M, Eigen::RowMajor>>(oi + 3).noalias() +=
        P * G.template bottomRows<M>().transpose();
  }
}

} // namespace

void ElasticEnergy::add_hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                      const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(v.size() == dof_count() && out.size() == dof_count(), "{} and {} entries for {} DOFs", v.size(),
                 out.size(), dof_count());
  const bool project = m_project_psd || tangent == solve::Tangent::PROJECTED;
  // The stress first: for the corotational law its SVD gives the tangents (Newton has it already at this q).
  Workspace& ws = state(q, true);
  const std::size_t points = m_map.point_count();
  if (!ws.has_tangents || ws.projected_tangents != project) {
    // V_j ∂P/∂F, symmetrised as in the assembled Hessian (add_kronecker_hessian_blocks).
    ws.tangents.resize(points);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points, GRAIN), [&](const auto& range) {
      for (std::size_t j = range.begin(); j != range.end(); ++j) {
        const Matrix9d C = m_corotational
                               ? constitutive::Corotational::first_piola_derivative(ws.svd[j], m_laws[j].lame, project)
                               : m_laws[j].first_piola_derivative(ws.F[j], project);
        ws.tangents[j] = (0.5 * m_volumes[j]) * (C + C.transpose());
      }
    });
    ws.has_tangents = true;
    ws.projected_tangents = project;
  }
  // Per sample and point: dF = J_F,j v (F of the frame field v: F is linear and homogeneous in q), mixed like F
  // with reduced shear, dP = V_j ∂P/∂F : dF, and J_F,jᵀ dP, in the gradient's fixed partition of the samples
  // (the same bits for any number of threads).
  const std::size_t chunks = m_chunk_offsets.size() - 1;
  ws.gradients.resize(chunks);
  kinematics::with_basis(m_map.frame_type(), [&]<class Basis>(Basis) {
    constexpr int M = Basis::MONOMIALS;
    constexpr int N = 3 + 3 * M;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& range) {
      for (std::size_t c = range.begin(); c != range.end(); ++c) {
        Eigen::VectorXd& part = ws.gradients[c];
        part.setZero(dof_count());
        // A sample's points share its frames, in its slot order: their DOFs are gathered once into `local_v`, the
        // points' products summed into `local_out`, which is added to the chunk's vector once per sample.
        std::array<double, MAX_INFLUENCES*(3 + 3 * M)> local_v, local_out;
        for (std::size_t s = m_chunk_offsets[c]; s < m_chunk_offsets[c + 1]; ++s) {
          const std::size_t first = m_point_offsets[s];
          if (first == m_point_offsets[s + 1])
            continue;
          const int k = m_map.influence_count(first);
          const std::int32_t* frames = m_map.frames(first);
          const auto width = static_cast<std::size_t>(k) * N;
          for (int a = 0; a < k; ++a)
            std::copy_n(v.data() + static_cast<std::ptrdiff_t>(frames[a]) * N, N, local_v.data() + a * N);
          std::fill_n(local_out.data(), width, 0.0);
          Eigen::Matrix3d centre_dF = Eigen::Matrix3d::Zero();
          Eigen::Matrix3d centre = Eigen::Matrix3d::Zero();
          if (m_reduced_shear)
            centre_dF = point_deformation<M>(m_centre_map, s, v.data(), m_centre_map.frames(s));
          for (std::size_t j = first; j < m_point_offsets[s + 1]; ++j) {
            FRAMESIM_DCHECK(m_map.influence_count(j) == k && std::equal(frames, frames + k, m_map.frames(j)),
                            "point {} has other frames than its sample {}", j, s);
            Eigen::Matrix3d dF = point_deformation<M>(m_map, j, local_v.data(), nullptr);
            if (m_reduced_shear)
              dF += shear_part(centre_dF - dF);
            const Vector9d p = ws.tangents[j].lazyProduct(flatten(dF)); // unrolled, not a gemv call
            Eigen::Matrix3d dP = unflatten(p);
            if (m_reduced_shear) {
              const Eigen::Matrix3d S = shear_part(dP);
              centre += S;
              dP -= S;
            }
            add_point_transpose<M>(m_map, j, dP, local_out.data(), nullptr);
          }
          for (int a = 0; a < k; ++a) {
            double* to = part.data() + static_cast<std::ptrdiff_t>(frames[a]) * N;
            for (int i = 0; i < N; ++i)
              to[i] += local_out[static_cast<std::size_t>(a * N + i)];
          }
          if (m_reduced_shear)
            add_point_transpose<M>(m_centre_map, s, centre, part.data(), m_centre_map.frames(s));
        }
      }
    });
  });
  for (std::size_t c = 0; c < chunks; ++c)
    out.noalias() += weight * ws.gradients[c];
}

} // namespace framesim::energy
