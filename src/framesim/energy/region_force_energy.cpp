#include "framesim/energy/region_force_energy.hpp"

#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::energy {

LinearEnergy region_force_energy(const kinematics::LinearMap& map, std::span<const double> amounts,
                                 const Eigen::AlignedBox3d& box, const Eigen::Vector3d& force,
                                 const std::string& where) {
  std::vector<std::uint8_t> selected(map.point_count(), 0);
  for (std::size_t p = 0; p < map.point_count(); ++p)
    selected[p] = box.contains(map.rest_position(p)) ? 1 : 0;
  return region_force_energy(map, amounts, selected, box, force, where);
}

LinearEnergy region_force_energy(const kinematics::LinearMap& map, std::span<const double> amounts,
                                 std::span<const std::uint8_t> selected, const Eigen::AlignedBox3d& box,
                                 const Eigen::Vector3d& force, const std::string& where) {
  FRAMESIM_CHECK(amounts.size() == map.point_count() && selected.size() == map.point_count(),
                 "{} amounts and {} flags for {} points", amounts.size(), selected.size(), map.point_count());
  double total = 0.0;
  for (std::size_t p = 0; p < map.point_count(); ++p)
    if (selected[p] != 0)
      total += amounts[p];
  if (!(total > 0.0))
    throw InputError(fmt::format("{}: the box [{}, {}, {}] to [{}, {}, {}] m contains no material point; enlarge it "
                                 "or move it onto the object",
                                 where, box.min().x(), box.min().y(), box.min().z(), box.max().x(), box.max().y(),
                                 box.max().z()));
  Eigen::VectorXd f = Eigen::VectorXd::Zero(map.dof_count());
  for (std::size_t p = 0; p < map.point_count(); ++p)
    if (selected[p] != 0)
      map.add_point_transpose_times(p, (amounts[p] / total) * force, f);
  return LinearEnergy(std::move(f));
}

} // namespace framesim::energy
