#pragma once
/// VTK XML ImageData (.vti) output of per-voxel fields, for ParaView.
#include <filesystem>
#include <span>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/io/data_array.hpp"
#include "framesim/io/vtk_compression.hpp"

namespace framesim::io {

/// Writes per-voxel arrays of `grid` as a .vti file.
///
/// The ImageData's points are the voxel **corners**: WholeExtent 0..dims (so dims+1 points per axis),
/// Origin = grid.origin (the lower corner, metres), Spacing = grid.spacing (metres). The arrays are
/// **CellData**, one tuple per voxel in the grid's linear order (x fastest), so ParaView draws each voxel as
/// the box it occupies with its own value, without interpolation. The first scalar array is marked as the
/// active scalars. Encoding: appended raw binary, header_type UInt64, native byte order (LittleEndian on x86);
/// with `compression` ZLIB each array is stored as zlib-compressed blocks (VTK's vtkZLibDataCompressor layout,
/// which ParaView reads as it is).
///
/// @param grid       the voxel grid (dims > 0)
/// @param cell_data  arrays with grid.voxel_count() tuples each (double, float, int32 or uint8; 1..N components)
/// @param path       output file, conventionally ending in .vti
/// @throws InputError naming `path` when it cannot be written. NaN/inf values are written but logged as a warning.
void write_vti(const geometry::VoxelGrid& grid, std::span<const DataArray> cell_data, const std::filesystem::path& path,
               VtkCompression compression = VtkCompression::NONE);

} // namespace framesim::io
