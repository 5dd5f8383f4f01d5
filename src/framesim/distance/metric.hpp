#pragma once
/// Distance metrics on the material image: Euclidean-geodesic and compliance (∫ E_ref / E ds).
#include <string_view>
#include <vector>

#include "framesim/material/material_image.hpp"

namespace framesim::distance {

/// Which length a path through the material has.
enum class Metric {
  EUCLIDEAN,  ///< geometric length inside the object (geodesic distance)
  COMPLIANCE, ///< ∫ E_ref / E(x) |dx| (Faure et al. 2011, "compliance distance"), metres of the stiffest material
};

/// How distances are propagated over the voxels.
enum class Method {
  DIJKSTRA,      ///< 26-neighbour graph, edge (a,b) of length ℓ costs ℓ·½(s_a + s_b)
  FAST_MARCHING, ///< 6-neighbour upwind eikonal solve of |∇d| = s
};

/// Per-voxel slowness s (dimensionless): the metric's length of a unit Euclidean step through the voxel.
/// Outside voxels have slowness 0 and are never traversed.
struct Slowness {
  std::vector<double> values;     ///< #voxels, s >= 1 inside for COMPLIANCE (stiffest voxel has s = 1), 1 for EUCLIDEAN
  double reference_modulus = 0.0; ///< E_ref in pascals (the largest inside E); 0 for EUCLIDEAN
};

/// Slowness of `metric` on `material`: 1 inside for EUCLIDEAN, E_ref / E for COMPLIANCE with E_ref the
/// largest inside Young's modulus, so compliance distances are in metres of the stiffest material.
/// Precondition: every inside voxel has E > 0.
Slowness slowness(const material::MaterialImage& material, Metric metric);

/// "euclidean" / "compliance"; and the reverse, returning false for an unknown name.
std::string_view to_string(Metric metric);
std::string_view to_string(Method method);
bool parse_metric(std::string_view name, Metric& out);
bool parse_method(std::string_view name, Method& out);

} // namespace framesim::distance
