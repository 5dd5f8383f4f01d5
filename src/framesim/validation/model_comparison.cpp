#include "framesim/validation/model_comparison.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/dqs_map.hpp"

namespace framesim::validation {

namespace {

/// The L2, max and per-voxel errors of `c.model` against `c.reference` (same voxels, in the same order) on a grid of
/// `voxel_count` voxels, and both models' elastic energies.
void finish_comparison(ModelComparison& c, std::int64_t voxel_count, const simulation::Simulation& model,
                       const simulation::Simulation& reference) {
  double num = 0.0, den = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < c.model.u.size(); ++i) {
    const double e = (c.model.u[i] - c.reference.u[i]).norm();
    num += c.reference.volumes[i] * e * e;
    den += c.reference.volumes[i] * c.reference.u[i].squaredNorm();
    worst = std::max(worst, e);
    c.max_reference = std::max(c.max_reference, c.reference.u[i].norm());
  }
  c.l2_error = den > 0.0 ? std::sqrt(num / den) : std::sqrt(num);
  c.max_error = c.max_reference > 0.0 ? worst / c.max_reference : worst;
  c.voxel_error.assign(static_cast<std::size_t>(voxel_count), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < c.model.u.size(); ++i) {
    const double e = (c.model.u[i] - c.reference.u[i]).norm();
    c.voxel_error[static_cast<std::size_t>(c.reference.voxels[i])] = c.max_reference > 0.0 ? e / c.max_reference : e;
  }
  c.energy_model = model.elastic().value(model.q());
  c.energy_reference = reference.elastic().value(reference.q());
}

} // namespace

VoxelDisplacements voxel_displacements(const simulation::Simulation& simulation) {
  const material::MaterialImage& material = simulation.precomputation().material;
  VoxelDisplacements out;
  std::vector<kinematics::PointInfluences> points;
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
    if (material.inside[static_cast<std::size_t>(v)] == 0)
      continue;
    out.voxels.push_back(v);
    out.volumes.push_back(material.grid.voxel_volume());
    if (!simulation.has_fine_field())
      points.push_back(simulation.model().voxel_influences(v));
  }
  if (simulation.has_fine_field()) { // the fine field at the voxel centres
    std::vector<Eigen::Vector3d> centres;
    centres.reserve(out.voxels.size());
    for (const std::int64_t v : out.voxels)
      centres.push_back(material.grid.centre(v));
    out.u = simulation.displacements_at(simulation.q(), centres, [&](std::size_t i) {
      return fmt::format("{}: voxel {}", simulation.scene().file.string(), out.voxels[i]);
    });
    return out;
  }
  const kinematics::SkinningMap map = simulation.skinning_map(points, kinematics::MapOrder::POINT);
  const std::vector<Eigen::Vector3d> x = map.points(simulation.q());
  out.u.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    out.u[i] = x[i] - points[i].rest_position;
  return out;
}

Eigen::Vector3d displacement_at(const simulation::Simulation& simulation, const Eigen::Vector3d& point,
                                const std::string& where) {
  return simulation.displacements_at(simulation.q(), std::span(&point, 1), [&](std::size_t) { return where; })[0];
}

std::vector<Eigen::Vector3d> displacements_at(const simulation::Simulation& simulation,
                                              std::span<const Eigen::Vector3d> points,
                                              const std::function<std::string(std::size_t)>& where) {
  return simulation.displacements_at(simulation.q(), points, where);
}

ModelComparison compare_models(const simulation::Simulation& model, const simulation::Simulation& reference) {
  const material::MaterialImage& a = model.precomputation().material;
  const material::MaterialImage& b = reference.precomputation().material;
  if (a.grid.dims != b.grid.dims || !a.grid.spacing.isApprox(b.grid.spacing) ||
      !a.grid.origin.isApprox(b.grid.origin) || a.inside != b.inside)
    throw InputError(fmt::format("{}: the two models do not share a material image (grid or inside voxels differ)",
                                 model.scene().file.string()));
  ModelComparison c;
  c.model = voxel_displacements(model);
  c.reference = voxel_displacements(reference);
  finish_comparison(c, a.grid.voxel_count(), model, reference);
  for (const scenefile::ProbeSpec& probe : model.spec().output.probes) {
    const std::string where = fmt::format("{}: probe '{}'", model.scene().file.string(), probe.name);
    c.probes.push_back(
        {probe.name, displacement_at(model, probe.point, where), displacement_at(reference, probe.point, where)});
  }
  return c;
}

ModelComparison compare_models_across_grids(const simulation::Simulation& model,
                                            const simulation::Simulation& reference) {
  const geometry::VoxelGrid& grid = reference.precomputation().material.grid;
  ModelComparison c;
  c.reference = voxel_displacements(reference);
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(c.reference.voxels.size());
  for (const std::int64_t v : c.reference.voxels)
    centres.push_back(grid.centre(v));
  c.model.voxels = c.reference.voxels;
  c.model.volumes = c.reference.volumes;
  c.model.u = displacements_at(model, centres, [&](std::size_t i) {
    return fmt::format("{}: the centre of voxel {} of the reference ({}; the model's grid does not cover it)",
                       model.scene().file.string(), c.reference.voxels[i], reference.scene().file.string());
  });
  finish_comparison(c, grid.voxel_count(), model, reference);
  const std::vector<scenefile::ProbeSpec>& probes = reference.spec().output.probes;
  std::vector<Eigen::Vector3d> points;
  for (const scenefile::ProbeSpec& probe : probes)
    points.push_back(probe.point);
  const std::vector<Eigen::Vector3d> u = displacements_at(model, points, [&](std::size_t i) {
    return fmt::format("{}: probe '{}' of the reference", model.scene().file.string(), probes[i].name);
  });
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const std::string where = fmt::format("{}: probe '{}'", reference.scene().file.string(), probes[i].name);
    c.probes.push_back({probes[i].name, u[i], displacement_at(reference, probes[i].point, where)});
  }
  return c;
}

} // namespace framesim::validation
