#pragma once
/// Shared machinery of the VTK XML writers: DataArray elements in "appended raw" encoding.
///
/// Internal to io/ (used by vti_writer.cpp and vtu_writer.cpp). See docs/design/001-vtk-xml-writer.md for why
/// we write the format ourselves. Layout of the appended block: after `<AppendedData encoding="raw">` and a
/// '_' marker, each array is a UInt64 byte count followed by its bytes; an array's `offset` attribute is the
/// position of its byte count relative to the byte after '_'. Compressed (VtkCompression::ZLIB, the VTKFile's
/// compressor="vtkZLibDataCompressor"), each array is instead VTK's compression header, UInt64 [number of blocks,
/// uncompressed block size, uncompressed size of a partial last block (0: none), compressed size of each block],
/// followed by the zlib streams of its blocks.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "framesim/io/data_array.hpp"
#include "framesim/io/vtk_compression.hpp"

namespace framesim::io::detail {

/// Uncompressed bytes per zlib block of a compressed array (blocks are compressed in parallel).
inline constexpr std::size_t VTK_COMPRESSION_BLOCK = std::size_t{1} << 20;

/// `text` with &, <, >, " and ' replaced by XML entities, for attribute values.
[[nodiscard]] std::string xml_escape(std::string_view text);

/// The byte_order attribute value of this machine ("LittleEndian" or "BigEndian"); data is written natively.
[[nodiscard]] const char* vtk_byte_order();

/// Collects the arrays of one VTK XML file and writes their appended block.
class VtkAppendedData {
public:
  /// @param path  the file being written, named in warnings (e.g. about NaN values)
  explicit VtkAppendedData(std::filesystem::path path, VtkCompression compression = VtkCompression::NONE)
      : m_path(std::move(path)), m_compression(compression) {}

  /// Registers `array` (raw: its memory must live until write_block(); compressed: compressed now) and returns its
  /// `<DataArray .../>` element.
  /// Logs a warning naming the file and array if a floating-point array holds NaN or inf values.
  /// Precondition: array.components >= 1 and value_count() divisible by it.
  [[nodiscard]] std::string element(const DataArray& array);

  /// Writes the `<AppendedData>` element with every registered array, in registration order.
  void write_block(std::ostream& out) const;

  [[nodiscard]] VtkCompression compression() const { return m_compression; }

private:
  std::filesystem::path m_path;
  VtkCompression m_compression = VtkCompression::NONE;
  std::vector<std::span<const std::byte>> m_blocks; ///< raw: the arrays' bytes; compressed: entries of m_encoded
  std::vector<std::vector<std::byte>> m_encoded;    ///< compressed: header and zlib streams of each array
  std::uint64_t m_offset = 0;
};

/// `bytes` as a compressed array of the appended block (VTK's header, then the zlib stream of each block of
/// VTK_COMPRESSION_BLOCK bytes). `where` names the file and array in errors.
[[nodiscard]] std::vector<std::byte> zlib_blocks(std::span<const std::byte> bytes, const std::string& where);

/// The VTKFile header line for dataset `type` ("ImageData", "UnstructuredGrid").
[[nodiscard]] std::string vtk_file_open(std::string_view type, VtkCompression compression = VtkCompression::NONE);

/// Writes `text` then the appended block to `path`.
/// @throws InputError naming `path` when it cannot be opened or written.
void write_vtk_file(const std::filesystem::path& path, const std::string& text, const VtkAppendedData& data);

} // namespace framesim::io::detail
