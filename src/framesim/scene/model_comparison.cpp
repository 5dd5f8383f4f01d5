#include "framesim/scene/model_comparison.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/linear_map.hpp"

namespace framesim::scene {

VoxelDisplacements voxel_displacements(const Simulation& simulation) {
  const material::MaterialImage& material = simulation.precomputation().material;
  VoxelDisplacements out;
  std::vector<kinematics::PointInfluences> points;
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
    if (material.inside[static_cast<std::size_t>(v)] == 0)
      continue;
    out.voxels.push_back(v);
    out.volumes.push_back(material.grid.voxel_volume());
    points.push_back(simulation.voxel_influences(v));
  }
  const kinematics::LinearMap map(simulation.frame_type(), simulation.frame_rest_positions(), points,
                                  kinematics::MapOrder::POINT);
  const std::vector<Eigen::Vector3d> x = map.points(simulation.q());
  out.u.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    out.u[i] = x[i] - points[i].rest_position;
  return out;
}

Eigen::Vector3d displacement_at(const Simulation& simulation, const Eigen::Vector3d& point, const std::string& where) {
  const std::vector<kinematics::PointInfluences> points = {simulation.point_influences(point, where)};
  const kinematics::LinearMap map(simulation.frame_type(), simulation.frame_rest_positions(), points,
                                  kinematics::MapOrder::POINT);
  return map.points(simulation.q())[0] - point;
}

ModelComparison compare_models(const Simulation& model, const Simulation& reference) {
  const material::MaterialImage& a = model.precomputation().material;
  const material::MaterialImage& b = reference.precomputation().material;
  if (a.grid.dims != b.grid.dims || !a.grid.spacing.isApprox(b.grid.spacing) ||
      !a.grid.origin.isApprox(b.grid.origin) || a.inside != b.inside)
    throw InputError(fmt::format("{}: the two models do not share a material image (grid or inside voxels differ)",
                                 model.scene().file.string()));
  ModelComparison c;
  c.model = voxel_displacements(model);
  c.reference = voxel_displacements(reference);
  double num = 0.0, den = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < c.model.u.size(); ++i) {
    const double e = (c.model.u[i] - c.reference.u[i]).norm();
    num += c.model.volumes[i] * e * e;
    den += c.model.volumes[i] * c.reference.u[i].squaredNorm();
    worst = std::max(worst, e);
    c.max_reference = std::max(c.max_reference, c.reference.u[i].norm());
  }
  c.l2_error = den > 0.0 ? std::sqrt(num / den) : std::sqrt(num);
  c.max_error = c.max_reference > 0.0 ? worst / c.max_reference : worst;
  c.voxel_error.assign(static_cast<std::size_t>(a.grid.voxel_count()), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < c.model.u.size(); ++i) {
    const double e = (c.model.u[i] - c.reference.u[i]).norm();
    c.voxel_error[static_cast<std::size_t>(c.model.voxels[i])] = c.max_reference > 0.0 ? e / c.max_reference : e;
  }
  c.energy_model = model.elastic().value(model.q());
  c.energy_reference = reference.elastic().value(reference.q());
  for (const ProbeSpec& probe : model.spec().output.probes) {
    const std::string where = fmt::format("{}: probe '{}'", model.scene().file.string(), probe.name);
    c.probes.push_back(
        {probe.name, displacement_at(model, probe.point, where), displacement_at(reference, probe.point, where)});
  }
  return c;
}

} // namespace framesim::scene
