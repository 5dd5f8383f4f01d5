#include "framesim/energy/dqs_elastic_energy.hpp"

#include <cmath>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/energy/integration_points.hpp"

namespace framesim::energy {

namespace {

constexpr std::size_t GRAIN = 32;

Eigen::Matrix<double, 9, 1> vec(const Eigen::Matrix3d& P) {
  Eigen::Matrix<double, 9, 1> v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      v[3 * r + c] = P(r, c);
  return v;
}

} // namespace

DqsElasticEnergy::DqsElasticEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                   std::span<const std::uint8_t> rigid, std::span<const quadrature::Sample> samples,
                                   const ElasticEnergyOptions& options)
    : m_project_psd(options.project_psd) {
  if (options.moment_integration && options.reduced_shear)
    throw InputError("elastic energy: reduced shear integration cannot be combined with dual-quaternion blending");
  FRAMESIM_CHECK(options.sample_cubature.empty() || options.sample_cubature.size() == samples.size(),
                 "{} cubature flags for {} samples", options.sample_cubature.size(), samples.size());
  std::vector<kinematics::PointInfluences> points;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const quadrature::Sample& sample = samples[s];
    FRAMESIM_CHECK(sample.rigid_frame < 0, "sample {} lies in the region of frame {}", s, sample.rigid_frame);
    const auto add = [&](const Eigen::Vector3d& p, const std::vector<shape_functions::Influence>& influences, double E,
                         double nu, double V) {
      points.push_back({p, influences});
      m_laws.push_back(constitutive::ConstitutiveLaw::from_youngs_modulus(options.law, E, nu));
      m_volumes.push_back(V);
    };
    for_each_integration_point(sample, s, options, add);
    m_point_offsets.push_back(points.size());
  }
  m_map = kinematics::DqsMap(type, frame_rest_positions, rigid, points);
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (std::size_t j = 0; j < m_map.point_count(); ++j)
    for (const std::int32_t a : m_map.frames(j))
      for (const std::int32_t b : m_map.frames(j))
        pairs.emplace_back(a, b);
  m_pattern = BlockPattern(m_map.frame_count(), kinematics::dof_count(type), pairs);
  m_positions = m_pattern.assembled_positions();
}

std::vector<double> DqsElasticEnergy::point_energies(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Matrix3d> F = m_map.deformation_gradients(q);
  std::vector<double> e(F.size());
  for (std::size_t j = 0; j < F.size(); ++j)
    e[j] = m_volumes[j] * m_laws[j].energy_density(F[j]);
  return e;
}

double DqsElasticEnergy::value(const Eigen::VectorXd& q) const {
  double total = 0.0;
  for (const double e : point_energies(q))
    total += e;
  return total;
}

std::vector<double> DqsElasticEnergy::sample_energies(const Eigen::VectorXd& q) const {
  const std::vector<double> e = point_energies(q);
  std::vector<double> out(sample_count(), 0.0);
  for (std::size_t s = 0; s < out.size(); ++s)
    for (std::size_t j = m_point_offsets[s]; j < m_point_offsets[s + 1]; ++j)
      out[s] += e[j];
  return out;
}

Eigen::VectorXd DqsElasticEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

void DqsElasticEnergy::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  FRAMESIM_CHECK(g.size() == dof_count(), "gradient of {} entries for {} DOFs", g.size(), dof_count());
  const std::vector<kinematics::RigidTransform> states = m_map.rigid_states(q);
  const int N = kinematics::dof_count(m_map.frame_type());
  // Per point, then summed in point order: the same bits for any number of threads.
  std::vector<std::vector<Eigen::VectorXd>> parts(m_map.point_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, parts.size(), GRAIN),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      kinematics::DqsMap::Evaluation e;
                      for (std::size_t j = r.begin(); j != r.end(); ++j) {
                        m_map.evaluate(j, states, q, true, e);
                        const Eigen::Matrix<double, 9, 1> P = m_volumes[j] * vec(m_laws[j].first_piola(e.F));
                        parts[j].resize(e.gradient_blocks.size());
                        for (std::size_t s = 0; s < e.gradient_blocks.size(); ++s)
                          parts[j][s] = e.gradient_blocks[s].transpose() * P;
                      }
                    });
  for (std::size_t j = 0; j < parts.size(); ++j) {
    const std::vector<std::int32_t>& frames = m_map.frames(j);
    for (std::size_t s = 0; s < frames.size(); ++s)
      g.segment(static_cast<Eigen::Index>(frames[s]) * N, N) += weight * parts[j][s];
  }
}

std::vector<double> DqsElasticEnergy::hessian_blocks(const Eigen::VectorXd& q, bool project) const {
  const std::vector<kinematics::RigidTransform> states = m_map.rigid_states(q);
  const int N = kinematics::dof_count(m_map.frame_type());
  const auto n2 = static_cast<std::size_t>(N) * static_cast<std::size_t>(N);
  // Per point its slot-pair blocks, then summed in point order.
  std::vector<std::vector<Eigen::MatrixXd>> parts(m_map.point_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, parts.size(), GRAIN),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      kinematics::DqsMap::Evaluation e;
                      for (std::size_t j = r.begin(); j != r.end(); ++j) {
                        m_map.evaluate(j, states, q, true, e);
                        const Matrix9d C = m_volumes[j] * m_laws[j].first_piola_derivative(e.F, project);
                        const std::size_t k = e.gradient_blocks.size();
                        parts[j].resize(k * k);
                        for (std::size_t a = 0; a < k; ++a) {
                          const Eigen::Matrix<double, Eigen::Dynamic, 9> left = e.gradient_blocks[a].transpose() * C;
                          for (std::size_t b = 0; b < k; ++b)
                            parts[j][a * k + b] = left * e.gradient_blocks[b];
                        }
                      }
                    });
  std::vector<double> blocks(m_pattern.value_count(), 0.0);
  for (std::size_t j = 0; j < parts.size(); ++j) {
    const std::vector<std::int32_t>& frames = m_map.frames(j);
    const std::size_t k = frames.size();
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = 0; b < k; ++b) {
        const std::int64_t block = m_pattern.block(frames[a], frames[b]);
        FRAMESIM_CHECK(block >= 0, "frames {} and {} share a point but not a Hessian block", frames[a], frames[b]);
        double* out = blocks.data() + static_cast<std::size_t>(block) * n2;
        const Eigen::MatrixXd& H = parts[j][a * k + b];
        for (int c = 0; c < N; ++c)
          for (int row = 0; row < N; ++row)
            out[static_cast<std::size_t>(c * N + row)] += H(row, c);
      }
  }
  return blocks;
}

Eigen::SparseMatrix<double> DqsElasticEnergy::hessian(const Eigen::VectorXd& q) const {
  return m_pattern.assemble(hessian_blocks(q, m_project_psd));
}

Eigen::SparseMatrix<double> DqsElasticEnergy::hessian_pattern() const {
  return m_pattern.assemble(std::vector<double>(m_pattern.value_count(), 0.0));
}

void DqsElasticEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                          std::span<const std::int32_t> slots, std::span<double> values) const {
  FRAMESIM_CHECK(slots.size() == m_positions.size(), "{} slots for a pattern of {} entries", slots.size(),
                 m_positions.size());
  const std::vector<double> blocks = hessian_blocks(q, m_project_psd || tangent == solve::Tangent::PROJECTED);
  for (std::size_t v = 0; v < blocks.size(); ++v) {
    const std::int32_t slot = slots[static_cast<std::size_t>(m_positions[v])];
    if (slot >= 0)
      values[static_cast<std::size_t>(slot)] += weight * blocks[v];
  }
}

} // namespace framesim::energy
