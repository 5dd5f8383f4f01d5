#include "framesim/io/vtk_appended_data.hpp"
#include "framesim/io/atomic_file.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <type_traits>

#include <fmt/format.h>
#include <oneapi/tbb/parallel_for.h>
#include <zlib.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim::io::detail {
namespace {

template <class T>
constexpr const char* vtk_type_name() {
  if constexpr (std::is_same_v<T, double>)
    return "Float64";
  else if constexpr (std::is_same_v<T, float>)
    return "Float32";
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return "Int32";
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return "Int64";
  else
    return "UInt8";
}

} // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

const char* vtk_byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

std::string VtkAppendedData::element(const DataArray& array) {
  FRAMESIM_CHECK(array.components >= 1, "array '{}' has {} components", array.name, array.components);
  FRAMESIM_CHECK(array.value_count() % static_cast<std::size_t>(array.components) == 0,
                 "array '{}' has {} values, not a multiple of its {} components", array.name, array.value_count(),
                 array.components);
  return std::visit(
      [&](const auto& span) {
        using T = std::remove_const_t<typename std::remove_reference_t<decltype(span)>::element_type>;
        if constexpr (std::is_floating_point_v<T>) {
          std::size_t bad = 0;
          for (const T v : span)
            bad += std::isfinite(v) ? 0 : 1;
          if (bad > 0)
            logger().warn("{}: array '{}' holds {} NaN or infinite values (of {})", m_path.string(), array.name, bad,
                          span.size());
        }
        const auto bytes = std::as_bytes(span);
        std::string text = fmt::format(R"(<DataArray type="{}" Name="{}" NumberOfComponents="{}" format="appended" )"
                                       R"(offset="{}"/>)",
                                       vtk_type_name<T>(), xml_escape(array.name), array.components, m_offset);
        if (m_compression == VtkCompression::ZLIB) {
          m_encoded.push_back(zlib_blocks(bytes, fmt::format("{}: array '{}'", m_path.string(), array.name)));
          m_blocks.emplace_back(m_encoded.back());
          m_offset += m_encoded.back().size();
        } else {
          m_blocks.push_back(bytes);
          m_offset += sizeof(std::uint64_t) + bytes.size();
        }
        return text;
      },
      array.values);
}

void VtkAppendedData::write_block(std::ostream& out) const {
  out << "  <AppendedData encoding=\"raw\">\n   _";
  for (const auto& block : m_blocks) {
    const std::uint64_t size = block.size();
    if (m_compression == VtkCompression::NONE) // a compressed array carries its sizes in its header
      out.write(reinterpret_cast<const char*>(&size), sizeof size); // NOLINT: raw bytes are the format
    if (!block.empty())
      out.write(reinterpret_cast<const char*>(block.data()), static_cast<std::streamsize>(block.size())); // NOLINT
  }
  out << "\n  </AppendedData>\n";
}

std::vector<std::byte> zlib_blocks(std::span<const std::byte> bytes, const std::string& where) {
  const std::size_t size = bytes.size();
  const std::size_t blocks = (size + VTK_COMPRESSION_BLOCK - 1) / VTK_COMPRESSION_BLOCK;
  std::vector<std::vector<std::byte>> streams(blocks);
  // Z_BEST_SPEED: the scan-sized weight volumes are smooth doubles, which level 1 already shrinks most; the higher
  // levels cost several times the time for a few percent.
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const std::size_t first = b * VTK_COMPRESSION_BLOCK;
    const std::size_t length = std::min(VTK_COMPRESSION_BLOCK, size - first);
    uLongf capacity = compressBound(static_cast<uLong>(length));
    streams[b].resize(capacity);
    const int rc = compress2(reinterpret_cast<Bytef*>(streams[b].data()), &capacity, // NOLINT: zlib's byte type
                             reinterpret_cast<const Bytef*>(bytes.data() + first),   // NOLINT
                             static_cast<uLong>(length), Z_BEST_SPEED);
    if (rc != Z_OK)
      throw InputError(fmt::format("{}: zlib compression failed (error {})", where, rc));
    streams[b].resize(capacity);
  });
  std::vector<std::uint64_t> header = {blocks, VTK_COMPRESSION_BLOCK, size % VTK_COMPRESSION_BLOCK};
  std::size_t total = 0;
  for (const auto& stream : streams) {
    header.push_back(stream.size());
    total += stream.size();
  }
  std::vector<std::byte> out(header.size() * sizeof(std::uint64_t) + total);
  std::memcpy(out.data(), header.data(), header.size() * sizeof(std::uint64_t));
  std::size_t at = header.size() * sizeof(std::uint64_t);
  for (const auto& stream : streams) {
    std::memcpy(out.data() + at, stream.data(), stream.size());
    at += stream.size();
  }
  return out;
}

std::string vtk_file_open(std::string_view type, VtkCompression compression) {
  return fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"{}\" "
                     "header_type=\"UInt64\"{}>\n",
                     type, vtk_byte_order(),
                     compression == VtkCompression::ZLIB ? " compressor=\"vtkZLibDataCompressor\"" : "");
}

void write_vtk_file(const std::filesystem::path& path, const std::string& text, const VtkAppendedData& data) {
  AtomicFile file(path);
  file.stream() << text;
  data.write_block(file.stream());
  file.stream() << "</VTKFile>\n";
  file.commit();
}

} // namespace framesim::io::detail
