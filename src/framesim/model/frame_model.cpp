// The frame model: frames, shape-function influences, samples and voxel mass points.
#include "framesim/model/frame_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <tbb/task_group.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/geometry/boundary_surface.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/cubature.hpp"

namespace framesim::model {

FrameModel::FrameModel(const scenefile::Scene& scene, const Precomputation& pre) : Model(scene, pre) {
  const scenefile::SimulationSpec& spec = scene.simulation;
  const auto start = std::chrono::steady_clock::now();
  FRAMESIM_CHECK(!pre.shape_functions.frame_positions.empty(), "{}: the precomputation has no frames",
                 scene.file.string());
  m_type = spec.model.frame_type;
  m_evaluator = std::make_unique<shape_functions::ShapeFunctionEvaluator>(pre.shape_functions, pre.material);
  m_rest_positions = pre.shape_functions.frame_positions;
  quadrature::SampleOptions sample_options = spec.samples;
  if (spec.samples_per_frame > 0.0)
    sample_options.target_count =
        static_cast<int>(std::lround(spec.samples_per_frame * static_cast<double>(m_rest_positions.size())));
  // The samples (elastons: Dijkstra propagations, mostly serial) and the mass points (parallel over runs of
  // voxels) do not depend on each other: the samples are built in a task while this thread computes the mass
  // points, which keeps two cores busy. Same results in any order.
  tbb::task_group concurrent;
  concurrent.run([&] { m_samples = quadrature::build_samples(pre.material, pre.shape_functions, sample_options); });
  try {
    m_mass_points = energy::mass_points(pre.material, pre.shape_functions);
  } catch (...) {
    concurrent.wait();
    throw;
  }
  concurrent.wait(); // rethrows what build_samples threw
  m_timings.push_back({"samples", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  logger().info("{} samples ({} mode, {} regions, {} splits) for {} frames", m_samples.size(),
                quadrature::to_string(m_samples.mode), m_samples.region_count, m_samples.splits,
                m_rest_positions.size());
}

void FrameModel::configure_elastic(energy::ElasticEnergyOptions& options) const {
  if (m_scene->simulation.elasticity.moment_integration.has_value() || m_samples.mode != quadrature::SampleMode::VOXEL)
    return;
  options.sample_cubature = quadrature::cubature_samples(m_samples.samples, m_pre->shape_functions);
  const auto n = std::count(options.sample_cubature.begin(), options.sample_cubature.end(), std::uint8_t{1});
  logger().info("voxel samples: {} of {} take the moment cubature (their frame's cell has fewer than {} voxels)", n,
                m_samples.size(), quadrature::ONE_POINT_MIN_CELL_VOXELS);
}

kinematics::PointInfluences FrameModel::point_influences(const Eigen::Vector3d& point, const std::string& where) const {
  shape_functions::PointShapeFunctions sf = m_evaluator->evaluate(point);
  if (sf.location == shape_functions::PointLocation::FAR_OUTSIDE)
    throw_outside(point, where);
  return {point, std::move(sf.influences)};
}

kinematics::PointInfluences FrameModel::voxel_influences(std::int64_t voxel) const {
  return {m_pre->material.grid.centre(voxel), m_pre->shape_functions.at(voxel)};
}

FaceLoadPoints FrameModel::face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const {
  const geometry::VoxelGrid& grid = m_pre->material.grid;
  const geometry::BoundarySurface surface = geometry::boundary_surface(grid, m_pre->material.inside);
  const int normal = 2 * axis + (sign > 0 ? 1 : 0);
  const double face_area = grid.voxel_volume() / grid.spacing[axis];
  FaceLoadPoints out;
  for (std::size_t f = 0; f < surface.size(); ++f) {
    const Eigen::Vector3d c = surface.centre(f);
    if (surface.quad_normal[f] != normal || !box.contains(c))
      continue;
    out.points.push_back({c, m_evaluator->evaluate(c).influences});
    out.areas.push_back(face_area);
  }
  return out;
}

std::int32_t FrameModel::frame_index(const std::string& name, const std::string& where) const {
  const auto& frames = m_pre->placement.frames;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].name == name)
      return static_cast<std::int32_t>(i);
  std::string names;
  for (const auto& f : frames)
    names += (names.empty() ? "" : ", ") + f.name;
  throw InputError(fmt::format("{}: no frame named '{}' (frames: {})", where, name, names));
}

std::vector<std::int32_t> FrameModel::region_frames(const scenefile::BoundaryConditionSpec& bc) const {
  return {frame_index(bc.frame, bc.where)};
}

std::vector<std::int32_t> FrameModel::named_frames(const std::string& name, const std::string& where) const {
  return {frame_index(name, where)};
}

} // namespace framesim::model
