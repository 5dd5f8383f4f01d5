#pragma once
/// Shared machinery of the VTK XML writers: DataArray elements in "appended raw" encoding.
///
/// Internal to io/ (used by vti_writer.cpp and vtu_writer.cpp). See docs/design/001-vtk-xml-writer.md for why
/// we write the format ourselves. Layout of the appended block: after `<AppendedData encoding="raw">` and a
/// '_' marker, each array is a UInt64 byte count followed by its bytes; an array's `offset` attribute is the
/// position of its byte count relative to the byte after '_'.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "framesim/io/data_array.hpp"

namespace framesim::io::detail {

/// `text` with &, <, >, " and ' replaced by XML entities, for attribute values.
[[nodiscard]] std::string xml_escape(std::string_view text);

/// The byte_order attribute value of this machine ("LittleEndian" or "BigEndian"); data is written natively.
[[nodiscard]] const char* vtk_byte_order();

/// Collects the arrays of one VTK XML file and writes their appended block.
class VtkAppendedData {
public:
  /// @param path  the file being written, named in warnings (e.g. about NaN values)
  explicit VtkAppendedData(std::filesystem::path path) : m_path(std::move(path)) {}

  /// Registers `array` (its memory must live until write_block()) and returns its `<DataArray .../>` element.
  /// Logs a warning naming the file and array if a floating-point array holds NaN or inf values.
  /// Precondition: array.components >= 1 and value_count() divisible by it.
  [[nodiscard]] std::string element(const DataArray& array);

  /// Writes the `<AppendedData>` element with every registered array, in registration order.
  void write_block(std::ostream& out) const;

private:
  std::filesystem::path m_path;
  std::vector<std::span<const std::byte>> m_blocks;
  std::uint64_t m_offset = 0;
};

/// The VTKFile header line for dataset `type` ("ImageData", "UnstructuredGrid").
[[nodiscard]] std::string vtk_file_open(std::string_view type);

/// Writes `text` then the appended block to `path`.
/// @throws InputError naming `path` when it cannot be opened or written.
void write_vtk_file(const std::filesystem::path& path, const std::string& text, const VtkAppendedData& data);

} // namespace framesim::io::detail
