#include "framesim/contact/conservative_advancement.hpp"

#include <algorithm>

namespace framesim::contact {

double conservative_advancement(const Obstacle& obstacle, double time, const Eigen::Vector3d& x,
                                const Eigen::Vector3d& dx) {
  const double d0 = obstacle.distance(x, time).value;
  if (!(d0 > 0.0))
    return 0.0;
  const double length = dx.norm();
  if (length == 0.0)
    return 1.0;
  const double lipschitz = obstacle.kind() == ObstacleKind::MESH ? 1.5 : 1.0;
  const double floor = CCD_SEPARATION * d0;
  // Each advance closes at most the clearance left, so the distance stays above the floor; it converges
  // geometrically towards the first time the floor is reached (or passes α = 1 when it is not).
  constexpr int MAX_ADVANCES = 100;
  double alpha = 0.0;
  double clearance = d0 - floor;
  for (int i = 0; i < MAX_ADVANCES; ++i) {
    const double advance = clearance / (lipschitz * length);
    if (alpha + advance >= 1.0)
      return 1.0;
    alpha += advance;
    clearance = obstacle.distance(x + alpha * dx, time).value - floor;
    if (clearance <= 1e-3 * (d0 - floor))
      break; // at the floor: this is the step bound
  }
  return std::max(0.0, alpha);
}

} // namespace framesim::contact
