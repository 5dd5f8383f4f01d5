#pragma once
/// The material points that carry mass and body forces: one per inside voxel. mass_points() is defined in
/// mass_matrix.cpp, beside the mass matrix these points give.
#include <cstdint>
#include <vector>

#include "framesim/kinematics/point_influences.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::energy {

/// Inside voxels of a material image as mass points: rest position (voxel centre), shape functions, mass.
struct MassPoints {
  std::vector<kinematics::PointInfluences> points; ///< #inside voxels, centre and sf.at(voxel)
  std::vector<double> masses;                      ///< #inside voxels ρ V, kilograms
  std::vector<double> volumes;                     ///< #inside voxels V, m³
  std::vector<std::int64_t> voxels;                ///< #inside voxels linear voxel index, increasing

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] double total_mass() const {
    double m = 0.0;
    for (double mi : masses)
      m += mi;
    return m;
  }
};

/// The inside voxels of `material` with the voxel-wise shape functions `sf` (same grid, checked), in increasing
/// voxel order. Precondition (checked): every inside voxel has at least one influence.
MassPoints mass_points(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf);

} // namespace framesim::energy
