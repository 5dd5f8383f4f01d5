#include "framesim/pipeline/error_indicator.hpp"

#include <array>
#include <cmath>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/core/error.hpp"
#include "framesim/kinematics/dqs_map.hpp"

namespace framesim::pipeline {

namespace {

void mark_box(const geometry::VoxelGrid& grid, const Eigen::AlignedBox3d& box, std::vector<std::uint8_t>& out) {
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (box.contains(grid.centre(v)))
      out[static_cast<std::size_t>(v)] = 1;
}

void mark_point(const geometry::VoxelGrid& grid, const Eigen::Vector3d& point, std::vector<std::uint8_t>& out) {
  if (const auto v = grid.find_voxel(point))
    out[static_cast<std::size_t>(*v)] = 1;
}

} // namespace

std::vector<std::uint8_t> indicator_excluded_voxels(const simulation::Simulation& simulation) {
  FRAMESIM_CHECK(simulation.model().voxel_shape_functions() != nullptr,
                 "indicator_excluded_voxels of a model without voxel shape functions");
  const geometry::VoxelGrid& grid = simulation.precomputation().material.grid;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(grid.voxel_count()), 0);
  for (const scenefile::LoadSpec& load : simulation.spec().loads) {
    switch (load.kind) {
    case scenefile::LoadSpec::Kind::REGION_FORCE:
    case scenefile::LoadSpec::Kind::TRACTION:
      mark_box(grid, load.box, out);
      break;
    case scenefile::LoadSpec::Kind::POINT_FORCE:
    case scenefile::LoadSpec::Kind::SPRING:
      mark_point(grid, load.point, out);
      break;
    case scenefile::LoadSpec::Kind::GRAVITY:
      break;
    }
  }
  for (const scenefile::BoundaryConditionSpec& bc : simulation.spec().boundary_conditions)
    if (bc.kind == scenefile::BoundaryConditionSpec::Kind::REGION)
      mark_box(grid, bc.box, out);
  const quadrature::Samples& samples = simulation.model().samples();
  for (std::size_t v = 0; v < samples.voxel_sample.size(); ++v) {
    const std::int32_t s = samples.voxel_sample[v];
    if (s >= 0 && samples.samples[static_cast<std::size_t>(s)].rigid_frame >= 0)
      out[v] = 1;
  }
  return out;
}

std::vector<double> residual_indicator(const simulation::Simulation& simulation) {
  FRAMESIM_CHECK(simulation.model().voxel_shape_functions() != nullptr,
                 "residual_indicator of a model without voxel shape functions");
  const model::Precomputation& pre = simulation.precomputation();
  const material::MaterialImage& material = pre.material;
  const geometry::VoxelGrid& grid = material.grid;
  const quadrature::Samples& samples = simulation.model().samples();
  const auto n = static_cast<std::size_t>(grid.voxel_count());
  FRAMESIM_CHECK(samples.voxel_sample.size() == n, "{} voxel samples for {} voxels", samples.voxel_sample.size(), n);

  // First Piola stress of every sample at its centre.
  std::vector<kinematics::PointInfluences> points;
  points.reserve(samples.samples.size());
  for (const quadrature::Sample& s : samples.samples)
    points.push_back({s.position, s.influences});
  const kinematics::SkinningMap map = simulation.skinning_map(points, kinematics::MapOrder::DEFORMATION_GRADIENT);
  const std::vector<Eigen::Matrix3d> F = map.deformation_gradients(simulation.q());
  std::vector<Eigen::Matrix3d> P(F.size());
  const constitutive::LawKind law = simulation.spec().elasticity.law;
  for (std::size_t s = 0; s < F.size(); ++s) {
    const quadrature::Sample& sample = samples.samples[s];
    P[s] = constitutive::ConstitutiveLaw::from_youngs_modulus(law, sample.youngs_modulus, sample.poisson_ratio)
               .first_piola(F[s]);
  }

  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  for (const scenefile::LoadSpec& load : simulation.spec().loads)
    if (load.kind == scenefile::LoadSpec::Kind::GRAVITY)
      gravity += load.ramp.factor(simulation.time()) * load.vector;

  // Local frame spacing: the cube root of the voxel's cell volume.
  const std::vector<std::int32_t>& labels = pre.voronoi.label;
  std::vector<double> cell_volume(pre.placement.frames.size(), 0.0);
  for (std::size_t v = 0; v < n; ++v)
    if (material.inside[v] != 0 && labels[v] >= 0)
      cell_volume[static_cast<std::size_t>(labels[v])] += grid.voxel_volume();

  const std::vector<std::uint8_t> excluded = indicator_excluded_voxels(simulation);
  const double volume = grid.voxel_volume();
  std::vector<double> out(n, 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    if (material.inside[v] == 0 || excluded[v] != 0 || samples.voxel_sample[v] < 0)
      continue;
    const Eigen::Matrix3d& Pv = P[static_cast<std::size_t>(samples.voxel_sample[v])];
    const Eigen::Vector3i ijk = grid.coords(static_cast<std::int64_t>(v));
    Eigen::Vector3d r = material.density[v] * gravity;
    for (int axis = 0; axis < 3; ++axis) {
      for (const int side : {-1, 1}) {
        Eigen::Vector3i nb = ijk;
        nb[axis] += side;
        Eigen::Matrix3d face = Eigen::Matrix3d::Zero(); // free surface: the traction vanishes
        if (grid.contains(nb)) {
          const auto w = static_cast<std::size_t>(grid.index(nb));
          if (material.inside[w] != 0 && excluded[w] != 0)
            face = Pv; // unknown reaction or applied load beyond: one-sided
          else if (material.inside[w] != 0 && samples.voxel_sample[w] >= 0)
            face = 0.5 * (Pv + P[static_cast<std::size_t>(samples.voxel_sample[w])]);
        }
        r += (static_cast<double>(side) / grid.spacing[axis]) * face.col(axis);
      }
    }
    const double h2 = labels[v] >= 0 ? std::pow(cell_volume[static_cast<std::size_t>(labels[v])], 2.0 / 3.0) : 0.0;
    const double E = material.youngs_modulus[v];
    if (E > 0.0 && std::isfinite(r.squaredNorm()))
      out[v] = h2 * volume * r.squaredNorm() / E;
  }
  return out;
}

} // namespace framesim::pipeline
