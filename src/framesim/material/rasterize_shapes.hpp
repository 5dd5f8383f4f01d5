#pragma once
/// Material image from scene shapes (the scene path of the material stage).
#include <span>

#include "framesim/image/voxel_grid.hpp"
#include "framesim/material/material.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/material/material_shape.hpp"

namespace framesim::material {

/// Rasterizes `shapes` onto `grid`: a voxel belongs to the object when its CENTRE lies inside at least one
/// shape, and takes the material of the LAST such shape (later shapes override earlier ones). The voxel's
/// label is that shape's material index, label_names are the material names, and E (Pa), ν, ρ (kg/m³) are the
/// material's values, or the shape's override fields evaluated at the voxel centre.
///
/// @param grid       the voxel grid (metres)
/// @param materials  the scene materials; every shapes[i].material indexes it
/// @param shapes     shapes in scene order
/// @throws InputError naming the shape's location (MaterialShape::where) and the voxel when an evaluated value
///         is out of range (E > 0, 0 <= ν < 0.5, ρ > 0, all finite), and when no voxel centre lies inside any
///         shape (empty image).
/// Precondition (FRAMESIM_CHECK): every material index is valid.
MaterialImage rasterize_shapes(const image::VoxelGrid& grid, std::span<const Material> materials,
                               std::span<const MaterialShape> shapes);

} // namespace framesim::material
