#include "framesim/energy/elastic_energy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "framesim/constitutive/corotational.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/hessian_blocks.hpp"
#include "framesim/energy/integration_points.hpp"
#include "framesim/kinematics/monomial_basis.hpp"
#include "framesim/quadrature/cubature.hpp"

namespace framesim::energy {
namespace {

constexpr std::size_t GRAIN = 256;
/// Sample chunks of the Hessian assembly: each holds a whole block array, so as many as this machine has cores.
constexpr std::size_t HESSIAN_CHUNKS = 2;
/// Block values per task of the element-wise passes over the Hessian's blocks (sum of chunks, scatter).
constexpr std::size_t VALUE_GRAIN = 1 << 15;

/// S as a 9×9 operator on row-major vec(F) (core/tensor_layout.hpp): an orthogonal projection, S = Sᵀ.
Matrix9d shear_projection() {
  Matrix9d S = Matrix9d::Zero();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != c) {
        S(3 * r + c, 3 * r + c) = 0.5;
        S(3 * r + c, 3 * c + r) = 0.5;
      }
  return S;
}

} // namespace

Eigen::Matrix3d ElasticEnergy::shear_part(const Eigen::Matrix3d& X) {
  Eigen::Matrix3d S = 0.5 * (X + X.transpose());
  S.diagonal().setZero();
  return S;
}

ElasticEnergy::ElasticEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                             std::span<const quadrature::Sample> samples, const ElasticEnergyOptions& options)
    : m_reduced_shear(options.moment_integration && options.reduced_shear), m_project_psd(options.project_psd) {
  if (!(options.rigid_stiffening > 0.0) || !std::isfinite(options.rigid_stiffening))
    throw InputError(fmt::format("elastic energy: rigid_stiffening = {}: must be a finite number > 0 (1 = off)",
                                 options.rigid_stiffening));
  FRAMESIM_CHECK(options.sample_cubature.empty() || options.sample_cubature.size() == samples.size(),
                 "{} cubature flags for {} samples", options.sample_cubature.size(), samples.size());
  std::vector<kinematics::PointInfluences> points;
  points.reserve(samples.size() * (options.moment_integration ? 6 : 1));
  m_laws.reserve(points.capacity());
  m_volumes.reserve(points.capacity());
  // Rigid samples get E_r = max(E, factor · min(E, E_stiff)), E_stiff the stiffest deformable sample's E: rigid
  // relative to everything that deforms, without compounding with a region that is much stiffer already (factor · E
  // of a 1e11 Pa grip next to 1e5–1e7 Pa material would be 1e17 Pa, and the round-off of its stress would then
  // floor the gradient norm Newton can reach).
  double stiffest = 0.0;
  for (const quadrature::Sample& sample : samples)
    if (sample.rigid_frame < 0)
      stiffest = std::max(stiffest, sample.youngs_modulus);
  if (!(stiffest > 0.0))
    stiffest = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const quadrature::Sample& sample = samples[s];
    const auto rigid = static_cast<std::size_t>(sample.rigid_frame);
    if (sample.rigid_frame >= 0 && rigid < options.rigid_frames.size() && options.rigid_frames[rigid] != 0) {
      m_point_offsets.push_back(points.size()); // moves rigidly: no integration point
      continue;
    }
    const double E_s = sample.youngs_modulus;
    const double stiffening = sample.rigid_frame >= 0 && E_s > 0.0
                                  ? std::max(E_s, options.rigid_stiffening * std::min(E_s, stiffest)) / E_s
                                  : 1.0;
    const auto add = [&](const Eigen::Vector3d& p, const std::vector<shape_functions::Influence>& influences, double E,
                         double nu, double V) {
      points.push_back({p, influences});
      m_laws.push_back(constitutive::ConstitutiveLaw::from_youngs_modulus(options.law, stiffening * E, nu));
      m_volumes.push_back(V);
      m_point_sample.push_back(static_cast<std::int32_t>(s));
    };
    for_each_integration_point(sample, s, options, add);
    m_point_offsets.push_back(points.size());
  }
  m_map = kinematics::LinearMap(type, frame_rest_positions, points, kinematics::MapOrder::DEFORMATION_GRADIENT);
  if (m_reduced_shear) {
    std::vector<kinematics::PointInfluences> centres(samples.size());
    for (std::size_t s = 0; s < samples.size(); ++s)
      centres[s] = {samples[s].position, samples[s].influences};
    m_centre_map =
        kinematics::LinearMap(type, frame_rest_positions, centres, kinematics::MapOrder::DEFORMATION_GRADIENT);
  }

  for (std::size_t j = 0; j < m_map.point_count(); ++j)
    FRAMESIM_CHECK(m_map.influence_count(j) <= MAX_INFLUENCES, "integration point {} has {} influences (at most {})", j,
                   m_map.influence_count(j), MAX_INFLUENCES);
  partition_samples();
  m_corotational = std::all_of(m_laws.begin(), m_laws.end(), [](const constitutive::ConstitutiveLaw& law) {
    return law.kind == constitutive::LawKind::COROTATIONAL;
  });
  m_constant_tangent = std::all_of(m_laws.begin(), m_laws.end(), [](const constitutive::ConstitutiveLaw& law) {
    return law.kind == constitutive::LawKind::LINEAR; // C constant and PSD: projected = exact
  });
}

void ElasticEnergy::build_hessian_structure() const {
  if (m_hessian_ready)
    return;
  m_hessian_ready = true;
  const std::size_t sample_total = sample_count();
  // Every point of a sample has the sample's frames in the sample's order: the pattern and the block indices are
  // per sample, shared by its points. A sample with the same frames, in the same order, as the last sample that got
  // its own block indices shares them too (m_pair_offsets[s] points at that sample's): the FEM's n³ Gauss points of
  // an element, whose k² indices per point were most of the FEM's memory (3.2 kB per Gauss point with 20 nodes).
  const auto same_frames = [&](std::size_t s, std::size_t t) {
    const std::size_t i = m_point_offsets[s];
    const std::size_t j = m_point_offsets[t];
    const int k = m_map.influence_count(i);
    return k == m_map.influence_count(j) && std::equal(m_map.frames(i), m_map.frames(i) + k, m_map.frames(j));
  };
  std::vector<std::size_t> owners; // the samples that own their block indices
  for (std::size_t s = 0; s < sample_total; ++s)
    if (m_point_offsets[s + 1] > m_point_offsets[s] && (owners.empty() || !same_frames(owners.back(), s)))
      owners.push_back(s);
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (const std::size_t s : owners) {
    const std::size_t j = m_point_offsets[s];
    for (int a = 0; a < m_map.influence_count(j); ++a)
      for (int b = a + 1; b < m_map.influence_count(j); ++b)
        pairs.emplace_back(m_map.frame(j, a), m_map.frame(j, b));
  }
  m_pattern = BlockPattern(m_map.frame_count(), kinematics::dof_count(m_map.frame_type()), pairs);
  pairs = {};
  m_pair_offsets.assign(sample_total + 1, 0);
  std::size_t owner = 0; // index into owners
  for (std::size_t s = 0; s < sample_total; ++s) {
    if (owner < owners.size() && owners[owner] == s) {
      m_pair_offsets[s] = m_pair_blocks.size();
      const std::size_t j = m_point_offsets[s];
      const int k = m_map.influence_count(j);
      for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a)
          m_pair_blocks.push_back(m_pattern.block(m_map.frame(j, a), m_map.frame(j, b)));
      ++owner;
    } else {
      // No points (no blocks), or the frames of the last owner before s.
      m_pair_offsets[s] = owner > 0 ? m_pair_offsets[owners[owner - 1]] : 0;
    }
  }
  m_pair_offsets[sample_total] = m_pair_blocks.size();
  m_csc_index = m_pattern.assembled_positions();
  if (!m_reduced_shear) {
    // The Kronecker assembly writes its blocks in the row-interleaved DOF order (energy/hessian_blocks.hpp): fold
    // that permutation into the block values' positions in the assembled matrix, once.
    const int n = m_pattern.block_size();
    const int monomials = n / 3 - 1;
    const auto n2 = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    std::vector<std::int32_t> frame_order = std::move(m_csc_index);
    m_csc_index.resize(frame_order.size());
    for (std::size_t b = 0; b < m_pattern.block_count(); ++b)
      for (int col = 0; col < n; ++col)
        for (int row = 0; row < n; ++row)
          m_csc_index[b * n2 + static_cast<std::size_t>(col * n + row)] =
              frame_order[b * n2 + static_cast<std::size_t>(frame_dof_of_interleaved(monomials, col) * n +
                                                            frame_dof_of_interleaved(monomials, row))];
  }
}

void ElasticEnergy::partition_samples() {
  // Contiguous sample ranges of about equal point counts; the partition depends on the samples only.
  const std::size_t points = m_map.point_count();
  const std::size_t chunks = std::clamp<std::size_t>(points / 256, 1, HESSIAN_CHUNKS);
  m_chunk_offsets.assign(1, 0);
  for (std::size_t c = 1; c < chunks; ++c) {
    const std::size_t target = points * c / chunks;
    std::size_t s = m_chunk_offsets.back();
    while (s < sample_count() && m_point_offsets[s] < target)
      ++s;
    m_chunk_offsets.push_back(s);
  }
  m_chunk_offsets.push_back(sample_count());
}

ElasticEnergy::Workspace& ElasticEnergy::state(const Eigen::VectorXd& q, bool stress) const {
  FRAMESIM_CHECK(q.size() == dof_count(), "q has {} entries, the energy has {} DOFs", q.size(), dof_count());
  Workspace& ws = m_workspace;
  const std::size_t points = m_map.point_count();
  if (ws.q.size() != q.size() || ws.q != q) {
    ws.q = q;
    ws.has_stress = false;
    ws.has_tangents = false;
    ws.F.resize(points);
    m_map.deformation_gradients(q, ws.F);
    if (m_reduced_shear) {
      ws.centre_F.resize(sample_count());
      m_centre_map.deformation_gradients(q, ws.centre_F);
      for (std::size_t j = 0; j < points; ++j)
        ws.F[j] += shear_part(ws.centre_F[static_cast<std::size_t>(m_point_sample[j])] - ws.F[j]);
    }
  }
  if (stress && !ws.has_stress) {
    ws.psi.resize(points);
    ws.P.resize(points);
    if (m_corotational)
      ws.svd.resize(points);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points, GRAIN), [&](const auto& range) {
      for (std::size_t j = range.begin(); j != range.end(); ++j) {
        const constitutive::StressEvaluation e =
            m_corotational ? constitutive::Corotational::energy_and_stress(ws.F[j], m_laws[j].lame, ws.svd[j])
                           : m_laws[j].energy_and_stress(ws.F[j]);
        ws.psi[j] = m_volumes[j] * e.psi;
        ws.P[j] = m_volumes[j] * e.P;
      }
    });
    ws.has_stress = true;
  }
  return ws;
}

ElasticEnergy::SampleStiffness ElasticEnergy::sample_stiffness(std::size_t s) const {
  FRAMESIM_CHECK(s < sample_count(), "sample {} of {}", s, sample_count());
  SampleStiffness out;
  const std::size_t first = m_point_offsets[s];
  if (first == m_point_offsets[s + 1])
    return out;
  const int k = m_map.influence_count(first);
  const int n = kinematics::dof_count(m_map.frame_type());
  out.frames.assign(m_map.frames(first), m_map.frames(first) + k);
  out.K = Eigen::MatrixXd::Zero(k * n, k * n);
  const Matrix9d S = shear_projection();
  std::vector<kinematics::DeformationGradientBlock> B(static_cast<std::size_t>(k));
  for (std::size_t j = first; j < m_point_offsets[s + 1]; ++j) {
    const Matrix9d C = m_volumes[j] * m_laws[j].first_piola_derivative(Eigen::Matrix3d::Identity());
    for (int a = 0; a < k; ++a) {
      auto& Ba = B[static_cast<std::size_t>(a)];
      Ba = m_map.deformation_gradient_block(j, a);
      if (m_reduced_shear) // ∂F'/∂q_a = (I − S) J_a + S J_a,centre, as in the Hessian
        Ba += S * (m_centre_map.deformation_gradient_block(s, a) - Ba);
    }
    for (int b = 0; b < k; ++b) {
      const kinematics::DeformationGradientBlock CB = C * B[static_cast<std::size_t>(b)];
      for (int a = 0; a < k; ++a)
        out.K.block(a * n, b * n, n, n).noalias() += B[static_cast<std::size_t>(a)].transpose() * CB;
    }
  }
  return out;
}

std::vector<double> ElasticEnergy::sample_energies(const Eigen::VectorXd& q) const {
  const Workspace& ws = state(q, true);
  std::vector<double> e(sample_count());
  for (std::size_t s = 0; s < e.size(); ++s) {
    double sum = 0.0;
    for (std::size_t j = m_point_offsets[s]; j < m_point_offsets[s + 1]; ++j)
      sum += ws.psi[j];
    e[s] = sum;
  }
  return e;
}

double ElasticEnergy::value(const Eigen::VectorXd& q) const {
  const Workspace& ws = state(q, true);
  // Deterministic so that the line search sees the same value for the same q on any thread count.
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, sample_count(), GRAIN), 0.0,
      [&](const auto& range, double sum) {
        for (std::size_t s = range.begin(); s != range.end(); ++s) {
          double sample = 0.0;
          for (std::size_t j = m_point_offsets[s]; j < m_point_offsets[s + 1]; ++j)
            sample += ws.psi[j];
          sum += sample;
        }
        return sum;
      },
      [](double a, double b) { return a + b; });
}

Eigen::VectorXd ElasticEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

void ElasticEnergy::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  FRAMESIM_CHECK(g.size() == dof_count(), "gradient has {} entries, the energy has {} DOFs", g.size(), dof_count());
  const Workspace& ws = state(q, true);
  add_transpose_times(ws.P, weight, g);
}

void ElasticEnergy::add_transpose_times(std::span<const Eigen::Matrix3d> M, double weight, Eigen::VectorXd& out) const {
  Workspace& ws = m_workspace;
  const std::size_t chunks = m_chunk_offsets.size() - 1;
  ws.gradients.resize(chunks);
  // J_Fᵀ vec(M) per chunk of samples into its own vector, the chunks then summed in order: the same bits for any
  // number of threads. With reduced shear, ∂F_j'/∂q = (I − S) J_F,j + S J_F,s: the shear part of each point's
  // matrix goes to its sample's centre.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& range) {
    for (std::size_t c = range.begin(); c != range.end(); ++c) {
      Eigen::VectorXd& part = ws.gradients[c];
      part.setZero(dof_count());
      for (std::size_t s = m_chunk_offsets[c]; s < m_chunk_offsets[c + 1]; ++s) {
        Eigen::Matrix3d centre = Eigen::Matrix3d::Zero();
        for (std::size_t j = m_point_offsets[s]; j < m_point_offsets[s + 1]; ++j) {
          if (m_reduced_shear) {
            const Eigen::Matrix3d S = shear_part(M[j]);
            centre += S;
            m_map.add_deformation_gradient_transpose_times(j, M[j] - S, part);
          } else {
            m_map.add_deformation_gradient_transpose_times(j, M[j], part);
          }
        }
        if (m_reduced_shear)
          m_centre_map.add_deformation_gradient_transpose_times(s, centre, part);
      }
    }
  });
  for (std::size_t c = 0; c < chunks; ++c)
    out.noalias() += weight * ws.gradients[c];
}

const std::vector<double>& ElasticEnergy::hessian_blocks(const Eigen::VectorXd& q, bool project) const {
  build_hessian_structure();
  if (m_constant_tangent && m_workspace.constant_blocks)
    return m_workspace.blocks[0];
  Workspace& ws = state(q, false);
  const std::vector<Eigen::Matrix3d>& F = ws.F;
  // ∂P/∂F at point j; for the corotational law from the SVD the stress at this q computed (Newton asks for the
  // energy and the gradient at a q before its Hessian): the same bits as from F.
  const bool reuse_svd = m_corotational && ws.has_stress;
  const auto tangent = [&](std::size_t j) -> Matrix9d {
    if (reuse_svd)
      return constitutive::Corotational::first_piola_derivative(ws.svd[j], m_laws[j].lame, project);
    return m_laws[j].first_piola_derivative(F[j], project);
  };
  // A fixed partition of the samples into chunks (partition_samples), each accumulated in order into its own block
  // array, the arrays then summed in chunk order: the same bits for any number of threads, no races.
  const std::size_t chunks = m_chunk_offsets.size() - 1;
  ws.blocks.resize(chunks);
  ws.kronecker.resize(chunks);
  ws.sample_blocks.resize(chunks);
  ws.local_pairs.resize(chunks);
  const auto for_each_sample = [&](auto&& per_sample) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& range) {
      for (std::size_t c = range.begin(); c != range.end(); ++c) {
        ws.blocks[c].assign(m_pattern.value_count(), 0.0);
        for (std::size_t s = m_chunk_offsets[c]; s < m_chunk_offsets[c + 1]; ++s)
          per_sample(c, s, ws.blocks[c].data());
      }
    });
  };
  if (!m_reduced_shear) {
    // J_aᵀ C J_b from the Kronecker structure of the Jacobians (energy/hessian_blocks.hpp), upper blocks only.
    kinematics::with_basis(m_map.frame_type(), [&]<class Basis>(Basis) {
      constexpr int M = Basis::MONOMIALS;
      constexpr std::size_t N2 = static_cast<std::size_t>(3 + 3 * M) * static_cast<std::size_t>(3 + 3 * M);
      for_each_sample([&](std::size_t c, std::size_t s, double* total) {
        std::vector<double>& workspace = ws.kronecker[c];
        std::vector<double>& local = ws.sample_blocks[c];
        std::array<const double*, MAX_INFLUENCES> G{};
        const std::int64_t* pair = m_pair_blocks.data() + m_pair_offsets[s];
        const std::size_t first = m_point_offsets[s];
        const std::size_t points = m_point_offsets[s + 1] - first;
        const int k = points > 0 ? m_map.influence_count(first) : 0;
        const auto kk = static_cast<std::size_t>(k) * static_cast<std::size_t>(k);
        // Several cubature points: accumulate the sample's blocks in a small local array (k² blocks, in cache)
        // and add them to the large block array once, instead of once per point (the large array of 1,000 frames
        // is 70 MB, and its blocks were the memory traffic of the assembly).
        const bool gather = points > 1;
        if (gather) {
          local.assign(kk * N2, 0.0);
          std::vector<std::int64_t>& local_pair = ws.local_pairs[c];
          local_pair.resize(kk);
          for (std::size_t i = 0; i < kk; ++i)
            local_pair[i] = static_cast<std::int64_t>(i);
        }
        const std::int64_t* target_pair = gather ? ws.local_pairs[c].data() : pair;
        double* target = gather ? local.data() : total;
        if (workspace.size() < kronecker_workspace_size<M>(k))
          workspace.resize(kronecker_workspace_size<M>(k));
        for (std::size_t j = first; j < first + points; ++j) {
          const Matrix9d C = m_volumes[j] * tangent(j);
          for (int a = 0; a < k; ++a)
            G[static_cast<std::size_t>(a)] = m_map.gradient_coefficients(j, a);
          add_kronecker_hessian_blocks<M>(C, G.data(), m_map.frames(j), k, target_pair, target, workspace.data());
        }
        if (gather) {
          // The kernel wrote the upper pairs (frames[a] <= frames[b]) at local index b·k + a.
          const std::int32_t* frames = m_map.frames(first);
          for (int i = 0; i < k; ++i)
            for (int jj = i; jj < k; ++jj) {
              const int a = frames[i] <= frames[jj] ? i : jj;
              const int b = a == i ? jj : i;
              const std::size_t slot =
                  static_cast<std::size_t>(b) * static_cast<std::size_t>(k) + static_cast<std::size_t>(a);
              const double* from = local.data() + slot * N2;
              double* to = total + static_cast<std::size_t>(pair[slot]) * N2;
              for (std::size_t e = 0; e < N2; ++e)
                to[e] += from[e];
            }
        }
      });
    });
  } else {
    // Reduced shear mixes the point's and the centre's F per component, which breaks the Kronecker structure:
    // dense blocks ∂F'/∂q_a = (I − S) J_a + S J_a,centre.
    const int n = kinematics::dof_count(m_map.frame_type());
    const std::size_t n2 = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    const Matrix9d S = shear_projection();
    ws.dense_blocks.resize(chunks);
    for_each_sample([&](std::size_t c, std::size_t s, double* total) {
      if (m_point_offsets[s] == m_point_offsets[s + 1])
        return; // no integration point (a sample of a rigid frame's region)
      std::vector<kinematics::DeformationGradientBlock>& B = ws.dense_blocks[c];
      B.resize(static_cast<std::size_t>(m_map.influence_count(m_point_offsets[s])));
      const std::int64_t* pair = m_pair_blocks.data() + m_pair_offsets[s];
      for (std::size_t j = m_point_offsets[s]; j < m_point_offsets[s + 1]; ++j) {
        const Matrix9d C = m_volumes[j] * tangent(j);
        const int k = m_map.influence_count(j);
        for (int a = 0; a < k; ++a) {
          auto& Ba = B[static_cast<std::size_t>(a)];
          Ba = m_map.deformation_gradient_block(j, a);
          Ba += S * (m_centre_map.deformation_gradient_block(s, a) - Ba);
        }
        for (int b = 0; b < k; ++b) {
          const kinematics::DeformationGradientBlock CB = C * B[static_cast<std::size_t>(b)];
          for (int a = 0; a < k; ++a) {
            Eigen::Map<Eigen::MatrixXd> block(total + static_cast<std::size_t>(pair[b * k + a]) * n2, n, n);
            block.noalias() += B[static_cast<std::size_t>(a)].transpose() * CB;
          }
        }
      }
    });
  }
  std::vector<double>& total = ws.blocks[0];
  if (chunks > 1)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, total.size(), VALUE_GRAIN), [&](const auto& range) {
      for (std::size_t c = 1; c < chunks; ++c) // in chunk order: the same bits for any number of threads
        for (std::size_t i = range.begin(); i != range.end(); ++i)
          total[i] += ws.blocks[c][i];
    });
  if (!m_reduced_shear)
    m_pattern.mirror_upper(total);
  ws.constant_blocks = m_constant_tangent;
  if (m_constant_tangent) {
    // The constant Hessian is kept in blocks[0] and never assembled again: the other chunks' arrays and the
    // kernels' workspaces are not needed any more (each chunk array is as large as the Hessian's values).
    for (std::size_t c = 1; c < ws.blocks.size(); ++c)
      ws.blocks[c] = {}; // (the vector of arrays stays: `total` refers to its first element)
    ws.kronecker = {};
    ws.sample_blocks = {};
    ws.local_pairs = {};
    ws.dense_blocks = {};
  }
  return total;
}

Eigen::SparseMatrix<double> ElasticEnergy::hessian(const Eigen::VectorXd& q) const {
  const std::vector<double>& blocks = hessian_blocks(q, m_project_psd);
  Eigen::SparseMatrix<double> H = hessian_pattern();
  double* values = H.valuePtr();
  for (std::size_t i = 0; i < blocks.size(); ++i)
    values[m_csc_index[i]] = blocks[i];
  return H;
}

Eigen::SparseMatrix<double> ElasticEnergy::hessian_pattern() const {
  build_hessian_structure();
  return m_pattern.assemble(std::vector<double>(m_pattern.value_count(), 0.0));
}

void ElasticEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                       std::span<const std::int32_t> slots, std::span<double> values) const {
  build_hessian_structure();
  FRAMESIM_CHECK(slots.size() == m_pattern.value_count(), "{} slots for a Hessian pattern of {} entries", slots.size(),
                 m_pattern.value_count());
  const std::vector<double>& blocks = hessian_blocks(q, m_project_psd || tangent == solve::Tangent::PROJECTED);
  const std::int32_t* csc = m_csc_index.data();
  double* out = values.data();
  // Distinct entries have distinct slots (a scatter map embeds one pattern in another): no two ranges write the
  // same value.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size(), VALUE_GRAIN), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const std::int32_t slot = slots[static_cast<std::size_t>(csc[i])];
      if (slot >= 0)
        out[slot] += weight * blocks[i];
    }
  });
}

} // namespace framesim::energy
