// The frame model: frames, shape-function influences, samples and voxel mass points.
#include "framesim/model/model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <fmt/format.h>
#include <tbb/task_group.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/memory.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/geometry/boundary_surface.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/cubature.hpp"
#include "framesim/shape_functions/shape_function_evaluator.hpp"

namespace framesim::model {
namespace {

/// Bytes of one influence of a sample or mass point (kinematics::Influence: frame, weight, gradient, Hessian) with
/// its share of the maps of x and F.
constexpr double INFLUENCE_BYTES = 112 + 56;

/// Frames of scene.simulation.model.frame_type at the precomputation's frame positions. Influences anywhere come
/// from the shape-function evaluator (points up to one voxel outside the object take the nearest inside
/// voxels'), at voxel centres from the per-voxel shape functions. The samples are the scene's integration
/// samples (/samples, voxels or elastons), built in a task while the mass points are computed; the mass points
/// are the inside voxel centres.
class FrameModel final : public Model {
public:
  /// Throws InputError as quadrature::build_samples does; precondition (checked): `pre` has frames.
  FrameModel(const scenefile::Scene& scene, const Precomputation& pre);

  void configure_elastic(energy::ElasticEnergyOptions& options) const override;
  [[nodiscard]] kinematics::PointInfluences point_influences(const Eigen::Vector3d& point,
                                                             const std::string& where) const override;
  [[nodiscard]] kinematics::PointInfluences voxel_influences(std::int64_t voxel) const override;
  /// One point per boundary voxel face, at its centre, with the face's area.
  [[nodiscard]] FaceLoadPoints face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const override;
  /// The frame sourced on the region (its seed voxels have weight 1, so they move exactly rigidly).
  [[nodiscard]] std::vector<std::int32_t> region_frames(const scenefile::BoundaryConditionSpec& bc) const override;
  /// The frame of that name (user frames and "auto_<n>").
  [[nodiscard]] std::vector<std::int32_t> named_frames(const std::string& name,
                                                       const std::string& where) const override;
  [[nodiscard]] bool has_frame_axes() const override { return true; }
  /// The placed frames' motions (user frames' "type", stiff components made rigid).
  [[nodiscard]] std::vector<placement::FrameMotion> frame_motions() const override;
  [[nodiscard]] const shape_functions::ShapeFunctions* voxel_shape_functions() const override {
    return &m_pre->shape_functions;
  }

private:
  /// Index of the frame named `name`; InputError naming `where` and listing the frames otherwise.
  [[nodiscard]] std::int32_t frame_index(const std::string& name, const std::string& where) const;

  std::unique_ptr<shape_functions::ShapeFunctionEvaluator> m_evaluator;
};

std::vector<placement::FrameMotion> FrameModel::frame_motions() const {
  std::vector<placement::FrameMotion> motions;
  bool constrained = false;
  for (const placement::Frame& frame : m_pre->placement.frames) {
    motions.push_back(frame.motion);
    constrained = constrained || frame.motion != placement::FrameMotion::MODEL;
  }
  return constrained ? motions : std::vector<placement::FrameMotion>{};
}

FrameModel::FrameModel(const scenefile::Scene& scene, const Precomputation& pre) : Model(scene, pre) {
  const scenefile::SimulationSpec& spec = scene.simulation;
  const auto start = std::chrono::steady_clock::now();
  FRAMESIM_CHECK(!pre.shape_functions.frame_positions.empty(), "{}: the precomputation has no frames",
                 scene.file.string());
  m_type = spec.model.frame_type;
  m_evaluator = std::make_unique<shape_functions::ShapeFunctionEvaluator>(pre.shape_functions, pre.material);
  m_rest_positions = pre.shape_functions.frame_positions;
  // The mass points (one per inside voxel) and, at most as many, the samples: each with its k influences.
  const double inside = static_cast<double>(pre.material.inside_count());
  const double k = pre.shape_functions.influences;
  require_memory(fmt::format("the samples and mass points of {:.3g} voxels with {} influences each", inside,
                             pre.shape_functions.influences),
                 2.0 * inside * k * INFLUENCE_BYTES,
                 "use a larger /grid/voxel_size, fewer /shape_functions/influences or elaston samples, or raise "
                 "--max-memory");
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
  m_timings.push_back({"samples", seconds_since(start)});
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

} // namespace

std::unique_ptr<Model> make_frame_model(const scenefile::Scene& scene, const Precomputation& pre) {
  return std::make_unique<FrameModel>(scene, pre);
}

} // namespace framesim::model
