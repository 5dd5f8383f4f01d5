#pragma once
/// Material image from scene shapes (the scene path of the material stage).
#include <span>

#include "framesim/geometry/voxel_grid.hpp"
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
MaterialImage rasterize_shapes(const geometry::VoxelGrid& grid, std::span<const Material> materials,
                               std::span<const MaterialShape> shapes);

/// Paints `shapes` over an existing material image (the scene path of a /material_image with /shapes: an implant
/// or a tumour drawn into a CT volume). Voxels whose CENTRE lies inside a shape take the last such shape's material,
/// inside or outside before; all other voxels keep theirs. When image.label_names are the material names (a label
/// image), labels stay the material indices; otherwise (an image of E, labelled "volume") the material names are
/// appended to label_names and a painted voxel's label is the image's label count plus the material index.
///
/// @throws InputError as rasterize_shapes for out-of-range values, and naming the shapes and the grid when no voxel
///         centre of the image lies inside any of them.
/// Precondition (FRAMESIM_CHECK): every material index is valid.
MaterialImage paint_shapes(MaterialImage image, std::span<const Material> materials,
                           std::span<const MaterialShape> shapes);

} // namespace framesim::material
