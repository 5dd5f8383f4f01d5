// Parts of a fine model: per-group stiffness and mean displacement gradient; the voxels' grouping by frame cells.
#include "framesim/energy/fine_parts.hpp"

#include <algorithm>
#include <limits>
#include <tuple>
#include <utility>

#include "framesim/core/error.hpp"

namespace framesim::energy {

std::vector<FinePart> fine_parts(std::size_t node_count, std::span<const std::int32_t> element_part,
                                 const std::function<void(std::size_t, PartElement&)>& element,
                                 std::vector<std::int32_t>& node_part) {
  std::int32_t count = 0;
  for (const std::int32_t p : element_part)
    count = std::max(count, p + 1);
  std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(count));
  for (std::size_t e = 0; e < element_part.size(); ++e)
    if (element_part[e] >= 0)
      members[static_cast<std::size_t>(element_part[e])].push_back(e);

  std::vector<FinePart> parts;
  std::vector<std::size_t> first_element(node_count, std::numeric_limits<std::size_t>::max());
  std::vector<std::int32_t> first_part(node_count, -1);
  std::vector<std::int32_t> local(node_count, -1);
  PartElement data;
  for (const std::vector<std::size_t>& elements : members) {
    if (elements.empty())
      continue; // a cell without elements of its own (all held by a region frame, say)
    const auto id = static_cast<std::int32_t>(parts.size());
    FinePart part;
    // The nodes, increasing, and each node's first part (by element order).
    for (const std::size_t e : elements) {
      element(e, data);
      for (const std::int32_t n : data.nodes) {
        FRAMESIM_CHECK(n >= 0 && static_cast<std::size_t>(n) < node_count, "part element node {} of {}", n, node_count);
        if (local[static_cast<std::size_t>(n)] < 0) {
          local[static_cast<std::size_t>(n)] = 0;
          part.nodes.push_back(n);
        }
        if (e < first_element[static_cast<std::size_t>(n)]) {
          first_element[static_cast<std::size_t>(n)] = e;
          first_part[static_cast<std::size_t>(n)] = id;
        }
      }
    }
    std::sort(part.nodes.begin(), part.nodes.end());
    for (std::size_t i = 0; i < part.nodes.size(); ++i)
      local[static_cast<std::size_t>(part.nodes[i])] = static_cast<std::int32_t>(i);
    const auto dofs = static_cast<Eigen::Index>(3 * part.nodes.size());
    std::vector<Eigen::Triplet<double>> entries;
    part.gradient = Eigen::MatrixXd::Zero(9, dofs);
    for (const std::size_t e : elements) {
      element(e, data);
      const auto k = static_cast<Eigen::Index>(data.nodes.size());
      FRAMESIM_CHECK(data.K.rows() == 3 * k && data.K.cols() == 3 * k && data.integrated_gradients.rows() == k,
                     "part element {}: {} nodes, stiffness {}x{}, {} gradient rows", e, k, data.K.rows(), data.K.cols(),
                     data.integrated_gradients.rows());
      for (Eigen::Index a = 0; a < k; ++a) {
        const Eigen::Index A = 3 * local[static_cast<std::size_t>(data.nodes[static_cast<std::size_t>(a)])];
        for (Eigen::Index b = 0; b < k; ++b) {
          const Eigen::Index B = 3 * local[static_cast<std::size_t>(data.nodes[static_cast<std::size_t>(b)])];
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
              if (A + r >= B + c && data.K(3 * a + r, 3 * b + c) != 0.0)
                entries.emplace_back(A + r, B + c, data.K(3 * a + r, 3 * b + c));
        }
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            part.gradient(3 * r + c, A + r) += data.integrated_gradients(a, c);
      }
      part.volume += data.volume;
    }
    FRAMESIM_CHECK(part.volume > 0.0, "a fine part of volume {}", part.volume);
    part.gradient /= part.volume;
    part.K.resize(dofs, dofs);
    part.K.setFromTriplets(entries.begin(), entries.end());
    for (const std::int32_t n : part.nodes)
      local[static_cast<std::size_t>(n)] = -1;
    parts.push_back(std::move(part));
  }
  node_part = std::move(first_part);
  return parts;
}

VoxelParts voxel_parts(const shape_functions::ShapeFunctions& shape_functions,
                       std::span<const Eigen::Vector3d> frame_rest_positions, std::span<const std::uint8_t> inside,
                       std::int32_t max_parts, std::int32_t split) {
  FRAMESIM_CHECK(max_parts >= 1 && split >= 1, "max_parts = {}, split = {}", max_parts, split);
  const auto frames = static_cast<std::int32_t>(frame_rest_positions.size());
  FRAMESIM_CHECK(frames >= 1, "voxel parts without frames");
  // Farthest-point seeds among `points` (the first is points[0]) and each point's nearest seed.
  const auto cluster = [](const std::vector<Eigen::Vector3d>& points, std::int32_t count) {
    std::vector<std::size_t> seeds{0};
    std::vector<double> distance(points.size(), std::numeric_limits<double>::infinity());
    while (static_cast<std::int32_t>(seeds.size()) < count && seeds.size() < points.size()) {
      const Eigen::Vector3d& last = points[seeds.back()];
      for (std::size_t i = 0; i < points.size(); ++i)
        distance[i] = std::min(distance[i], (points[i] - last).squaredNorm());
      seeds.push_back(static_cast<std::size_t>(std::max_element(distance.begin(), distance.end()) - distance.begin()));
    }
    std::vector<std::int32_t> nearest(points.size(), 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < seeds.size(); ++s)
        if (const double d = (points[i] - points[seeds[s]]).squaredNorm(); d < best) {
          best = d;
          nearest[i] = static_cast<std::int32_t>(s);
        }
    }
    return std::pair{nearest, static_cast<std::int32_t>(seeds.size())};
  };
  // The group of each frame: itself, or the nearest of max_parts farthest-point seeds.
  std::vector<std::int32_t> group(static_cast<std::size_t>(frames));
  std::int32_t groups = frames;
  if (frames <= max_parts) {
    for (std::int32_t f = 0; f < frames; ++f)
      group[static_cast<std::size_t>(f)] = f;
  } else {
    std::tie(group, groups) =
        cluster(std::vector<Eigen::Vector3d>(frame_rest_positions.begin(), frame_rest_positions.end()), max_parts);
  }
  // Each voxel's group: its rigid region's frame's, else that of its largest shape function.
  std::vector<std::int32_t> cell(inside.size(), -1);
  std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(groups));
  for (std::size_t v = 0; v < inside.size(); ++v) {
    if (inside[v] == 0)
      continue;
    const auto voxel = static_cast<std::int64_t>(v);
    std::int32_t owner = shape_functions.rigid_owner_of(voxel);
    if (owner < 0) {
      // The nearest frame: compact cells, whatever the material (a part stands for one rotation, so it must be
      // small where the object bends; cells of the compliance metric follow the material and can run along a
      // whole stiff layer).
      const Eigen::Vector3d centre = shape_functions.grid.centre(voxel);
      double nearest = std::numeric_limits<double>::infinity();
      for (std::int32_t f = 0; f < frames; ++f)
        if (const double d = (frame_rest_positions[static_cast<std::size_t>(f)] - centre).squaredNorm(); d < nearest) {
          nearest = d;
          owner = f;
        }
    }
    FRAMESIM_CHECK(owner >= 0 && owner < frames, "inside voxel {} has no frame", v);
    cell[v] = group[static_cast<std::size_t>(owner)];
    members[static_cast<std::size_t>(cell[v])].push_back(v);
  }
  // Each group split into up to `split` parts of nearby voxels (no more than max_parts in all).
  const std::int32_t pieces = std::max<std::int32_t>(1, std::min(split, max_parts / std::max(groups, 1)));
  VoxelParts out;
  out.part_of_voxel.assign(inside.size(), -1);
  for (const std::vector<std::size_t>& voxels : members) {
    if (voxels.empty())
      continue;
    std::vector<Eigen::Vector3d> centres;
    centres.reserve(voxels.size());
    for (const std::size_t v : voxels)
      centres.push_back(shape_functions.grid.centre(static_cast<std::int64_t>(v)));
    const auto [nearest, count] = cluster(centres, pieces);
    for (std::size_t i = 0; i < voxels.size(); ++i)
      out.part_of_voxel[voxels[i]] = out.count + nearest[i];
    out.count += count;
  }
  return out;
}

} // namespace framesim::energy
