// The samples' stiffness as corotated parts.
#include "framesim/energy/sample_parts.hpp"

#include <algorithm>
#include <numeric>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/linear_map.hpp"

namespace framesim::energy {

std::vector<StiffnessPart> sample_parts(const ElasticEnergy& elastic,
                                        std::span<const Eigen::Vector3d> frame_rest_positions,
                                        std::span<const quadrature::Sample> samples) {
  FRAMESIM_CHECK(samples.size() == elastic.sample_count(), "{} samples for an energy of {}", samples.size(),
                 elastic.sample_count());
  const kinematics::FrameType type = elastic.map().frame_type();
  const int n = kinematics::dof_count(type);
  std::vector<kinematics::PointInfluences> centres(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s)
    centres[s] = {samples[s].position, samples[s].influences};
  const kinematics::LinearMap centre(type, frame_rest_positions, centres, kinematics::MapOrder::DEFORMATION_GRADIENT);
  std::vector<StiffnessPart> parts;
  parts.reserve(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    ElasticEnergy::SampleStiffness stiffness = elastic.sample_stiffness(s);
    const auto k = static_cast<int>(stiffness.frames.size());
    if (k == 0)
      continue;
    FRAMESIM_CHECK(centre.influence_count(s) == k &&
                       std::equal(stiffness.frames.begin(), stiffness.frames.end(), centre.frames(s)),
                   "sample {}: its centre and its integration points have different frames", s);
    std::vector<int> sorted(static_cast<std::size_t>(k)); // slots by increasing frame
    std::iota(sorted.begin(), sorted.end(), 0);
    std::sort(sorted.begin(), sorted.end(), [&](int a, int b) {
      return stiffness.frames[static_cast<std::size_t>(a)] < stiffness.frames[static_cast<std::size_t>(b)];
    });
    StiffnessPart part;
    part.volume = samples[s].volume;
    part.K.resize(k * n, k * n);
    part.gradient.resize(9, k * n);
    for (int b = 0; b < k; ++b) {
      const int slot_b = sorted[static_cast<std::size_t>(b)];
      const Eigen::Index first = static_cast<Eigen::Index>(stiffness.frames[static_cast<std::size_t>(slot_b)]) * n;
      for (int d = 0; d < n; ++d)
        part.dofs.push_back(first + d);
      part.gradient.middleCols(b * n, n) = centre.deformation_gradient_block(s, slot_b);
      for (int a = 0; a < k; ++a)
        part.K.block(a * n, b * n, n, n) = stiffness.K.block(sorted[static_cast<std::size_t>(a)] * n, slot_b * n, n, n);
    }
    parts.push_back(std::move(part));
  }
  return parts;
}

} // namespace framesim::energy
