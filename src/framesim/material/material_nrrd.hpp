#pragma once
/// Material images on disk: one NRRD file of 5 components per voxel, written and read through
/// io::write_component_nrrd() / io::read_component_nrrd().
///
/// Layout: dimension 4, type double. Axis 0 (kind "list", label "E,nu,rho,inside,label") holds the 5 components
/// of each voxel: E [Pa], ν [-], ρ [kg/m³], inside (0 or 1), label (an int32 stored exactly as a double). Axes 1..3
/// are x, y, z with the geometry of io/nrrd.hpp (exact origin and spacing keys, so the round trip is bit-exact).
/// Key "framesim_format" is "material-image 1"; key "framesim_label_names" holds the label names as a JSON array
/// of strings.
#include <filesystem>

#include "framesim/material/material_image.hpp"

namespace framesim::material {

/// Writes a material image (E, ν, ρ, inside, label, label names and grid) to one NRRD file; see the file comment
/// for the layout. Precondition: all arrays of `image` have image.grid.voxel_count() entries.
/// @throws InputError when the file cannot be written (naming the path and teem's message).
void write_material_nrrd(const MaterialImage& image, const std::filesystem::path& path);

/// Reads a material image written by write_material_nrrd(); the round trip is bit-exact.
/// @throws InputError naming the path when the file is unreadable or not a NRRD, has the wrong dimension, axis
///         sizes, kinds or geometry, or holds invalid values (inside not 0/1, non-integral label, non-finite or
///         non-positive E / ρ, or ν outside [0, 0.5) in an inside voxel; malformed label names).
[[nodiscard]] MaterialImage read_material_nrrd(const std::filesystem::path& path);

} // namespace framesim::material
