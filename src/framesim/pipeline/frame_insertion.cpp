#include "framesim/pipeline/frame_insertion.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/error_indicator.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::pipeline {

namespace {

/// The free voxel of `cell` (voxel list) where a new frame goes: bisection of the cell by its indicator.
std::int64_t bisection_voxel(const geometry::VoxelGrid& grid, const std::vector<std::int64_t>& cell,
                             const Eigen::Vector3d& centre, std::span<const double> indicator,
                             const std::vector<std::uint8_t>& occupied) {
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  for (const std::int64_t v : cell) {
    const Eigen::Vector3d d = grid.centre(v) - centre;
    moment += indicator[static_cast<std::size_t>(v)] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(moment);
  const Eigen::Vector3d axis = eigen.eigenvectors().col(2); // largest eigenvalue
  double sum[2] = {0.0, 0.0};
  Eigen::Vector3d centroid[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (const std::int64_t v : cell) {
    const Eigen::Vector3d p = grid.centre(v);
    const int half = (p - centre).dot(axis) > 0.0 ? 1 : 0;
    const double w = indicator[static_cast<std::size_t>(v)];
    sum[half] += w;
    centroid[half] += w * p;
  }
  const int half = sum[1] > sum[0] ? 1 : 0;
  const Eigen::Vector3d target = centroid[half] / sum[half];
  std::int64_t best = -1;
  double best_distance = 0.0;
  for (const std::int64_t v : cell) {
    if (occupied[static_cast<std::size_t>(v)] != 0)
      continue;
    const Eigen::Vector3d p = grid.centre(v);
    if (((p - centre).dot(axis) > 0.0 ? 1 : 0) != half)
      continue;
    const double d = (p - target).squaredNorm();
    if (best < 0 || d < best_distance) {
      best = v;
      best_distance = d;
    }
  }
  return best;
}

} // namespace

std::vector<std::int64_t> insertion_voxels(const material::MaterialImage& material,
                                           std::span<const std::int32_t> labels,
                                           std::span<const placement::Frame> frames, std::span<const double> indicator,
                                           int count) {
  const auto n = static_cast<std::size_t>(material.grid.voxel_count());
  FRAMESIM_CHECK(labels.size() == n && indicator.size() == n, "insertion_voxels: {} labels, {} indicators, {} voxels",
                 labels.size(), indicator.size(), n);
  std::vector<std::vector<std::int64_t>> cells(frames.size());
  std::vector<double> score(frames.size(), 0.0);
  std::vector<std::uint8_t> occupied(n, 0);
  for (const placement::Frame& f : frames)
    for (const std::int64_t v : f.seed_voxels)
      occupied[static_cast<std::size_t>(v)] = 1;
  for (std::size_t v = 0; v < n; ++v) {
    if (material.inside[v] == 0 || labels[v] < 0)
      continue;
    FRAMESIM_CHECK(static_cast<std::size_t>(labels[v]) < frames.size() && indicator[v] >= 0.0,
                   "insertion_voxels: voxel {} has label {} and indicator {}", v, labels[v], indicator[v]);
    cells[static_cast<std::size_t>(labels[v])].push_back(static_cast<std::int64_t>(v));
    score[static_cast<std::size_t>(labels[v])] += indicator[v];
  }
  std::vector<std::size_t> order(frames.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  std::vector<std::int64_t> out;
  for (const std::size_t c : order) {
    if (static_cast<int>(out.size()) >= count || !(score[c] > 0.0))
      break;
    const std::int64_t v = bisection_voxel(material.grid, cells[c], frames[c].rest_position, indicator, occupied);
    if (v < 0)
      continue;
    occupied[static_cast<std::size_t>(v)] = 1;
    out.push_back(v);
  }
  return out;
}

std::vector<int> insertion_schedule(const scenefile::Scene& scene) {
  const int total = scene.placement.count;
  const scenefile::FrameInsertionSpec& insertion = scene.insertion;
  int n = insertion.start > 0 ? std::min(insertion.start, total) : std::max(1, total / 4);
  n = std::min(n, total);
  std::vector<int> out = {n};
  while (n < total) {
    const int more = std::max(1, static_cast<int>(std::ceil(n * (insertion.growth - 1.0) - 1e-9)));
    n = std::min(total, n + more);
    out.push_back(n);
  }
  return out;
}

model::Precomputation precompute_with_insertion(const scenefile::Scene& scene) {
  if (scene.simulation.analysis.kind != scenefile::AnalysisSpec::Kind::STATIC)
    throw InputError(fmt::format("{}: /frames/placement = \"error_insertion\" needs a static analysis (the pilot "
                                 "solves whose error indicator places the frames)",
                                 scene.file.string()));
  const std::vector<int> schedule = insertion_schedule(scene);
  scenefile::Scene round = scene;
  round.insertion.enabled = false;
  round.placement.count = schedule.front();
  model::Precomputation pre = model::precompute_stages(round);
  for (std::size_t r = 1; r < schedule.size(); ++r) {
    std::vector<double> indicator;
    {
      simulation::Simulation simulation(round, pre);
      solve_pilot(simulation, fmt::format("error-driven insertion: round {} of {}: pilot solve on {} frames", r,
                                          schedule.size() - 1, pre.placement.frames.size()));
      indicator = residual_indicator(simulation);
    }
    const double total = std::accumulate(indicator.begin(), indicator.end(), 0.0);
    const int wanted = schedule[r] - schedule[r - 1];
    std::vector<std::int64_t> initial;
    for (const placement::Frame& f : pre.placement.frames)
      if (!f.user)
        initial.push_back(f.seed_voxels.front());
    const std::vector<std::int64_t> added =
        insertion_voxels(pre.material, pre.voronoi.label, pre.placement.frames, indicator, wanted);
    for (const std::int64_t v : added) {
      const Eigen::Vector3d p = pre.material.grid.centre(v);
      logger().debug(
          "error-driven insertion: round {}: new frame at ({:.4g}, {:.4g}, {:.4g}) in the cell of {}", r, p.x(), p.y(),
          p.z(), pre.placement.frames[static_cast<std::size_t>(pre.voronoi.label[static_cast<std::size_t>(v)])].name);
    }
    initial.insert(initial.end(), added.begin(), added.end());
    logger().info("error-driven insertion: round {}: indicator Σ η² = {:.4g} J on {} frames; {} frames inserted{}", r,
                  total, pre.placement.frames.size(), added.size(),
                  static_cast<int>(added.size()) < wanted ? " (the rest by farthest-point insertion)" : "");
    round.placement.count = schedule[r];
    round.placement.initial_voxels = initial;
    round.placement.lloyd_iterations = scene.insertion.lloyd_iterations;
    if (scene.insertion.lloyd_iterations > 0) {
      std::vector<double> density(indicator.size(), 0.0);
      const double volume = pre.material.grid.voxel_volume();
      for (std::size_t v = 0; v < density.size(); ++v)
        density[v] = indicator[v] / volume;
      round.placement.density = placement_density(pre.material, density);
    }
    pre = model::precompute_stages(round);
  }
  return pre;
}

} // namespace framesim::pipeline
