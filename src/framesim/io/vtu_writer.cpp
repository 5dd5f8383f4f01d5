#include "framesim/io/vtu_writer.hpp"

#include <cstdint>
#include <numeric>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/vtk_appended_data.hpp"

namespace framesim::io {

namespace {

/// The first scalar and first 3-vector arrays (other than "Normals", which become the active normals), checked to
/// have `n` tuples each.
std::string data_section(const char* tag, std::span<const DataArray> arrays, std::size_t n, const char* what,
                         detail::VtkAppendedData& data) {
  const DataArray* scalars = nullptr;
  const DataArray* vectors = nullptr;
  const DataArray* normals = nullptr;
  for (const auto& array : arrays) {
    FRAMESIM_CHECK(array.tuple_count() == n && array.value_count() == n * static_cast<std::size_t>(array.components),
                   "{} array '{}' has {} values ({} components) for {} {}", tag, array.name, array.value_count(),
                   array.components, n, what);
    if (scalars == nullptr && array.components == 1)
      scalars = &array;
    if (normals == nullptr && array.components == 3 && array.name == "Normals")
      normals = &array;
    else if (vectors == nullptr && array.components == 3)
      vectors = &array;
  }
  std::string text = fmt::format("      <{}", tag);
  if (scalars != nullptr)
    text += fmt::format(" Scalars=\"{}\"", detail::xml_escape(scalars->name));
  if (vectors != nullptr)
    text += fmt::format(" Vectors=\"{}\"", detail::xml_escape(vectors->name));
  if (normals != nullptr)
    text += " Normals=\"Normals\"";
  text += ">\n";
  for (const auto& array : arrays)
    text += "        " + data.element(array) + "\n";
  text += fmt::format("      </{}>\n", tag);
  return text;
}

void write_unstructured(std::span<const Eigen::Vector3d> points, std::span<const std::int32_t> connectivity,
                        std::span<const std::int32_t> offsets, std::span<const std::uint8_t> types,
                        std::span<const DataArray> point_data, std::span<const DataArray> cell_data,
                        const std::filesystem::path& path) {
  const std::size_t n = points.size();
  const std::size_t cells = types.size();
  FRAMESIM_CHECK(n < std::size_t{1} << 31, "{} points exceed the Int32 connectivity", n);
  detail::VtkAppendedData data(path);
  std::string text = detail::vtk_file_open("UnstructuredGrid");
  text += fmt::format("  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, cells);
  text += data_section("PointData", point_data, n, "points", data);
  text += data_section("CellData", cell_data, cells, "cells", data);
  text += "      <Points>\n";
  text += "        " + data.element(DataArray::vectors("Points", points)) + "\n";
  text += "      </Points>\n      <Cells>\n";
  text += "        " + data.element(DataArray::scalars<std::int32_t>("connectivity", connectivity)) + "\n";
  text += "        " + data.element(DataArray::scalars<std::int32_t>("offsets", offsets)) + "\n";
  text += "        " + data.element(DataArray::scalars<std::uint8_t>("types", types)) + "\n";
  text += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  detail::write_vtk_file(path, text, data);
}

} // namespace

void write_vtu(std::span<const Eigen::Vector3d> points, std::span<const DataArray> point_data,
               const std::filesystem::path& path) {
  const std::size_t n = points.size();
  // VTK_VERTEX cells: cell i is point i. The 1.0 format wants connectivity and offsets as separate arrays.
  std::vector<std::int32_t> connectivity(n);
  std::iota(connectivity.begin(), connectivity.end(), 0);
  std::vector<std::int32_t> offsets(n);
  std::iota(offsets.begin(), offsets.end(), 1);
  constexpr std::uint8_t VTK_VERTEX = 1;
  const std::vector<std::uint8_t> types(n, VTK_VERTEX);
  write_unstructured(points, connectivity, offsets, types, point_data, {}, path);
}

namespace {

/// Cells of N vertices each, all of VTK type `type`.
template <std::size_t N>
void write_polygons(std::span<const Eigen::Vector3d> points, std::span<const std::array<std::int32_t, N>> cells,
                    std::uint8_t type, std::span<const DataArray> point_data, std::span<const DataArray> cell_data,
                    const std::filesystem::path& path) {
  const std::size_t n = points.size();
  std::vector<std::int32_t> connectivity;
  connectivity.reserve(N * cells.size());
  for (const auto& cell : cells)
    for (std::int32_t v : cell) {
      FRAMESIM_CHECK(v >= 0 && static_cast<std::size_t>(v) < n, "cell vertex {} of {} points", v, n);
      connectivity.push_back(v);
    }
  std::vector<std::int32_t> offsets(cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c)
    offsets[c] = static_cast<std::int32_t>(N * (c + 1));
  const std::vector<std::uint8_t> types(cells.size(), type);
  write_unstructured(points, connectivity, offsets, types, point_data, cell_data, path);
}

} // namespace

void write_vtu_quads(std::span<const Eigen::Vector3d> points, std::span<const std::array<std::int32_t, 4>> quads,
                     std::span<const DataArray> point_data, std::span<const DataArray> cell_data,
                     const std::filesystem::path& path) {
  constexpr std::uint8_t VTK_QUAD = 9;
  write_polygons<4>(points, quads, VTK_QUAD, point_data, cell_data, path);
}

void write_vtu_triangles(std::span<const Eigen::Vector3d> points,
                         std::span<const std::array<std::int32_t, 3>> triangles, std::span<const DataArray> point_data,
                         std::span<const DataArray> cell_data, const std::filesystem::path& path) {
  constexpr std::uint8_t VTK_TRIANGLE = 5;
  write_polygons<3>(points, triangles, VTK_TRIANGLE, point_data, cell_data, path);
}

} // namespace framesim::io
