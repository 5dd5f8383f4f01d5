#include "framesim/energy/elastic_energy.hpp"

#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "framesim/core/error.hpp"

namespace framesim::energy {
namespace {

constexpr std::size_t GRAIN = 256;

std::vector<kinematics::PointInfluences> sample_points(std::span<const quadrature::Sample> samples) {
  std::vector<kinematics::PointInfluences> points(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s)
    points[s] = {samples[s].position, samples[s].influences};
  return points;
}

} // namespace

ElasticEnergy::ElasticEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                             std::span<const quadrature::Sample> samples, const ElasticEnergyOptions& options)
    : m_map(type, frame_rest_positions, sample_points(samples), kinematics::MapOrder::DEFORMATION_GRADIENT),
      m_project_psd(options.project_psd) {
  m_laws.reserve(samples.size());
  m_volumes.reserve(samples.size());
  for (const quadrature::Sample& s : samples) {
    m_laws.push_back(
        constitutive::ConstitutiveLaw::from_youngs_modulus(options.law, s.youngs_modulus, s.poisson_ratio));
    m_volumes.push_back(s.volume);
  }
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (std::size_t s = 0; s < samples.size(); ++s)
    for (int a = 0; a < m_map.influence_count(s); ++a)
      for (int b = a + 1; b < m_map.influence_count(s); ++b)
        pairs.emplace_back(m_map.frame(s, a), m_map.frame(s, b));
  m_pattern = BlockPattern(m_map.frame_count(), kinematics::dof_count(type), pairs);
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const int k = m_map.influence_count(s);
    for (int b = 0; b < k; ++b)
      for (int a = 0; a < k; ++a)
        m_pair_blocks.push_back(m_pattern.block(m_map.frame(s, a), m_map.frame(s, b)));
    m_pair_offsets.push_back(m_pair_blocks.size());
  }
}

std::vector<double> ElasticEnergy::sample_energies(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Matrix3d> F = m_map.deformation_gradients(q);
  std::vector<double> e(F.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, F.size(), GRAIN), [&](const auto& range) {
    for (std::size_t s = range.begin(); s != range.end(); ++s)
      e[s] = m_volumes[s] * m_laws[s].energy_density(F[s]);
  });
  return e;
}

double ElasticEnergy::value(const Eigen::VectorXd& q) const {
  const std::vector<double> e = sample_energies(q);
  // Deterministic so that the line search sees the same value for the same q on any thread count.
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, e.size(), GRAIN), 0.0,
      [&](const auto& range, double sum) {
        for (std::size_t s = range.begin(); s != range.end(); ++s)
          sum += e[s];
        return sum;
      },
      [](double a, double b) { return a + b; });
}

Eigen::VectorXd ElasticEnergy::gradient(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Matrix3d> F = m_map.deformation_gradients(q);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, F.size(), GRAIN), [&](const auto& range) {
    for (std::size_t s = range.begin(); s != range.end(); ++s)
      F[s] = m_volumes[s] * m_laws[s].first_piola(F[s]);
  });
  return m_map.deformation_gradients_transpose_times(F);
}

Eigen::SparseMatrix<double> ElasticEnergy::hessian(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Matrix3d> F = m_map.deformation_gradients(q);
  const int n = kinematics::dof_count(m_map.frame_type());
  const std::size_t n2 = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  tbb::enumerable_thread_specific<std::vector<double>> local(
      [&] { return std::vector<double>(m_pattern.value_count(), 0.0); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, F.size(), GRAIN), [&](const auto& range) {
    std::vector<double>& blocks = local.local();
    std::vector<kinematics::DeformationGradientBlock> B;
    for (std::size_t s = range.begin(); s != range.end(); ++s) {
      const Matrix9d C = m_volumes[s] * m_laws[s].first_piola_derivative(F[s], m_project_psd);
      const int k = m_map.influence_count(s);
      B.resize(static_cast<std::size_t>(k));
      for (int a = 0; a < k; ++a)
        B[static_cast<std::size_t>(a)] = m_map.deformation_gradient_block(s, a);
      const std::int64_t* pair = m_pair_blocks.data() + m_pair_offsets[s];
      for (int b = 0; b < k; ++b) {
        const kinematics::DeformationGradientBlock CB = C * B[static_cast<std::size_t>(b)];
        for (int a = 0; a < k; ++a) {
          Eigen::Map<Eigen::MatrixXd> block(blocks.data() + static_cast<std::size_t>(pair[b * k + a]) * n2, n, n);
          block.noalias() += B[static_cast<std::size_t>(a)].transpose() * CB;
        }
      }
    }
  });
  std::vector<double> total(m_pattern.value_count(), 0.0);
  for (const std::vector<double>& blocks : local)
    for (std::size_t i = 0; i < total.size(); ++i)
      total[i] += blocks[i];
  return m_pattern.assemble(total);
}

} // namespace framesim::energy
