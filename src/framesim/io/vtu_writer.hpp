#pragma once
/// VTK XML UnstructuredGrid (.vtu) output of point sets (frames, samples, probes), for ParaView.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>

#include <Eigen/Core>

#include "framesim/io/data_array.hpp"

namespace framesim::io {

/// Writes `points` as a .vtu file with one VTK_VERTEX cell per point and per-point arrays.
///
/// Points are Float64 (metres). Arrays are PointData, one tuple per point (scalars: 1 component, vectors:
/// 3, e.g. DataArray::vectors("displacement [m]", u)); the first scalar and first 3-vector array become the
/// active scalars and vectors (ParaView's Glyph filter picks them up). Encoding: appended raw binary,
/// header_type UInt64, native byte order. An empty point set gives a valid empty dataset.
///
/// @param points      #points positions, metres
/// @param point_data  arrays with points.size() tuples each (double, float, int32 or uint8)
/// @param path        output file, conventionally ending in .vtu
/// @throws InputError naming `path` when it cannot be written. NaN/inf values are written but logged as a warning.
void write_vtu(std::span<const Eigen::Vector3d> points, std::span<const DataArray> point_data,
               const std::filesystem::path& path);

/// Writes a quad surface mesh (e.g. geometry::BoundarySurface, deformed) as a .vtu file with VTK_QUAD cells.
///
/// @param points      #points vertex positions, metres
/// @param quads       #quads vertex indices into `points`
/// @param point_data  arrays with points.size() tuples each (e.g. "displacement [m]")
/// @param cell_data   arrays with quads.size() tuples each (e.g. "von_mises [Pa]")
/// @param path        output file, conventionally ending in .vtu
/// @throws InputError naming `path` when it cannot be written.
void write_vtu_quads(std::span<const Eigen::Vector3d> points, std::span<const std::array<std::int32_t, 4>> quads,
                     std::span<const DataArray> point_data, std::span<const DataArray> cell_data,
                     const std::filesystem::path& path);

/// Writes a triangle surface mesh (e.g. an embedded output mesh, deformed) as a .vtu file with VTK_TRIANGLE cells;
/// otherwise as write_vtu_quads(). A point array named "Normals" with 3 components is what ParaView shades with.
void write_vtu_triangles(std::span<const Eigen::Vector3d> points,
                         std::span<const std::array<std::int32_t, 3>> triangles, std::span<const DataArray> point_data,
                         std::span<const DataArray> cell_data, const std::filesystem::path& path);

} // namespace framesim::io
