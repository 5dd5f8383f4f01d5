#pragma once
/// NRRD (teem) input and output of material images and scalar voxel fields.
///
/// File layout written by framesim (one attached-header .nrrd file, raw encoding, native byte order):
///
/// - Scalar field: dimension 3, axes x, y, z (kind "space", centering "cell"), type double (or the
///   integer type of the overload used).
/// - Material image: dimension 4, type double. Axis 0 (kind "list", label "E,nu,rho,inside,label") holds
///   the 5 components of each voxel: E [Pa], ν [-], ρ [kg/m³], inside (0 or 1), label (an int32 stored exactly
///   as a double). Axes 1..3 are x, y, z. Key "framesim_label_names" holds the label names as a JSON array of
///   strings; key "framesim_format" is "material-image 1".
///
/// Geometry follows the NRRD convention: "space origin" is the centre of the first voxel,
/// grid.origin + ½·spacing, "space directions" are diag(spacing), "space units" are "m". Because
/// (o + ½s) − ½s is not always exactly o in floating point, the exact grid origin and spacing are also stored
/// with 17 significant digits in keys "framesim_origin" and "framesim_spacing"; a reader uses them when they
/// agree with the space fields (so files edited by other tools still read correctly), making the round trip
/// bit-exact.
///
/// Reading accepts NRRD files from other tools too: any scalar type; 3 spatial axes; geometry from
/// axis-aligned "space directions" and "space origin" (negative directions flip the axis so that the grid has
/// positive spacing), or from per-axis "spacings" and "axis mins"; space units "m", "cm", "mm", "um" (converted
/// to metres) or none (taken as metres). Without geometry the spacing is 1 and the origin 0.
///
/// teem keeps its error messages in a global buffer (biff): these functions are not thread-safe.
#include <cstdint>
#include <filesystem>
#include <span>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/io/scalar_image.hpp"
#include "framesim/material/material_image.hpp"

namespace framesim::io {

/// Writes a material image (E, ν, ρ, inside, label, label names and grid) to one NRRD file; see the file
/// comment for the layout. Precondition: all arrays of `image` have image.grid.voxel_count() entries.
/// @throws InputError when the file cannot be written (naming the path and teem's message).
void write_material_nrrd(const material::MaterialImage& image, const std::filesystem::path& path);

/// Reads a material image written by write_material_nrrd(); the round trip is bit-exact.
/// @throws InputError naming the path when the file is unreadable or not a NRRD, has the wrong dimension, axis
///         sizes, kinds or geometry, or holds invalid values (inside not 0/1, non-integral label, non-finite or
///         non-positive E / ρ, or ν outside [0, 0.5) in an inside voxel; malformed label names).
[[nodiscard]] material::MaterialImage read_material_nrrd(const std::filesystem::path& path);

/// Writes one value per voxel of `grid` (grid.voxel_count() values, x fastest) as a 3D NRRD of doubles.
/// @throws InputError when the file cannot be written.
void write_scalar_nrrd(const geometry::VoxelGrid& grid, std::span<const double> values, const std::filesystem::path& path);

/// Writes a labelled volume: one int32 per voxel of `grid` (e.g. material labels), as a 3D NRRD of int32.
void write_scalar_nrrd(const geometry::VoxelGrid& grid, std::span<const std::int32_t> values,
                       const std::filesystem::path& path);

/// Writes one byte per voxel of `grid` (e.g. a mask or uint8 labels), as a 3D NRRD of uint8.
void write_scalar_nrrd(const geometry::VoxelGrid& grid, std::span<const std::uint8_t> values,
                       const std::filesystem::path& path);

/// Reads a 3D scalar NRRD of any scalar type (or 4D with a first axis of size 1) and converts its values to
/// double. Geometry: see the file comment; the round trip of write_scalar_nrrd() is bit-exact.
/// @throws InputError naming the path when the file is unreadable, not a scalar volume, or its geometry is not
///         an axis-aligned grid (rotated or sheared space directions are not supported).
[[nodiscard]] ScalarImage read_scalar_nrrd(const std::filesystem::path& path);

} // namespace framesim::io
