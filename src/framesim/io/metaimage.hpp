#pragma once
/// MetaImage (.mhd + raw file, or single-file .mha) input and output of scalar voxel volumes.
///
/// Hand-written rather than through ITK: the format is a short "Key = Value" text header followed by (or
/// pointing to) raw binary data, and ITK would be a very large dependency for parsing it.
///
/// Reading supports ObjectType = Image, NDims = 3, DimSize, ElementSpacing (or ElementSize), Offset (or Position,
/// Origin), TransformMatrix (or Orientation, Rotation), ElementType MET_CHAR, MET_UCHAR, MET_SHORT, MET_USHORT,
/// MET_INT, MET_UINT, MET_LONG, MET_ULONG (4 bytes, as in MetaIO), MET_LONG_LONG, MET_ULONG_LONG, MET_FLOAT,
/// MET_DOUBLE, ElementByteOrderMSB / BinaryDataByteOrderMSB (bytes are swapped when they differ from the host),
/// ElementNumberOfChannels = 1, HeaderSize (bytes skipped at the start of the data; -1: the data is at the end of
/// the file), CompressedData = True (zlib) and ElementDataFile (LOCAL: the data follows the header; otherwise a
/// file name relative to the header's directory). ElementDataFile must be the last key, as in MetaIO. Keys are
/// matched case-insensitively; AnatomicalOrientation, CenterOfRotation and unknown keys are ignored (unknown
/// keys with a debug log).
///
/// Geometry follows the MetaImage convention, which is also the NRRD one (see nrrd.hpp): Offset is the centre
/// of the first voxel, so grid.origin = Offset − ½·spacing. The rows of TransformMatrix are the directions of
/// the file's axes (as ITK writes them); only axis-aligned matrices are supported: a permutation of the axes
/// and negative directions are turned into a grid with x, y, z order and positive spacing (the voxels are
/// reordered to match), rotated or sheared matrices are rejected. Like the NRRD writer, write_metaimage()
/// also stores the exact grid origin and spacing (17 significant digits) in keys FramesimOrigin and
/// FramesimSpacing, used by the reader when they agree with Offset and ElementSpacing, so that the round trip
/// is bit-exact.
#include <cstdint>
#include <filesystem>
#include <span>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/io/scalar_image.hpp"

namespace framesim::io {

/// Reads a 3D scalar MetaImage (.mhd with a separate data file, or .mha) and converts its values to double,
/// reordered into the grid's voxel order (x fastest).
/// @param path  the header (.mhd) or single-file image (.mha)
/// @param unit  length of one file unit in metres (1 when the file is in metres, 1e-3 for millimetres);
///              multiplies ElementSpacing and Offset, nothing else
/// @throws InputError naming the path (and the header line where there is one) when the header is missing,
///         unreadable or malformed, a required key (NDims, DimSize, ElementType, ElementDataFile) is missing, the
///         image is not a 3D scalar volume, sizes or spacings are not positive, the element type is unknown, the
///         transform is not axis-aligned, or the data file is missing, shorter or longer than the image.
[[nodiscard]] ScalarImage read_metaimage(const std::filesystem::path& path, double unit = 1.0);

/// Writes one double per voxel of `grid` (grid.voxel_count() values, x fastest) as a MetaImage of MET_DOUBLE:
/// `path` ending in .mha gives one file; any other extension (normally .mhd) gives the header at `path` and
/// the data next to it, with the extension replaced by .raw. Lengths are written in metres, in host byte order.
/// @throws InputError when a file cannot be written.
void write_metaimage(const geometry::VoxelGrid& grid, std::span<const double> values,
                     const std::filesystem::path& path);

/// Writes a labelled volume: one int32 per voxel of `grid`, as a MetaImage of MET_INT (see above).
void write_metaimage(const geometry::VoxelGrid& grid, std::span<const std::int32_t> values,
                     const std::filesystem::path& path);

/// Writes one byte per voxel of `grid` (a mask or uint8 labels), as a MetaImage of MET_UCHAR (see above).
void write_metaimage(const geometry::VoxelGrid& grid, std::span<const std::uint8_t> values,
                     const std::filesystem::path& path);

} // namespace framesim::io
