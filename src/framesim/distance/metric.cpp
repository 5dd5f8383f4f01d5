#include "framesim/distance/metric.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/core/parse_name.hpp"

namespace framesim::distance {

Slowness slowness(const material::MaterialImage& material, Metric metric) {
  const auto n = static_cast<std::size_t>(material.grid.voxel_count());
  FRAMESIM_CHECK(material.inside.size() == n && material.youngs_modulus.size() == n,
                 "material image arrays ({} inside, {} E) do not match the grid's {} voxels", material.inside.size(),
                 material.youngs_modulus.size(), n);
  Slowness out;
  out.values.assign(n, 0.0);
  if (metric == Metric::EUCLIDEAN) {
    for (std::size_t v = 0; v < n; ++v)
      out.values[v] = material.inside[v] != 0 ? 1.0 : 0.0;
    return out;
  }
  // E_ref = the stiffest inside voxel, so the stiffest material has s = 1 and distances are in its metres.
  double e_ref = 0.0;
  for (std::size_t v = 0; v < n; ++v) {
    if (material.inside[v] == 0)
      continue;
    const double e = material.youngs_modulus[v];
    if (!(std::isfinite(e) && e > 0.0)) {
      const Eigen::Vector3i ijk = material.grid.coords(static_cast<std::int64_t>(v));
      throw InputError(fmt::format("material image: inside voxel {} ({}, {}, {}) has Young's modulus {} Pa; the "
                                   "compliance distance needs a finite E > 0 in every inside voxel",
                                   v, ijk.x(), ijk.y(), ijk.z(), e));
    }
    e_ref = std::max(e_ref, e);
  }
  out.reference_modulus = e_ref;
  for (std::size_t v = 0; v < n; ++v)
    if (material.inside[v] != 0)
      out.values[v] = e_ref / material.youngs_modulus[v];
  return out;
}

// Names of the distance enums as they appear in scene files ("compliance", "fast_marching").

std::string_view to_string(Metric metric) {
  switch (metric) {
  case Metric::EUCLIDEAN:
    return "euclidean";
  case Metric::COMPLIANCE:
    return "compliance";
  }
  return "unknown";
}

std::string_view to_string(Method method) {
  switch (method) {
  case Method::DIJKSTRA:
    return "dijkstra";
  case Method::FAST_MARCHING:
    return "fast_marching";
  }
  return "unknown";
}

bool parse_metric(std::string_view name, Metric& out) {
  static constexpr Metric ALL_METRIC[] = {Metric::EUCLIDEAN, Metric::COMPLIANCE};
  return parse_name<Metric>(name, ALL_METRIC, out);
}

bool parse_method(std::string_view name, Method& out) {
  static constexpr Method ALL_METHOD[] = {Method::DIJKSTRA, Method::FAST_MARCHING};
  return parse_name<Method>(name, ALL_METHOD, out);
}

} // namespace framesim::distance
