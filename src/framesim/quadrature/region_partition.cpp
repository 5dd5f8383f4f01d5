#include "framesim/quadrature/region_partition.hpp"

#include <algorithm>
#include <unordered_map>

#include "framesim/core/error.hpp"

namespace framesim::quadrature {

namespace {

struct KeyHash {
  std::size_t operator()(const std::vector<std::int32_t>& key) const {
    std::size_t h = 1469598103934665603ull;
    for (std::int32_t x : key)
      h = (h ^ static_cast<std::uint32_t>(x)) * 1099511628211ull;
    return h;
  }
};

// Group id per voxel (-1 outside): equal label, rigid owner and influence set.
std::vector<std::int32_t> group_ids(const material::MaterialImage& material,
                                    const shape_functions::ShapeFunctions& sf) {
  const std::int64_t n = material.grid.voxel_count();
  std::vector<std::int32_t> group(static_cast<std::size_t>(n), -1);
  std::unordered_map<std::vector<std::int32_t>, std::int32_t, KeyHash> ids;
  std::vector<std::int32_t> key;
  for (std::int64_t v = 0; v < n; ++v) {
    const auto u = static_cast<std::size_t>(v);
    if (!material.inside[u])
      continue;
    const int count = sf.count(v);
    FRAMESIM_CHECK(count > 0, "partition_regions: inside voxel {} has no influence", v);
    key.assign({material.label[u], sf.rigid_owner_of(v)});
    for (int s = 0; s < count; ++s)
      key.push_back(sf.frames[sf.slot(v, s)]);
    std::sort(key.begin() + 2, key.end());
    const auto [it, inserted] = ids.try_emplace(key, static_cast<std::int32_t>(ids.size()));
    group[u] = it->second;
  }
  return group;
}

} // namespace

RegionPartition partition_regions(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                                  bool split_disconnected) {
  const geometry::VoxelGrid& grid = material.grid;
  FRAMESIM_CHECK(grid.dims == sf.grid.dims, "partition_regions: material and shape functions differ in grid");
  const std::vector<std::int32_t> group = group_ids(material, sf);
  const std::int64_t n = grid.voxel_count();
  RegionPartition p;
  p.voxel_region.assign(static_cast<std::size_t>(n), -1);

  if (!split_disconnected) {
    std::vector<std::int32_t> region_of_group;
    for (std::int64_t v = 0; v < n; ++v) {
      const std::int32_t g = group[static_cast<std::size_t>(v)];
      if (g < 0)
        continue;
      if (static_cast<std::size_t>(g) >= region_of_group.size())
        region_of_group.resize(static_cast<std::size_t>(g) + 1, -1);
      std::int32_t& r = region_of_group[static_cast<std::size_t>(g)];
      if (r < 0) {
        r = static_cast<std::int32_t>(p.regions.size());
        p.regions.emplace_back();
      }
      p.voxel_region[static_cast<std::size_t>(v)] = r;
      p.regions[static_cast<std::size_t>(r)].push_back(v);
    }
    return p;
  }

  // Flood fill each 26-connected component of equal group id, seeded in increasing voxel order.
  std::vector<std::int64_t> stack;
  for (std::int64_t start = 0; start < n; ++start) {
    const std::int32_t g = group[static_cast<std::size_t>(start)];
    if (g < 0 || p.voxel_region[static_cast<std::size_t>(start)] >= 0)
      continue;
    const auto r = static_cast<std::int32_t>(p.regions.size());
    std::vector<std::int64_t>& voxels = p.regions.emplace_back();
    p.voxel_region[static_cast<std::size_t>(start)] = r;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::int64_t v = stack.back();
      stack.pop_back();
      voxels.push_back(v);
      const Eigen::Vector3i ijk = grid.coords(v);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i q = ijk + Eigen::Vector3i(dx, dy, dz);
            if (!grid.contains(q))
              continue;
            const auto w = static_cast<std::size_t>(grid.index(q));
            if (group[w] == g && p.voxel_region[w] < 0) {
              p.voxel_region[w] = r;
              stack.push_back(static_cast<std::int64_t>(w));
            }
          }
    }
    std::sort(voxels.begin(), voxels.end());
  }
  return p;
}

} // namespace framesim::quadrature
