#include "framesim/shape_functions/kernel_weights.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/shape_functions/normalization.hpp"

namespace framesim::shape_functions {

RegionDistance region_distance(const Eigen::Vector3d& x, const Eigen::AlignedBox3d& region) {
  RegionDistance r;
  const Eigen::Vector3d closest = x.cwiseMax(region.min()).cwiseMin(region.max());
  r.offset = x - closest;
  for (int a = 0; a < 3; ++a)
    r.active[a] = (x[a] < region.min()[a] || x[a] > region.max()[a]) ? 1.0 : 0.0;
  r.d = r.offset.norm();
  if (r.d > 0.0) {
    const Eigen::Vector3d normal = r.offset / r.d;
    r.gradient = normal;
    r.hessian = (Eigen::Matrix3d(r.active.asDiagonal()) - normal * normal.transpose()) / r.d;
  }
  return r;
}

Influence shepard_kernel(const RegionDistance& r, double power) {
  FRAMESIM_CHECK(r.d > 0.0, "Shepard kernel evaluated at its own frame");
  Influence f;
  const double w = std::pow(r.d, -power);
  f.weight = w;
  f.gradient = -power * w / r.d * r.gradient;
  f.hessian =
      power * (power + 1.0) * w / (r.d * r.d) * r.gradient * r.gradient.transpose() - power * w / r.d * r.hessian;
  return f;
}

Influence hat_kernel(const RegionDistance& r, double radius) {
  Influence f;
  const double R2 = radius * radius;
  const double u = 1.0 - r.d * r.d / R2;
  if (u <= 0.0)
    return f;
  // In terms of ρ = d² = |offset|²: ∇ρ = 2·offset, ∇²ρ = 2·P (P = active components).
  const Eigen::Vector3d drho = 2.0 * r.offset;
  const Eigen::Matrix3d ddrho = 2.0 * Eigen::Matrix3d(r.active.asDiagonal());
  const double w1 = -3.0 * u * u / R2;
  const double w2 = 6.0 * u / (R2 * R2);
  f.weight = u * u * u;
  f.gradient = w1 * drho;
  f.hessian = w2 * drho * drho.transpose() + w1 * ddrho;
  return f;
}

std::vector<Influence> kernel_influences(const ShapeFunctions& sf, const Eigen::Vector3d& x) {
  const auto frame_count = static_cast<std::int32_t>(sf.frame_regions.size());
  FRAMESIM_CHECK(frame_count > 0, "shape functions without frames");
  const auto k = static_cast<std::size_t>(sf.influences);
  std::vector<Influence> raw;
  raw.reserve(static_cast<std::size_t>(frame_count));
  std::int32_t nearest = 0;
  double nearest_d = std::numeric_limits<double>::infinity();
  std::vector<std::int32_t> containing;
  for (std::int32_t i = 0; i < frame_count; ++i) {
    const RegionDistance r = region_distance(x, sf.frame_regions[static_cast<std::size_t>(i)]);
    if (r.d < nearest_d) {
      nearest_d = r.d;
      nearest = i;
    }
    if (r.d <= 0.0) {
      containing.push_back(i);
      continue;
    }
    Influence f =
        sf.kind == ShapeFunctionKind::HAT ? hat_kernel(r, sf.hat_radius) : shepard_kernel(r, sf.shepard_power);
    f.frame = i;
    if (f.weight > 0.0)
      raw.push_back(f);
  }
  std::vector<Influence> out;
  if (!containing.empty()) {
    // At a frame (its seed region), that frame alone moves the point; ties share the weight equally.
    for (std::int32_t i : containing) {
      Influence f;
      f.frame = i;
      f.weight = 1.0 / static_cast<double>(containing.size());
      out.push_back(f);
    }
    if (out.size() > k)
      out.resize(k);
    normalize_influences(out);
    return out;
  }
  if (raw.empty()) {
    Influence f;
    f.frame = nearest;
    f.weight = 1.0;
    out.push_back(f);
    return out;
  }
  const std::size_t keep = std::min(k, raw.size());
  std::partial_sort(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(keep), raw.end(),
                    [](const Influence& a, const Influence& b) {
                      return a.weight > b.weight || (a.weight == b.weight && a.frame < b.frame);
                    });
  raw.resize(keep);
  normalize_influences(raw);
  return raw;
}

} // namespace framesim::shape_functions
