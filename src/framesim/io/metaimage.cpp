#include "framesim/io/metaimage.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <zlib.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim::io {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(fmt::format("MetaImage file '{}': {}", path.string(), what));
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  };
  while (!s.empty() && is_space(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_space(s.back()))
    s.remove_suffix(1);
  return s;
}

/// A header line shown in a message: at most 60 characters, non-printable bytes replaced by '?'.
std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 60))
    out.push_back(std::isprint(static_cast<unsigned char>(c)) != 0 ? c : '?');
  if (s.size() > 60)
    out += "...";
  return out;
}

std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t'))
      ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t')
      ++j;
    if (j > i)
      out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string exact(const Eigen::Vector3d& v) {
  return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z());
}

// ---------------------------------------------------------------------------------------------- header

/// What a header key means; synonyms (Offset, Position, Origin) share one.
enum class Role {
  OBJECT_TYPE,
  NDIMS,
  DIM_SIZE,
  ELEMENT_SPACING,
  ELEMENT_SIZE,
  OFFSET,
  TRANSFORM,
  ELEMENT_TYPE,
  BYTE_ORDER_MSB,
  CHANNELS,
  BINARY_DATA,
  COMPRESSED,
  COMPRESSED_SIZE,
  HEADER_SIZE,
  EXACT_ORIGIN,
  EXACT_SPACING,
  DATA_FILE,
  IGNORED,
};

std::optional<Role> role_of(const std::string& lower_key) {
  static const std::map<std::string, Role> roles = {
      {"objecttype", Role::OBJECT_TYPE},
      {"ndims", Role::NDIMS},
      {"dimsize", Role::DIM_SIZE},
      {"elementspacing", Role::ELEMENT_SPACING},
      {"elementsize", Role::ELEMENT_SIZE},
      {"offset", Role::OFFSET},
      {"position", Role::OFFSET},
      {"origin", Role::OFFSET},
      {"transformmatrix", Role::TRANSFORM},
      {"orientation", Role::TRANSFORM},
      {"rotation", Role::TRANSFORM},
      {"elementtype", Role::ELEMENT_TYPE},
      {"elementbyteordermsb", Role::BYTE_ORDER_MSB},
      {"binarydatabyteordermsb", Role::BYTE_ORDER_MSB},
      {"elementnumberofchannels", Role::CHANNELS},
      {"binarydata", Role::BINARY_DATA},
      {"compresseddata", Role::COMPRESSED},
      {"compresseddatasize", Role::COMPRESSED_SIZE},
      {"headersize", Role::HEADER_SIZE},
      {"framesimorigin", Role::EXACT_ORIGIN},
      {"framesimspacing", Role::EXACT_SPACING},
      {"elementdatafile", Role::DATA_FILE},
      // Known keys that do not change the voxels or the grid.
      {"anatomicalorientation", Role::IGNORED},
      {"centerofrotation", Role::IGNORED},
      {"comment", Role::IGNORED},
      {"objectsubtype", Role::IGNORED},
      {"name", Role::IGNORED},
      {"id", Role::IGNORED},
      {"parentid", Role::IGNORED},
      {"modality", Role::IGNORED},
      {"elementmin", Role::IGNORED},
      {"elementmax", Role::IGNORED},
      {"color", Role::IGNORED},
      {"acquisitiondate", Role::IGNORED},
  };
  const auto it = roles.find(lower_key);
  return it != roles.end() ? std::optional<Role>(it->second) : std::nullopt;
}

struct Entry {
  std::string key; ///< as spelled in the file
  std::string value;
  int line = 0;
};

struct Header {
  std::map<Role, Entry> entries;
  std::string bytes;          ///< the whole header file (for LOCAL data, the data too)
  std::size_t data_start = 0; ///< offset in `bytes` just after the ElementDataFile line
};

std::string read_whole_file(const std::filesystem::path& file, const std::filesystem::path& header, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    fail(header, fmt::format("{} '{}' does not exist", what, file.string()));
  if (!std::filesystem::is_regular_file(file, ec))
    fail(header, fmt::format("{} '{}' is not a regular file", what, file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in)
    fail(header, fmt::format("cannot open {} '{}'", what, file.string()));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    fail(header, fmt::format("cannot read {} '{}'", what, file.string()));
  return bytes;
}

Header parse_header(const std::filesystem::path& path) {
  Header h;
  h.bytes = read_whole_file(path, path, "header");
  std::size_t pos = 0;
  int line_number = 0;
  while (pos < h.bytes.size()) {
    const std::size_t newline = h.bytes.find('\n', pos);
    const std::size_t end = newline == std::string::npos ? h.bytes.size() : newline;
    const std::string_view line = trim(std::string_view(h.bytes).substr(pos, end - pos));
    pos = newline == std::string::npos ? h.bytes.size() : newline + 1;
    ++line_number;
    if (line.empty())
      continue;
    const std::size_t eq = line.find('=');
    const std::string_view key = eq == std::string_view::npos ? line : trim(line.substr(0, eq));
    const bool key_ok = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
    });
    if (eq == std::string_view::npos || !key_ok)
      fail(path, fmt::format("line {} is not a 'Key = Value' header line: \"{}\"", line_number, printable(line)));
    Entry entry{std::string(key), std::string(trim(line.substr(eq + 1))), line_number};
    const auto role = role_of(lower(entry.key));
    if (!role) {
      logger().debug("MetaImage file '{}': line {}: ignoring unknown key {}", path.string(), line_number, entry.key);
      continue;
    }
    if (*role == Role::IGNORED)
      continue;
    if (const auto it = h.entries.find(*role); it != h.entries.end())
      fail(path,
           fmt::format("line {}: {} repeats {} of line {}", line_number, entry.key, it->second.key, it->second.line));
    h.entries.emplace(*role, entry);
    if (*role == Role::DATA_FILE) {
      h.data_start = pos;
      return h; // MetaIO: ElementDataFile is the last key; what follows is data (LOCAL) or ignored
    }
  }
  fail(path, "missing required key ElementDataFile (it must be the last header key)");
}

const Entry& required(const Header& h, Role role, const char* key, const std::filesystem::path& path) {
  const auto it = h.entries.find(role);
  if (it == h.entries.end())
    fail(path, fmt::format("missing required key {}", key));
  return it->second;
}

const Entry* find_entry(const Header& h, Role role) {
  const auto it = h.entries.find(role);
  return it != h.entries.end() ? &it->second : nullptr;
}

[[noreturn]] void bad_value(const std::filesystem::path& path, const Entry& e, const std::string& allowed) {
  fail(path, fmt::format("line {}: {} = \"{}\": {}", e.line, e.key, printable(e.value), allowed));
}

std::vector<double> numbers(const Entry& e, std::size_t count, const std::filesystem::path& path) {
  const auto words = tokens(e.value);
  if (words.size() != count)
    bad_value(path, e, fmt::format("expected {} numbers, got {}", count, words.size()));
  std::vector<double> out;
  for (std::string_view w : words) {
    if (w.size() > 1 && w.front() == '+')
      w.remove_prefix(1);
    double x = 0.0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(x))
      bad_value(path, e, fmt::format("\"{}\" is not a finite number", printable(w)));
    out.push_back(x);
  }
  return out;
}

std::vector<std::int64_t> integers(const Entry& e, std::size_t count, const std::filesystem::path& path) {
  const auto words = tokens(e.value);
  if (words.size() != count)
    bad_value(path, e, fmt::format("expected {} integers, got {}", count, words.size()));
  std::vector<std::int64_t> out;
  for (std::string_view w : words) {
    if (w.size() > 1 && w.front() == '+')
      w.remove_prefix(1);
    std::int64_t x = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || end != w.data() + w.size())
      bad_value(path, e, fmt::format("\"{}\" is not an integer", printable(w)));
    out.push_back(x);
  }
  return out;
}

bool boolean(const Entry& e, const std::filesystem::path& path) {
  const std::string v = lower(e.value);
  if (v == "true" || v == "1")
    return true;
  if (v == "false" || v == "0")
    return false;
  bad_value(path, e, "expected True or False");
}

// ---------------------------------------------------------------------------------------------- element types

template <class T>
double load_value(const unsigned char* p, bool swap) {
  std::array<unsigned char, sizeof(T)> b{};
  std::memcpy(b.data(), p, sizeof(T));
  if (swap)
    std::reverse(b.begin(), b.end());
  T v{};
  std::memcpy(&v, b.data(), sizeof(T));
  return static_cast<double>(v);
}

struct ElementType {
  const char* name;
  std::size_t size;
  double (*load)(const unsigned char*, bool);
};

// MetaIO's MET_LONG and MET_ULONG are 4 bytes on every platform (metaTypes.h).
constexpr std::array<ElementType, 12> ELEMENT_TYPES = {{
    {"MET_CHAR", 1, &load_value<std::int8_t>},
    {"MET_UCHAR", 1, &load_value<std::uint8_t>},
    {"MET_SHORT", 2, &load_value<std::int16_t>},
    {"MET_USHORT", 2, &load_value<std::uint16_t>},
    {"MET_INT", 4, &load_value<std::int32_t>},
    {"MET_UINT", 4, &load_value<std::uint32_t>},
    {"MET_LONG", 4, &load_value<std::int32_t>},
    {"MET_ULONG", 4, &load_value<std::uint32_t>},
    {"MET_LONG_LONG", 8, &load_value<std::int64_t>},
    {"MET_ULONG_LONG", 8, &load_value<std::uint64_t>},
    {"MET_FLOAT", 4, &load_value<float>},
    {"MET_DOUBLE", 8, &load_value<double>},
}};

const ElementType& element_type(const Entry& e, const std::filesystem::path& path) {
  for (const auto& t : ELEMENT_TYPES)
    if (lower(e.value) == lower(t.name))
      return t;
  std::string allowed;
  for (const auto& t : ELEMENT_TYPES)
    allowed += (allowed.empty() ? "" : ", ") + std::string(t.name);
  bad_value(path, e, "unknown element type (supported: " + allowed + ")");
}

// ---------------------------------------------------------------------------------------------- geometry

/// The grid and how file axis a maps onto it: grid axis `axis[a]`, reversed when `flipped[a]`.
struct Geometry {
  geometry::VoxelGrid grid;
  std::array<int, 3> axis = {0, 1, 2};
  std::array<bool, 3> flipped = {false, false, false};
  std::array<std::int64_t, 3> file_dims = {0, 0, 0};
};

/// Reads the axis-aligned TransformMatrix: row a is the direction of file axis a.
void axes_from_transform(const Entry& e, Geometry& g, const std::filesystem::path& path) {
  const auto m = numbers(e, 9, path);
  // Tolerance for matrices written in single precision by scanners; anything larger is a real rotation.
  constexpr double TOLERANCE = 1e-6;
  std::array<bool, 3> used = {false, false, false};
  for (int a = 0; a < 3; ++a) {
    int nonzero = -1;
    for (int s = 0; s < 3; ++s) {
      const double x = m[static_cast<std::size_t>(3 * a + s)];
      if (std::abs(x) <= TOLERANCE)
        continue;
      if (nonzero >= 0 || std::abs(std::abs(x) - 1.0) > TOLERANCE)
        bad_value(path, e,
                  "only axis-aligned transforms (permutations of the axes, with optional flips) are supported; "
                  "rotated or sheared images must be resampled first");
      nonzero = s;
    }
    if (nonzero < 0 || used[static_cast<std::size_t>(nonzero)])
      bad_value(path, e, "the matrix is singular (each row must be a different ±unit axis)");
    used[static_cast<std::size_t>(nonzero)] = true;
    g.axis[static_cast<std::size_t>(a)] = nonzero;
    g.flipped[static_cast<std::size_t>(a)] = m[static_cast<std::size_t>(3 * a + nonzero)] < 0.0;
  }
}

Geometry geometry_from(const Header& h, double unit, const std::filesystem::path& path) {
  Geometry g;
  const Entry& dims_entry = required(h, Role::DIM_SIZE, "DimSize", path);
  const auto dims = integers(dims_entry, 3, path);
  for (std::size_t a = 0; a < 3; ++a)
    if (dims[a] <= 0 || dims[a] > std::numeric_limits<int>::max())
      bad_value(path, dims_entry, "sizes must be positive integers");
  const Entry* spacing_entry = find_entry(h, Role::ELEMENT_SPACING);
  if (spacing_entry == nullptr)
    spacing_entry = find_entry(h, Role::ELEMENT_SIZE);
  std::vector<double> spacing = {1.0, 1.0, 1.0};
  if (spacing_entry != nullptr) {
    spacing = numbers(*spacing_entry, 3, path);
    for (double s : spacing)
      if (!(s > 0.0))
        bad_value(path, *spacing_entry, "spacings must be positive");
  } else {
    logger().warn("MetaImage file '{}': no ElementSpacing, using voxels of {} m", path.string(), unit);
  }
  std::vector<double> offset = {0.0, 0.0, 0.0};
  if (const Entry* e = find_entry(h, Role::OFFSET))
    offset = numbers(*e, 3, path);
  if (const Entry* e = find_entry(h, Role::TRANSFORM))
    axes_from_transform(*e, g, path);

  Eigen::Vector3d lowest_centre;
  for (std::size_t a = 0; a < 3; ++a) {
    const auto s = static_cast<std::size_t>(g.axis[a]);
    g.file_dims[a] = dims[a];
    g.grid.dims[static_cast<Eigen::Index>(s)] = static_cast<int>(dims[a]);
    g.grid.spacing[static_cast<Eigen::Index>(s)] = spacing[a] * unit;
  }
  for (std::size_t a = 0; a < 3; ++a) {
    const auto s = static_cast<Eigen::Index>(g.axis[a]);
    lowest_centre[s] = offset[static_cast<std::size_t>(s)] * unit;
    if (g.flipped[a])
      lowest_centre[s] -= static_cast<double>(dims[a] - 1) * g.grid.spacing[s];
  }
  g.grid.origin = lowest_centre - 0.5 * g.grid.spacing;
  if (!g.grid.spacing.allFinite() || (g.grid.spacing.array() <= 0.0).any() || !g.grid.origin.allFinite())
    fail(path, "non-finite or non-positive spacing or origin after scaling by the unit");

  // framesim's exact copies win when they describe the same grid (see nrrd.hpp for why).
  const Entry* exact_origin = find_entry(h, Role::EXACT_ORIGIN);
  const Entry* exact_spacing = find_entry(h, Role::EXACT_SPACING);
  if (exact_origin != nullptr && exact_spacing != nullptr) {
    const auto o = numbers(*exact_origin, 3, path);
    const auto sp = numbers(*exact_spacing, 3, path);
    const Eigen::Vector3d origin = Eigen::Vector3d(o[0], o[1], o[2]) * unit;
    const Eigen::Vector3d spacing_exact = Eigen::Vector3d(sp[0], sp[1], sp[2]) * unit;
    const double tolerance = 1e-9 * (g.grid.origin.cwiseAbs().maxCoeff() + g.grid.spacing.maxCoeff());
    if ((origin - g.grid.origin).cwiseAbs().maxCoeff() <= tolerance &&
        (spacing_exact - g.grid.spacing).cwiseAbs().maxCoeff() <= tolerance) {
      g.grid.origin = origin;
      g.grid.spacing = spacing_exact;
    }
  }
  return g;
}

// ---------------------------------------------------------------------------------------------- data

std::string inflate_all(std::string_view in, std::size_t expected, const std::filesystem::path& path,
                        const std::string& where) {
  if (in.size() >= UINT_MAX || expected >= UINT_MAX - 1)
    fail(path, fmt::format("{}: compressed images over 4 GiB are not supported", where));
  std::string out(expected + 1, '\0'); // one spare byte detects a stream longer than the image
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK)
    fail(path, "cannot initialise zlib");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  zs.avail_in = static_cast<uInt>(in.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&zs, Z_FINISH);
  const std::size_t produced = zs.total_out;
  inflateEnd(&zs);
  if (produced > expected)
    fail(path,
         fmt::format("{}: compressed data is too long: it holds more than the {} bytes of the image", where, expected));
  if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR)
    fail(path, fmt::format("{}: compressed data is corrupt (zlib error {})", where, rc));
  if (produced < expected)
    fail(path, fmt::format("{}: compressed data is truncated: it holds {} bytes, the image needs {}", where, produced,
                           expected));
  out.resize(expected);
  return out;
}

/// The image's bytes, in file order, uncompressed.
std::string image_bytes(const Header& h, std::size_t expected, const std::filesystem::path& path) {
  const Entry& data_entry = required(h, Role::DATA_FILE, "ElementDataFile", path);
  const std::string name = data_entry.value;
  if (name.empty())
    bad_value(path, data_entry, "expected LOCAL or a file name");
  const std::string lname = lower(name);
  if (lname == "list" || lname.starts_with("list ") || name.find('%') != std::string::npos)
    bad_value(path, data_entry, "image data split over several files (LIST or a file pattern) is not supported");

  std::string all;
  std::string_view data;
  std::string where;
  if (lname == "local") {
    data = std::string_view(h.bytes).substr(h.data_start);
    where = "data after the header";
  } else {
    std::filesystem::path file(name);
    if (file.is_relative())
      file = path.parent_path() / file;
    all = read_whole_file(file, path, "data file");
    data = all;
    where = fmt::format("data file '{}'", file.string());
  }

  std::int64_t header_size = 0;
  if (const Entry* e = find_entry(h, Role::HEADER_SIZE)) {
    header_size = integers(*e, 1, path)[0];
    if (header_size < -1)
      bad_value(path, *e, "expected -1 (data at the end of the file) or a number of bytes >= 0");
  }
  const bool compressed = find_entry(h, Role::COMPRESSED) != nullptr && boolean(*find_entry(h, Role::COMPRESSED), path);
  if (header_size == -1) {
    if (compressed)
      fail(path, "HeaderSize = -1 cannot be used with CompressedData = True");
    if (data.size() < expected)
      fail(path, fmt::format("{} is truncated: it holds {} bytes, the image needs {}", where, data.size(), expected));
    data.remove_prefix(data.size() - expected);
  } else {
    if (static_cast<std::uint64_t>(header_size) > data.size())
      fail(path, fmt::format("{} is truncated: it holds {} bytes, fewer than HeaderSize = {}", where, data.size(),
                             header_size));
    data.remove_prefix(static_cast<std::size_t>(header_size));
  }

  if (compressed) {
    if (const Entry* e = find_entry(h, Role::COMPRESSED_SIZE)) {
      const std::int64_t size = integers(*e, 1, path)[0];
      if (size < 0)
        bad_value(path, *e, "expected a number of bytes >= 0");
      if (static_cast<std::uint64_t>(size) > data.size())
        fail(path,
             fmt::format("{} is truncated: it holds {} bytes, CompressedDataSize is {}", where, data.size(), size));
      if (static_cast<std::uint64_t>(size) < data.size())
        fail(path,
             fmt::format("{} is too long: it holds {} bytes, CompressedDataSize is {}", where, data.size(), size));
    }
    return inflate_all(data, expected, path, where);
  }
  if (data.size() < expected)
    fail(path, fmt::format("{} is truncated: it holds {} bytes, the image needs {}", where, data.size(), expected));
  if (data.size() > expected)
    fail(path, fmt::format("{} is too long: it holds {} bytes, the image needs {}", where, data.size(), expected));
  return std::string(data);
}

// ---------------------------------------------------------------------------------------------- writing

template <class T>
void write_image(const geometry::VoxelGrid& grid, std::span<const T> values, const char* type,
                 const std::filesystem::path& path) {
  FRAMESIM_CHECK((grid.dims.array() > 0).all(), "grid dims must be positive, got {} {} {}", grid.dims.x(),
                 grid.dims.y(), grid.dims.z());
  FRAMESIM_CHECK(static_cast<std::int64_t>(values.size()) == grid.voxel_count(), "{} values for a grid of {} voxels",
                 values.size(), grid.voxel_count());
  const bool local = lower(path.extension().string()) == ".mha";
  std::filesystem::path raw = path;
  raw.replace_extension(".raw");
  const Eigen::Vector3d first_centre = grid.origin + 0.5 * grid.spacing;
  std::string header;
  header += "ObjectType = Image\n";
  header += "NDims = 3\n";
  header += "BinaryData = True\n";
  header += fmt::format("BinaryDataByteOrderMSB = {}\n", std::endian::native == std::endian::big ? "True" : "False");
  header += "CompressedData = False\n";
  header += "TransformMatrix = 1 0 0 0 1 0 0 0 1\n";
  header += fmt::format("Offset = {}\n", exact(first_centre));
  header += "CenterOfRotation = 0 0 0\n";
  header += "AnatomicalOrientation = RAI\n";
  header += fmt::format("ElementSpacing = {}\n", exact(grid.spacing));
  header += fmt::format("DimSize = {} {} {}\n", grid.dims.x(), grid.dims.y(), grid.dims.z());
  header += fmt::format("FramesimOrigin = {}\n", exact(grid.origin));
  header += fmt::format("FramesimSpacing = {}\n", exact(grid.spacing));
  header += fmt::format("ElementType = {}\n", type);
  header += fmt::format("ElementDataFile = {}\n", local ? std::string("LOCAL") : raw.filename().string());

  const auto write = [&](const std::filesystem::path& file, bool with_header, bool with_data) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out)
      fail(file, "cannot open for writing");
    if (with_header)
      out.write(header.data(), static_cast<std::streamsize>(header.size()));
    if (with_data)
      out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size_bytes()));
    out.close();
    if (!out)
      fail(file, "cannot write");
  };
  if (local) {
    write(path, true, true);
  } else {
    write(path, true, false);
    write(raw, false, true);
  }
}

} // namespace

ScalarImage read_metaimage(const std::filesystem::path& path, double unit) {
  if (!(std::isfinite(unit) && unit > 0.0))
    fail(path, fmt::format("the length unit must be finite and > 0 metres, got {}", unit));
  const Header h = parse_header(path);
  if (const Entry* e = find_entry(h, Role::OBJECT_TYPE); e != nullptr && lower(e->value) != "image")
    bad_value(path, *e, "only ObjectType = Image is supported");
  const Entry& ndims = required(h, Role::NDIMS, "NDims", path);
  if (integers(ndims, 1, path)[0] != 3)
    bad_value(path, ndims, "only 3D images (NDims = 3) are supported");
  if (const Entry* e = find_entry(h, Role::CHANNELS); e != nullptr && integers(*e, 1, path)[0] != 1)
    bad_value(path, *e, "only scalar images (ElementNumberOfChannels = 1) are supported");
  if (const Entry* e = find_entry(h, Role::BINARY_DATA); e != nullptr && !boolean(*e, path))
    bad_value(path, *e, "ASCII image data is not supported");
  const ElementType& type = element_type(required(h, Role::ELEMENT_TYPE, "ElementType", path), path);
  bool msb = false;
  if (const Entry* e = find_entry(h, Role::BYTE_ORDER_MSB))
    msb = boolean(*e, path);
  const bool swap = type.size > 1 && msb != (std::endian::native == std::endian::big);

  const Geometry g = geometry_from(h, unit, path);
  const auto count = static_cast<std::size_t>(g.grid.voxel_count());
  if (count > std::numeric_limits<std::size_t>::max() / type.size)
    fail(path, "the image is too large");
  const std::string bytes = image_bytes(h, count * type.size, path);

  ScalarImage out;
  out.grid = g.grid;
  out.values.assign(count, 0.0);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  std::size_t f = 0;
  std::array<std::int64_t, 3> fi{};
  for (fi[2] = 0; fi[2] < g.file_dims[2]; ++fi[2])
    for (fi[1] = 0; fi[1] < g.file_dims[1]; ++fi[1])
      for (fi[0] = 0; fi[0] < g.file_dims[0]; ++fi[0], ++f) {
        Eigen::Vector3i ijk;
        for (std::size_t a = 0; a < 3; ++a)
          ijk[g.axis[a]] = static_cast<int>(g.flipped[a] ? g.file_dims[a] - 1 - fi[a] : fi[a]);
        out.values[static_cast<std::size_t>(g.grid.index(ijk))] = type.load(data + f * type.size, swap);
      }
  return out;
}

void write_metaimage(const geometry::VoxelGrid& grid, std::span<const double> values, const std::filesystem::path& path) {
  write_image(grid, values, "MET_DOUBLE", path);
}

void write_metaimage(const geometry::VoxelGrid& grid, std::span<const std::int32_t> values,
                     const std::filesystem::path& path) {
  write_image(grid, values, "MET_INT", path);
}

void write_metaimage(const geometry::VoxelGrid& grid, std::span<const std::uint8_t> values,
                     const std::filesystem::path& path) {
  write_image(grid, values, "MET_UCHAR", path);
}

} // namespace framesim::io
