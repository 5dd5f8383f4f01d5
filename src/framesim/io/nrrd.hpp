#pragma once
/// NRRD (teem) input and output of voxel fields: scalar fields and fields of several components per voxel.
///
/// File layout written by framesim (one attached-header .nrrd file, raw encoding, native byte order):
///
/// - Scalar field: dimension 3, axes x, y, z (kind "space", centering "cell"), type double (or the
///   integer type of the overload used).
/// - Multi-component field: dimension 4, type double. Axis 0 (kind "list", labelled with the caller's component
///   names) holds the components of each voxel; axes 1..3 are x, y, z. The caller's key/value pairs follow the
///   geometry keys (material/material_nrrd.hpp stores material images this way).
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
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/io/scalar_image.hpp"

namespace framesim::io {

/// A voxel field of `components` doubles per voxel with the NRRD key/value pairs stored beside it.
struct ComponentImage {
  geometry::VoxelGrid grid;
  unsigned components = 1;
  /// components × grid.voxel_count() values, the components of one voxel together, voxels x fastest.
  std::vector<double> values;
  /// Key/value pairs of the file other than framesim's exact geometry keys, in file order.
  std::vector<std::pair<std::string, std::string>> keys;

  /// The value of key `key`, if the file has it.
  [[nodiscard]] std::optional<std::string> key(const std::string& key) const;
};

/// Writes `image` as a 4D NRRD of doubles: axis 0 (a "list" axis labelled `component_names`, e.g. "E,nu,rho")
/// holds image.components values per voxel, then x, y, z; image.keys are stored after the geometry keys.
/// Precondition: image.values has image.components × image.grid.voxel_count() entries.
/// @throws InputError when the file cannot be written (naming the path and teem's message).
void write_component_nrrd(const ComponentImage& image, const std::string& component_names,
                          const std::filesystem::path& path);

/// Reads a 4D NRRD whose first axis has `components` entries per voxel (any scalar type, converted to double);
/// the round trip of write_component_nrrd() is bit-exact. `what` names the content in the error message
/// (e.g. "a material image (E, nu, rho, inside, label)").
/// @throws InputError naming the path when the file is unreadable or not a NRRD, has another dimension or first
///         axis size, or geometry that is not an axis-aligned grid.
[[nodiscard]] ComponentImage read_component_nrrd(const std::filesystem::path& path, unsigned components,
                                                 const std::string& what);

/// Writes one value per voxel of `grid` (grid.voxel_count() values, x fastest) as a 3D NRRD of doubles.
/// @throws InputError when the file cannot be written.
void write_scalar_nrrd(const geometry::VoxelGrid& grid, std::span<const double> values,
                       const std::filesystem::path& path);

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
