// /grid of a scene file.
#include <cmath>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

namespace {

std::string vec3(const Eigen::Vector3d& v) {
  return fmt::format("[{:g}, {:g}, {:g}]", v.x(), v.y(), v.z());
}

/// Voxel count along each axis covering [min, max] with voxels of `h`; a guard of 1e-9 voxel keeps an exact
/// multiple (0.6 / 0.01 = 60.000000000000007) from gaining a spurious extra layer.
Eigen::Vector3i dims_covering(const Eigen::Vector3d& min, const Eigen::Vector3d& max, const Eigen::Vector3d& h,
                              const JsonNode& node) {
  Eigen::Vector3i dims;
  for (int k = 0; k < 3; ++k) {
    const double n = std::max(1.0, std::ceil((max[k] - min[k]) / h[k] - 1e-9));
    if (n > 1e9)
      node.fail(fmt::format("bounds {} .. {} with voxel_size {} give more than 1e9 voxels along one axis", vec3(min),
                            vec3(max), vec3(h)));
    dims[k] = static_cast<int>(n);
  }
  return dims;
}

/// Cubic voxel edge for a target voxel count over the box [min, max]: the smallest edge h whose covering grid
/// (dims_covering) has at most `target` voxels. The continuous estimate cbrt(volume / target) is refined by
/// bisection, because rounding each axis up adds voxels (a 1 x 1 x 0.01 m plate with target 1000 needs h = 0.1,
/// not 0.0215).
double edge_for_count(const Eigen::Vector3d& min, const Eigen::Vector3d& max, std::int64_t target) {
  const Eigen::Vector3d extent = max - min;
  const auto count = [&](double h) {
    std::int64_t n = 1;
    for (int k = 0; k < 3; ++k)
      n *= static_cast<std::int64_t>(std::max(1.0, std::ceil(extent[k] / h - 1e-9)));
    return n;
  };
  // An edge as long as the longest side gives one voxel; the volume estimate is a lower bound on the answer.
  double hi = extent.maxCoeff();
  double lo = std::min(hi, std::cbrt(extent.prod() / static_cast<double>(target)));
  if (count(lo) <= target)
    return lo;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (count(mid) <= target ? hi : lo) = mid;
  }
  return hi;
}

} // namespace

geometry::VoxelGrid read_grid(const JsonNode& node, std::span<const material::MaterialShape> shapes) {
  node.allow_keys({"voxel_size", "voxel_count", "bounds", "dims", "origin", "margin"});
  geometry::VoxelGrid grid;
  const auto count = node.find("voxel_count");
  if (count) {
    if (node.has("voxel_size"))
      node.fail("give either \"voxel_size\" or \"voxel_count\" (a target number of voxels), not both");
    if (node.has("dims"))
      node.fail("\"voxel_count\" sizes the voxels of a region (\"bounds\", or the shapes' bounds); with \"dims\" "
                "give \"voxel_size\"");
  } else {
    const JsonNode size = node.at("voxel_size");
    grid.spacing = size.scalar_or_vector3();
    size.require((grid.spacing.array() > 0.0).all(), "voxel_size must be > 0 m");
  }
  // With a target count, cubic voxels sized so the region's covering grid has at most that many voxels.
  const auto size_from_count = [&](const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
    if (count) {
      const std::int64_t target = count->integer_in(1, MAX_SCENE_VOXELS);
      grid.spacing = Eigen::Vector3d::Constant(edge_for_count(min, max, target));
      logger().info("{}: voxel_count {} gives voxels of {:.6g} m", node.where(), target, grid.spacing.x());
    }
  };

  const auto bounds = node.find("bounds");
  const auto dims = node.find("dims");
  if (bounds && dims)
    node.fail("give either \"bounds\" or \"dims\" (with \"origin\"), not both");
  if ((bounds || dims) && node.has("margin"))
    node.fail("\"margin\" goes with a grid sized from the shapes (no \"bounds\" or \"dims\")");
  if (bounds) {
    if (node.has("origin"))
      node.fail("\"origin\" goes with \"dims\"; with \"bounds\" the origin is bounds.min");
    bounds->allow_keys({"min", "max"});
    const Eigen::Vector3d min = bounds->at("min").vector3();
    const JsonNode max_node = bounds->at("max");
    const Eigen::Vector3d max = max_node.vector3();
    max_node.require((max.array() > min.array()).all(),
                     fmt::format("bounds max must exceed min = {} on every axis", vec3(min)));
    grid.origin = min;
    size_from_count(min, max);
    grid.dims = dims_covering(min, max, grid.spacing, node);
  } else if (dims) {
    if (!dims->json().is_array() || dims->json().size() != 3)
      dims->fail_value("expected an array of 3 integers [nx, ny, nz]");
    const auto items = dims->elements();
    for (int k = 0; k < 3; ++k)
      grid.dims[k] = static_cast<int>(items[static_cast<std::size_t>(k)].integer_in(1, 1'000'000'000));
    grid.origin = node.has("origin") ? node.at("origin").vector3() : Eigen::Vector3d::Zero();
  } else {
    // Neither: the grid covers the union of the shapes' bounding boxes, plus an optional margin.
    if (node.has("origin"))
      node.fail("\"origin\" goes with \"dims\"");
    Eigen::AlignedBox3d box;
    for (const auto& s : shapes)
      box.extend(s.shape.bounding_box());
    if (const auto margin = node.find("margin")) {
      const Eigen::Vector3d m = margin->scalar_or_vector3();
      margin->require((m.array() >= 0.0).all() && m.allFinite(), "margin must be >= 0 m");
      box = Eigen::AlignedBox3d(box.min() - m, box.max() + m);
    }
    if (count && !((box.max() - box.min()).array() > 0.0).all())
      node.fail("the shapes' bounds are flat along an axis; give \"bounds\" or a \"margin\"");
    grid.origin = box.min();
    size_from_count(box.min(), box.max());
    grid.dims = dims_covering(box.min(), box.max(), grid.spacing, node);
  }

  if (grid.voxel_count() > MAX_SCENE_VOXELS)
    node.fail(fmt::format("the grid has {}x{}x{} = {} voxels, more than the limit of {} (512^3); use a larger "
                          "voxel_size or smaller bounds",
                          grid.dims.x(), grid.dims.y(), grid.dims.z(), grid.voxel_count(), MAX_SCENE_VOXELS));
  return grid;
}

} // namespace framesim::scenefile
