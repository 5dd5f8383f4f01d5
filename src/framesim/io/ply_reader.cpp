#include "framesim/io/ply_reader.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::io {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(fmt::format("mesh file '{}': {}", path.string(), what));
}

enum class Type { INT8, UINT8, INT16, UINT16, INT32, UINT32, FLOAT32, FLOAT64 };

std::optional<Type> type_of(const std::string& name) {
  if (name == "char" || name == "int8")
    return Type::INT8;
  if (name == "uchar" || name == "uint8")
    return Type::UINT8;
  if (name == "short" || name == "int16")
    return Type::INT16;
  if (name == "ushort" || name == "uint16")
    return Type::UINT16;
  if (name == "int" || name == "int32")
    return Type::INT32;
  if (name == "uint" || name == "uint32")
    return Type::UINT32;
  if (name == "float" || name == "float32")
    return Type::FLOAT32;
  if (name == "double" || name == "float64")
    return Type::FLOAT64;
  return std::nullopt;
}

std::size_t size_of(Type t) {
  switch (t) {
  case Type::INT8:
  case Type::UINT8:
    return 1;
  case Type::INT16:
  case Type::UINT16:
    return 2;
  case Type::INT32:
  case Type::UINT32:
  case Type::FLOAT32:
    return 4;
  case Type::FLOAT64:
    return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  Type type = Type::FLOAT32;
  bool list = false;
  Type count_type = Type::UINT8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties = {};
};

enum class Format { ASCII, LITTLE, BIG };

/// Sequential reader of the data section: ASCII tokens or binary scalars.
class Data {
public:
  Data(const std::filesystem::path& path, std::string bytes, std::size_t offset, Format format)
      : m_path(path), m_bytes(std::move(bytes)), m_at(offset), m_format(format) {}

  double read(Type t, const std::string& what) {
    if (m_format == Format::ASCII)
      return read_token(what);
    const std::size_t n = size_of(t);
    if (m_bytes.size() - m_at < n)
      fail(m_path, fmt::format("data ends early (reading {})", what));
    unsigned char b[8] = {};
    std::memcpy(b, m_bytes.data() + m_at, n);
    m_at += n;
    const bool swap = (m_format == Format::BIG) != (std::endian::native == std::endian::big);
    if (swap)
      for (std::size_t i = 0; i < n / 2; ++i)
        std::swap(b[i], b[n - 1 - i]);
    switch (t) {
    case Type::INT8:
      return static_cast<double>(static_cast<std::int8_t>(b[0]));
    case Type::UINT8:
      return static_cast<double>(b[0]);
    case Type::INT16: {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Type::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Type::INT32: {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Type::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Type::FLOAT32: {
      float v;
      std::memcpy(&v, b, 4);
      return static_cast<double>(v);
    }
    case Type::FLOAT64: {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
    }
    return 0.0;
  }
  [[nodiscard]] std::size_t remaining() const { return m_bytes.size() - m_at; }

private:
  double read_token(const std::string& what) {
    while (m_at < m_bytes.size() && std::isspace(static_cast<unsigned char>(m_bytes[m_at])) != 0)
      ++m_at;
    const std::size_t start = m_at;
    while (m_at < m_bytes.size() && std::isspace(static_cast<unsigned char>(m_bytes[m_at])) == 0)
      ++m_at;
    if (start == m_at)
      fail(m_path, fmt::format("data ends early (reading {})", what));
    const std::string token = m_bytes.substr(start, m_at - start);
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size())
      fail(m_path, fmt::format("'{}' is not a number (reading {})", token.substr(0, 40), what));
    return v;
  }

  const std::filesystem::path& m_path;
  std::string m_bytes;
  std::size_t m_at;
  Format m_format;
};

} // namespace

geometry::TriangleMesh read_ply(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    fail(path, "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string bytes = ss.str();

  // Header.
  std::size_t at = 0;
  std::vector<Element> elements;
  std::optional<Format> format;
  bool ended = false;
  for (int number = 1; at < bytes.size(); ++number) {
    const std::size_t eol = bytes.find('\n', at);
    std::string line = bytes.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
    at = eol == std::string::npos ? bytes.size() : eol + 1;
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (number == 1) {
      if (key != "ply")
        fail(path, "not a PLY file: the first line is not \"ply\"");
      continue;
    }
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key.empty() || key == "comment" || key == "obj_info")
      continue;
    if (key == "format") {
      std::string name, version;
      words >> name >> version;
      if (name == "ascii")
        format = Format::ASCII;
      else if (name == "binary_little_endian")
        format = Format::LITTLE;
      else if (name == "binary_big_endian")
        format = Format::BIG;
      else
        fail(path, fmt::format("header line {}: unknown PLY format '{}'", number, name));
    } else if (key == "element") {
      Element e;
      words >> e.name;
      long double count = -1;
      if (!(words >> count) || count < 0 || count > 1e12 || count != std::floor(count))
        fail(path, fmt::format("header line {}: bad element count in '{}'", number, line));
      e.count = static_cast<std::uint64_t>(count);
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty())
        fail(path, fmt::format("header line {}: a property before any element", number));
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        const auto c = type_of(count_type), i = type_of(item_type);
        if (!c || !i || p.name.empty())
          fail(path, fmt::format("header line {}: bad list property '{}'", number, line));
        p.list = true;
        p.count_type = *c;
        p.type = *i;
      } else {
        const auto t = type_of(type);
        words >> p.name;
        if (!t || p.name.empty())
          fail(path, fmt::format("header line {}: bad property '{}'", number, line));
        p.type = *t;
      }
      elements.back().properties.push_back(p);
    } else {
      fail(path, fmt::format("header line {}: unknown keyword '{}' (is the \"end_header\" line missing?)", number,
                             key.substr(0, 40)));
    }
  }
  if (!ended)
    fail(path, "the PLY header has no \"end_header\" line");
  if (!format)
    fail(path, "the PLY header has no \"format\" line");

  Data data(path, std::move(bytes), at, *format);
  geometry::TriangleMesh mesh;
  bool have_vertices = false, have_faces = false;
  for (const Element& e : elements) {
    // Every item takes at least one byte (binary) or two (ASCII "0 "): a count beyond that is a lie.
    if (e.count > data.remaining())
      fail(path,
           fmt::format("element '{}' announces {} items but only {} bytes follow", e.name, e.count, data.remaining()));
    int xyz[3] = {-1, -1, -1};
    int indices = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (!p.list && (p.name == "x" || p.name == "y" || p.name == "z"))
        xyz[p.name[0] - 'x'] = static_cast<int>(k);
      if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        indices = static_cast<int>(k);
    }
    const bool vertex = e.name == "vertex", face = e.name == "face";
    if (vertex) {
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
        fail(path, "the vertex element has no x, y and z properties");
      have_vertices = true;
      mesh.vertices.reserve(static_cast<std::size_t>(e.count));
    }
    if (face) {
      if (indices < 0)
        fail(path, "the face element has no vertex_indices list");
      have_faces = true;
    }
    std::vector<std::int64_t> polygon;
    for (std::uint64_t item = 0; item < e.count; ++item) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        const std::string what = fmt::format("{} {} property {}", e.name, item, prop.name);
        if (!prop.list) {
          const double v = data.read(prop.type, what);
          if (vertex)
            for (int c = 0; c < 3; ++c)
              if (xyz[c] == static_cast<int>(k))
                p[c] = v;
          continue;
        }
        const double n = data.read(prop.count_type, what);
        if (!(n >= 0.0) || n != std::floor(n) || n > static_cast<double>(data.remaining()))
          fail(path, fmt::format("{}: bad list length {}", what, n));
        polygon.clear();
        for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
          const double index = data.read(prop.type, what);
          if (face && static_cast<int>(k) == indices) {
            if (!(index >= 0.0) || index != std::floor(index))
              fail(path, fmt::format("face {}: bad vertex index {}", item, index));
            // Checked here, while it is a double: beyond the int64 range the conversion would be undefined.
            if (index >= static_cast<double>(std::numeric_limits<std::int32_t>::max()))
              fail(path, fmt::format("face {}: vertex index {} is out of range", item, index));
            polygon.push_back(static_cast<std::int64_t>(index));
          }
        }
        if (face && static_cast<int>(k) == indices && polygon.size() >= 3)
          for (std::size_t i = 1; i + 1 < polygon.size(); ++i)
            mesh.triangles.push_back({static_cast<std::int32_t>(polygon[0]), static_cast<std::int32_t>(polygon[i]),
                                      static_cast<std::int32_t>(polygon[i + 1])});
      }
      if (vertex) {
        if (!p.allFinite())
          fail(path, fmt::format("vertex {} has a non-finite coordinate", item));
        mesh.vertices.push_back(p);
      }
    }
  }
  if (!have_vertices)
    fail(path, "no vertex element");
  if (!have_faces || mesh.triangles.empty())
    fail(path, "no triangles (the file has no faces of three or more vertices)");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const std::int32_t v : mesh.triangles[t])
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.vertices.size())
        fail(path, fmt::format("triangle {} refers to vertex {} of {}", t, v, mesh.vertices.size()));
  return mesh;
}

} // namespace framesim::io
