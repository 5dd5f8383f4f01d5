#include "framesim/io/metaimage.hpp"
#include "framesim/io/atomic_file.hpp"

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
#include "framesim/io/metaimage_header.hpp"

namespace framesim::io {
namespace {

std::string exact(const Eigen::Vector3d& v) {
  return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z());
}

using namespace detail; // NOLINT(google-build-using-namespace): the header parser of this format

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
  // The image's byte count (at most 8 bytes a voxel) must be a number before it is compared with the data.
  if (dims[0] > std::numeric_limits<std::int64_t>::max() / 8 / dims[1] / dims[2])
    bad_value(path, dims_entry, "the image has too many voxels");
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

/// Deflate's largest ratio of output to input: a 258-byte match costs at least 2 bits.
constexpr std::size_t MAX_DEFLATE_RATIO = 1032;

std::string inflate_all(std::string_view in, std::size_t expected, const std::filesystem::path& path,
                        const std::string& where) {
  if (in.size() >= UINT_MAX || expected >= UINT_MAX - 1)
    fail(path, fmt::format("{}: compressed images over 4 GiB are not supported", where));
  // Checked before the image's memory is allocated: a short stream cannot hold a large image.
  if (expected > MAX_DEFLATE_RATIO * (in.size() + 1))
    fail(path, fmt::format("{}: compressed data is truncated: {} bytes cannot inflate to the {} bytes of the image",
                           where, in.size(), expected));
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
    AtomicFile out(file);
    if (with_header)
      out.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
    if (with_data)
      out.stream().write(reinterpret_cast<const char*>(values.data()),
                         static_cast<std::streamsize>(values.size_bytes()));
    out.commit();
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

void write_metaimage(const geometry::VoxelGrid& grid, std::span<const double> values,
                     const std::filesystem::path& path) {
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
