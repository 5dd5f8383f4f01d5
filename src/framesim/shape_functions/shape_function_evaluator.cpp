#include "framesim/shape_functions/shape_function_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "framesim/core/error.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/shape_functions/kernel_weights.hpp"
#include "framesim/shape_functions/normalization.hpp"

namespace framesim::shape_functions {

ShapeFunctionEvaluator::ShapeFunctionEvaluator(const ShapeFunctions& shape_functions,
                                               const material::MaterialImage& material)
    : m_sf(shape_functions), m_material(material) {
  const geometry::VoxelGrid& grid = material.grid;
  FRAMESIM_CHECK(grid.voxel_count() == shape_functions.grid.voxel_count(), "grid mismatch");
  FRAMESIM_CHECK(grid.voxel_count() < std::numeric_limits<std::int32_t>::max(), "grid too large");
  // Every voxel of the grid is traversable; inside voxels are the seeds, labelled by their own index.
  const std::vector<double> everywhere(static_cast<std::size_t>(grid.voxel_count()), 1.0);
  std::vector<distance::Seed> seeds;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (material.inside[static_cast<std::size_t>(v)])
      seeds.push_back({v, 0.0, static_cast<std::int32_t>(v)});
  FRAMESIM_CHECK(!seeds.empty(), "material image without inside voxels");
  m_nearest_inside = distance::propagate(grid, everywhere, seeds, distance::Method::DIJKSTRA).label;
}

PointShapeFunctions ShapeFunctionEvaluator::evaluate(const Eigen::Vector3d& point) const {
  const geometry::VoxelGrid& grid = m_material.grid;
  PointShapeFunctions out;
  const Eigen::Vector3i containing = grid.voxel_of(point);
  const bool in_grid = grid.contains(containing);
  const Eigen::Vector3i clamped = containing.cwiseMax(0).cwiseMin(grid.dims - Eigen::Vector3i::Ones());
  out.nearest_inside_voxel = m_nearest_inside[static_cast<std::size_t>(grid.index(clamped))];
  const bool inside = in_grid && m_material.inside[static_cast<std::size_t>(grid.index(containing))];

  if (!voxel_sampled(m_sf.kind)) {
    out.influences = kernel_influences(m_sf, point);
    out.location = inside ? PointLocation::INSIDE : PointLocation::NEAR_SURFACE;
    return out;
  }

  // Trilinear coefficients of the 8 voxel centres around the point.
  const Eigen::Vector3d local = (point - grid.origin).cwiseQuotient(grid.spacing) - Eigen::Vector3d::Constant(0.5);
  const Eigen::Vector3i base = local.array().floor().cast<int>();
  const Eigen::Vector3d t = local - base.cast<double>();
  std::vector<Influence> blend;
  double total = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3i o(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
    const Eigen::Vector3i c = base + o;
    if (!grid.contains(c))
      continue;
    const std::int64_t v = grid.index(c);
    if (!m_material.inside[static_cast<std::size_t>(v)])
      continue;
    double beta = 1.0;
    for (int a = 0; a < 3; ++a)
      beta *= o[a] ? t[a] : 1.0 - t[a];
    if (beta <= 0.0)
      continue;
    total += beta;
    for (const Influence& f : m_sf.at(v)) {
      auto it = std::find_if(blend.begin(), blend.end(), [&](const Influence& g) { return g.frame == f.frame; });
      if (it == blend.end()) {
        blend.push_back(Influence{f.frame, 0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()});
        it = blend.end() - 1;
      }
      it->weight += beta * f.weight;
      it->gradient += beta * f.gradient;
      it->hessian += beta * f.hessian;
    }
  }

  if (total <= 0.0) {
    out.location = PointLocation::FAR_OUTSIDE;
    out.influences = m_sf.at(out.nearest_inside_voxel);
    for (Influence& f : out.influences) {
      f.gradient.setZero();
      f.hessian.setZero();
    }
    return out;
  }
  out.location = inside ? PointLocation::INSIDE : PointLocation::NEAR_SURFACE;
  for (Influence& f : blend) {
    f.weight /= total;
    f.gradient /= total;
    f.hessian /= total;
  }
  std::sort(blend.begin(), blend.end(), [](const Influence& a, const Influence& b) {
    return a.weight > b.weight || (a.weight == b.weight && a.frame < b.frame);
  });
  const auto k = static_cast<std::size_t>(m_sf.influences);
  if (blend.size() > k)
    blend.resize(k);
  while (!blend.empty() && blend.back().weight <= 0.0)
    blend.pop_back();
  double sum = 0.0;
  for (const Influence& f : blend)
    sum += f.weight;
  for (Influence& f : blend)
    f.weight /= sum;
  enforce_derivative_partition(blend, m_sf.has_hessians);
  out.influences = std::move(blend);
  return out;
}

} // namespace framesim::shape_functions
