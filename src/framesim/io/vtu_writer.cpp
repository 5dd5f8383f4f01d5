#include "framesim/io/vtu_writer.hpp"

#include <cstdint>
#include <numeric>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/vtk_appended_data.hpp"

namespace framesim::io {

void write_vtu(std::span<const Eigen::Vector3d> points, std::span<const DataArray> point_data,
               const std::filesystem::path& path) {
  const std::size_t n = points.size();
  const DataArray* scalars = nullptr;
  const DataArray* vectors = nullptr;
  for (const auto& array : point_data) {
    FRAMESIM_CHECK(array.tuple_count() == n && array.value_count() == n * static_cast<std::size_t>(array.components),
                   "point array '{}' has {} values ({} components) for {} points", array.name, array.value_count(),
                   array.components, n);
    if (scalars == nullptr && array.components == 1)
      scalars = &array;
    if (vectors == nullptr && array.components == 3)
      vectors = &array;
  }
  // VTK_VERTEX cells: cell i is point i. The 1.0 format wants connectivity and offsets as separate arrays.
  std::vector<std::int32_t> connectivity(n);
  std::iota(connectivity.begin(), connectivity.end(), 0);
  std::vector<std::int32_t> offsets(n);
  std::iota(offsets.begin(), offsets.end(), 1);
  constexpr std::uint8_t VTK_VERTEX = 1;
  const std::vector<std::uint8_t> types(n, VTK_VERTEX);
  FRAMESIM_CHECK(n < std::size_t{1} << 31, "{} points exceed the Int32 connectivity", n);

  detail::VtkAppendedData data(path);
  std::string text = detail::vtk_file_open("UnstructuredGrid");
  text += fmt::format("  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  text += "      <PointData";
  if (scalars != nullptr)
    text += fmt::format(" Scalars=\"{}\"", detail::xml_escape(scalars->name));
  if (vectors != nullptr)
    text += fmt::format(" Vectors=\"{}\"", detail::xml_escape(vectors->name));
  text += ">\n";
  for (const auto& array : point_data)
    text += "        " + data.element(array) + "\n";
  text += "      </PointData>\n      <CellData>\n      </CellData>\n      <Points>\n";
  text += "        " + data.element(DataArray::vectors("Points", points)) + "\n";
  text += "      </Points>\n      <Cells>\n";
  text += "        " + data.element(DataArray::scalars<std::int32_t>("connectivity", connectivity)) + "\n";
  text += "        " + data.element(DataArray::scalars<std::int32_t>("offsets", offsets)) + "\n";
  text += "        " + data.element(DataArray::scalars<std::uint8_t>("types", types)) + "\n";
  text += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  detail::write_vtk_file(path, text, data);
}

} // namespace framesim::io
