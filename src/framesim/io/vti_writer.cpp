#include "framesim/io/vti_writer.hpp"

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/vtk_appended_data.hpp"

namespace framesim::io {

void write_vti(const geometry::VoxelGrid& grid, std::span<const DataArray> cell_data, const std::filesystem::path& path,
               VtkCompression compression) {
  FRAMESIM_CHECK((grid.dims.array() > 0).all(), "grid dims must be positive, got {} {} {}", grid.dims.x(),
                 grid.dims.y(), grid.dims.z());
  const auto voxels = static_cast<std::size_t>(grid.voxel_count());
  const DataArray* active = nullptr;
  for (const auto& array : cell_data) {
    FRAMESIM_CHECK(array.tuple_count() == voxels &&
                       array.value_count() == voxels * static_cast<std::size_t>(array.components),
                   "cell array '{}' has {} values ({} components) for {} voxels", array.name, array.value_count(),
                   array.components, voxels);
    if (active == nullptr && array.components == 1)
      active = &array;
  }
  const std::string extent = fmt::format("0 {} 0 {} 0 {}", grid.dims.x(), grid.dims.y(), grid.dims.z());
  detail::VtkAppendedData data(path, compression);
  std::string text = detail::vtk_file_open("ImageData", compression);
  text += fmt::format("  <ImageData WholeExtent=\"{}\" Origin=\"{} {} {}\" Spacing=\"{} {} {}\" "
                      "Direction=\"1 0 0 0 1 0 0 0 1\">\n",
                      extent, grid.origin.x(), grid.origin.y(), grid.origin.z(), grid.spacing.x(), grid.spacing.y(),
                      grid.spacing.z());
  text += fmt::format("    <Piece Extent=\"{}\">\n      <PointData>\n      </PointData>\n", extent);
  text += active != nullptr ? fmt::format("      <CellData Scalars=\"{}\">\n", detail::xml_escape(active->name))
                            : std::string("      <CellData>\n");
  for (const auto& array : cell_data)
    text += "        " + data.element(array) + "\n";
  text += "      </CellData>\n    </Piece>\n  </ImageData>\n";
  detail::write_vtk_file(path, text, data);
}

} // namespace framesim::io
