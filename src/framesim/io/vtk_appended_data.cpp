#include "framesim/io/vtk_appended_data.hpp"

#include <bit>
#include <cmath>
#include <fstream>
#include <type_traits>

#include <fmt/format.h>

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
        m_blocks.push_back(bytes);
        m_offset += sizeof(std::uint64_t) + bytes.size();
        return text;
      },
      array.values);
}

void VtkAppendedData::write_block(std::ostream& out) const {
  out << "  <AppendedData encoding=\"raw\">\n   _";
  for (const auto& block : m_blocks) {
    const std::uint64_t size = block.size();
    out.write(reinterpret_cast<const char*>(&size), sizeof size); // NOLINT: raw bytes are the format
    if (!block.empty())
      out.write(reinterpret_cast<const char*>(block.data()), static_cast<std::streamsize>(block.size())); // NOLINT
  }
  out << "\n  </AppendedData>\n";
}

std::string vtk_file_open(std::string_view type) {
  return fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"{}\" "
                     "header_type=\"UInt64\">\n",
                     type, vtk_byte_order());
}

void write_vtk_file(const std::filesystem::path& path, const std::string& text, const VtkAppendedData& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw InputError(fmt::format("cannot open '{}' for writing", path.string()));
  out << text;
  data.write_block(out);
  out << "</VTKFile>\n";
  out.flush();
  if (!out)
    throw InputError(fmt::format("error while writing '{}' (disk full?)", path.string()));
}

} // namespace framesim::io::detail
