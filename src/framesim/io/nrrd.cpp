#include "framesim/io/nrrd.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <teem/air.h>
#include <teem/biff.h>
#include <teem/nrrd.h>

#include "framesim/core/error.hpp"
#include "framesim/io/atomic_file.hpp"

namespace framesim::io {
namespace {

constexpr const char* KEY_ORIGIN = "framesim_origin";
constexpr const char* KEY_SPACING = "framesim_spacing";

/// Owns a Nrrd whose data teem allocated (nrrdNuke frees both).
struct NrrdNuke {
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};
/// Owns a Nrrd wrapped around our own data (nrrdNix leaves the data alone).
struct NrrdNix {
  void operator()(Nrrd* n) const { nrrdNix(n); }
};
struct IoStateNix {
  void operator()(NrrdIoState* n) const { nrrdIoStateNix(n); }
};

/// teem keeps its error messages (biff) in one global state and is not reentrant: every use of teem (from the
/// first call to the last Nrrd freed) holds this lock, so that several threads may read and write NRRD files at
/// once (tests/tsan/thread_safety_tsan_test.cpp; without it, concurrent failing reads crash inside biffGetDone).
std::mutex& teem_mutex() {
  static std::mutex mutex;
  return mutex;
}

/// teem's accumulated error message for the nrrd library (and clears it), without trailing newlines.
std::string biff_message() {
  char* raw = biffGetDone(NRRD);
  std::string message = raw != nullptr ? raw : "";
  std::free(raw); // NOLINT(cppcoreguidelines-no-malloc): biff allocates with malloc
  while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
    message.pop_back();
  return message.empty() ? "(no message from teem)" : message;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(fmt::format("NRRD file '{}': {}", path.string(), what));
}

std::string exact(const Eigen::Vector3d& v) {
  return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z());
}

std::optional<Eigen::Vector3d> parse_vector3(const std::string& text) {
  Eigen::Vector3d v;
  const char* p = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    v[i] = std::strtod(p, &end);
    if (end == p)
      return std::nullopt;
    p = end;
  }
  while (*p == ' ')
    ++p;
  if (*p != '\0' || !v.allFinite())
    return std::nullopt;
  return v;
}

/// Value of key/value pair `key`, read from the Nrrd's own array (no ownership games with nrrdKeyValueGet).
std::optional<std::string> key_value(const Nrrd& nrrd, const std::string& key) {
  if (nrrd.kvpArr == nullptr)
    return std::nullopt;
  for (unsigned i = 0; i < nrrd.kvpArr->len; ++i)
    if (nrrd.kvp[2 * i] != nullptr && key == nrrd.kvp[2 * i])
      return std::string(nrrd.kvp[2 * i + 1] != nullptr ? nrrd.kvp[2 * i + 1] : "");
  return std::nullopt;
}

void add_key(Nrrd& nrrd, const std::filesystem::path& path, const char* key, const std::string& value) {
  if (nrrdKeyValueAdd(&nrrd, key, value.c_str()) != 0)
    fail(path, "cannot store key " + std::string(key) + ": " + biff_message());
}

// ---------------------------------------------------------------------------------------------- writing

/// Wraps `data` (axis sizes `sizes`, fastest first; the last three are x, y, z) and sets framesim's geometry.
/// `list_axis_label`, when given, makes axis 0 a non-spatial "list" axis.
std::unique_ptr<Nrrd, NrrdNix> wrap(void* data, int type, const std::vector<std::size_t>& sizes,
                                    const geometry::VoxelGrid& grid, const char* list_axis_label,
                                    const std::filesystem::path& path) {
  std::unique_ptr<Nrrd, NrrdNix> nrrd(nrrdNew());
  FRAMESIM_CHECK(nrrd != nullptr, "nrrdNew failed");
  const auto dim = static_cast<unsigned>(sizes.size());
  if (nrrdWrap_nva(nrrd.get(), data, type, dim, sizes.data()) != 0)
    fail(path, "cannot wrap data: " + biff_message());
  if (nrrdSpaceDimensionSet(nrrd.get(), 3) != 0)
    fail(path, "cannot set the space dimension: " + biff_message());
  const unsigned first_spatial = dim - 3;
  std::array<const char*, NRRD_DIM_MAX> labels{};
  static constexpr std::array<const char*, 3> XYZ = {"x", "y", "z"};
  for (unsigned a = 0; a < dim; ++a) {
    NrrdAxisInfo& axis = nrrd->axis[a];
    if (a < first_spatial) {
      nrrdSpaceVecSetNaN(axis.spaceDirection);
      axis.kind = nrrdKindList;
      axis.center = nrrdCenterUnknown;
      labels[a] = list_axis_label;
    } else {
      const unsigned s = a - first_spatial;
      nrrdSpaceVecSetZero(axis.spaceDirection);
      axis.spaceDirection[s] = grid.spacing[s];
      axis.kind = nrrdKindSpace;
      axis.center = nrrdCenterCell;
      labels[a] = XYZ[s];
    }
  }
  nrrdAxisInfoSet_nva(nrrd.get(), nrrdAxisInfoLabel, labels.data());
  const Eigen::Vector3d first_centre = grid.origin + 0.5 * grid.spacing;
  if (nrrdSpaceOriginSet(nrrd.get(), first_centre.data()) != 0)
    fail(path, "cannot set the space origin: " + biff_message());
  for (unsigned s = 0; s < 3; ++s)
    nrrd->spaceUnits[s] = airStrdup("m");
  add_key(*nrrd, path, KEY_ORIGIN, exact(grid.origin));
  add_key(*nrrd, path, KEY_SPACING, exact(grid.spacing));
  return nrrd;
}

void save(const Nrrd& nrrd, const std::filesystem::path& path) {
  std::unique_ptr<NrrdIoState, IoStateNix> nio(nrrdIoStateNew());
  FRAMESIM_CHECK(nio != nullptr, "nrrdIoStateNew failed");
  nrrdIoStateEncodingSet(nio.get(), nrrdEncodingRaw);
  // Under a temporary name, renamed into place (AtomicFile's protocol): a killed run never leaves half a volume,
  // and a link at the final name is replaced, not written through.
  const std::filesystem::path temporary = AtomicFile::temporary_path(path);
  std::error_code ec;
  std::filesystem::remove(temporary, ec);
  if (nrrdSave(temporary.c_str(), &nrrd, nio.get()) != 0) {
    std::filesystem::remove(temporary, ec);
    fail(path, "cannot write: " + biff_message());
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    fail(path, "cannot write: " + ec.message());
  }
}

void check_grid(const geometry::VoxelGrid& grid, std::size_t count) {
  FRAMESIM_CHECK((grid.dims.array() > 0).all(), "grid dims must be positive, got {} {} {}", grid.dims.x(),
                 grid.dims.y(), grid.dims.z());
  FRAMESIM_CHECK(static_cast<std::int64_t>(count) == grid.voxel_count(), "{} values for a grid of {} voxels", count,
                 grid.voxel_count());
}

template <class T>
void write_scalar(const geometry::VoxelGrid& grid, std::span<const T> values, int type,
                  const std::filesystem::path& path) {
  check_grid(grid, values.size());
  std::vector<T> copy(values.begin(), values.end()); // teem wants a mutable pointer
  const std::lock_guard teem(teem_mutex());
  const std::vector<std::size_t> sizes = {static_cast<std::size_t>(grid.dims.x()),
                                          static_cast<std::size_t>(grid.dims.y()),
                                          static_cast<std::size_t>(grid.dims.z())};
  auto nrrd = wrap(copy.data(), type, sizes, grid, nullptr, path);
  save(*nrrd, path);
}

// ---------------------------------------------------------------------------------------------- reading

/// Largest ratio of data bytes to stored bytes accepted for a compressed encoding: deflate (gzip) cannot exceed
/// 1032:1; bzip2 and teem's zero run-length encoding can, so they get a generous bound of their own.
constexpr std::uint64_t MAX_GZIP_RATIO = 1032;
constexpr std::uint64_t MAX_OTHER_COMPRESSION_RATIO = 100000;

/// Reads only the header of `path` (teem's skipData) and checks that the data it announces can be stored in the
/// bytes there are, before teem allocates memory for it: teem allocates the whole array first, so a short file
/// announcing huge sizes would otherwise exhaust memory (or overflow the byte count) before teem finds it short.
void check_announced_data(const std::filesystem::path& path) {
  std::unique_ptr<Nrrd, NrrdNuke> header(nrrdNew());
  std::unique_ptr<NrrdIoState, IoStateNix> nio(nrrdIoStateNew());
  FRAMESIM_CHECK(header != nullptr && nio != nullptr, "nrrdNew or nrrdIoStateNew failed");
  nio->skipData = 1;
  if (nrrdLoad(header.get(), path.c_str(), nio.get()) != 0)
    fail(path, "cannot read: " + biff_message());
  if (header->type == nrrdTypeBlock || header->type <= nrrdTypeUnknown || header->type > nrrdTypeDouble)
    fail(path, "holds block data, not numbers");
  std::uint64_t elements = 1;
  std::string sizes;
  for (unsigned a = 0; a < header->dim; ++a) {
    const std::uint64_t n = header->axis[a].size;
    sizes += fmt::format("{}{}", a == 0 ? "" : " ", n);
    if (n == 0 || elements > std::numeric_limits<std::uint64_t>::max() / n / sizeof(double))
      fail(path, fmt::format("unsupported sizes {}", sizes));
    elements *= n;
  }
  const std::uint64_t bytes = elements * nrrdTypeSize[header->type];

  // What the data can occupy: the whole file (header included, an upper bound) and its detached data files.
  // Files named by a pattern ("data file: slice%03d.raw 1 100 1") are not counted: then there is no bound.
  std::error_code ec;
  std::uint64_t stored = std::filesystem::file_size(path, ec);
  if (nio->dataFNFormat != nullptr)
    return;
  const std::filesystem::path directory = nio->path != nullptr ? std::filesystem::path(nio->path) : path.parent_path();
  for (unsigned i = 0; nio->dataFNArr != nullptr && i < nio->dataFNArr->len; ++i) {
    if (nio->dataFN[i] == nullptr)
      continue;
    std::filesystem::path file(nio->dataFN[i]);
    if (file.is_relative())
      file = directory / file;
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    stored += ec ? 0 : size;
  }

  const NrrdEncoding* encoding = nio->encoding;
  std::uint64_t most = stored; // raw: one stored byte per data byte
  if (encoding == nrrdEncodingAscii)
    most = stored * nrrdTypeSize[header->type]; // at least one character per value
  else if (encoding == nrrdEncodingHex)
    most = stored / 2;
  else if (encoding == nrrdEncodingGzip)
    most = stored * MAX_GZIP_RATIO;
  else if (encoding != nullptr && encoding->isCompression != 0)
    most = stored * MAX_OTHER_COMPRESSION_RATIO;
  if (bytes > most)
    fail(path, fmt::format("cannot read: sizes {} of {} need {} bytes of data, more than {} bytes of {} data can hold",
                           sizes, airEnumStr(nrrdType, header->type), bytes, stored,
                           encoding != nullptr ? encoding->name : "stored"));
}

std::unique_ptr<Nrrd, NrrdNuke> load(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    fail(path, std::filesystem::exists(path, ec) ? "not a regular file" : "file does not exist");
  check_announced_data(path);
  std::unique_ptr<Nrrd, NrrdNuke> nrrd(nrrdNew());
  FRAMESIM_CHECK(nrrd != nullptr, "nrrdNew failed");
  if (nrrdLoad(nrrd.get(), path.c_str(), nullptr) != 0)
    fail(path, "cannot read: " + biff_message());
  if (nrrd->type == nrrdTypeBlock || nrrd->type <= nrrdTypeUnknown || nrrd->type > nrrdTypeDouble)
    fail(path, "holds block data, not numbers");
  if (nrrd->data == nullptr)
    fail(path, "holds no data");
  return nrrd;
}

/// Scale from a unit name to metres.
double unit_scale(const char* units, const std::filesystem::path& path) {
  if (units == nullptr)
    return 1.0;
  const std::string u = units;
  if (u.empty() || u == "m" || u == "meter" || u == "metre" || u == "meters" || u == "metres")
    return 1.0;
  if (u == "cm")
    return 1e-2;
  if (u == "mm")
    return 1e-3;
  if (u == "um" || u == "micron" || u == "microns")
    return 1e-6;
  fail(path, fmt::format("unsupported space unit \"{}\" (allowed: m, cm, mm, um)", u));
}

/// The grid of the three spatial axes first..first+2 and, per axis, whether the file stores it reversed.
struct GridGeometry {
  geometry::VoxelGrid grid;
  std::array<bool, 3> flipped{};
};

GridGeometry grid_from(const Nrrd& nrrd, unsigned first, const std::filesystem::path& path) {
  GridGeometry g;
  for (unsigned s = 0; s < 3; ++s) {
    const std::size_t n = nrrd.axis[first + s].size;
    if (n == 0 || n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      fail(path, fmt::format("axis {} has unsupported size {}", first + s, n));
    g.grid.dims[s] = static_cast<int>(n);
  }
  Eigen::Vector3d lowest_centre = Eigen::Vector3d::Zero();
  if (nrrd.spaceDim > 0) {
    if (nrrd.spaceDim != 3)
      fail(path, fmt::format("space dimension is {}, expected 3", nrrd.spaceDim));
    Eigen::Vector3d first_centre = Eigen::Vector3d::Zero();
    const bool have_origin = nrrdSpaceVecExists(3, nrrd.spaceOrigin) != 0;
    for (unsigned s = 0; s < 3; ++s) {
      const double scale = unit_scale(nrrd.spaceUnits[s], path);
      if (have_origin)
        first_centre[s] = nrrd.spaceOrigin[s] * scale;
      const double* d = nrrd.axis[first + s].spaceDirection;
      if (nrrdSpaceVecExists(3, d) == 0)
        fail(path, fmt::format("spatial axis {} has no space direction", first + s));
      for (unsigned c = 0; c < 3; ++c)
        if (c != s && d[c] != 0.0)
          fail(path, fmt::format("space direction of axis {} is ({}, {}, {}): only axis-aligned grids (diagonal "
                                 "space directions, x y z order) are supported",
                                 first + s, d[0], d[1], d[2]));
      if (!(d[s] != 0.0))
        fail(path, fmt::format("space direction of axis {} is zero", first + s));
      g.flipped[s] = d[s] < 0.0;
      g.grid.spacing[s] = std::abs(d[s]) * scale;
    }
    lowest_centre = first_centre;
    for (unsigned s = 0; s < 3; ++s)
      if (g.flipped[s])
        lowest_centre[s] -= (g.grid.dims[s] - 1) * g.grid.spacing[s];
    g.grid.origin = lowest_centre - 0.5 * g.grid.spacing;
  } else {
    for (unsigned s = 0; s < 3; ++s) {
      const NrrdAxisInfo& axis = nrrd.axis[first + s];
      const double scale = unit_scale(axis.units, path);
      const double spacing = airExists(axis.spacing) != 0 ? axis.spacing : 1.0;
      if (spacing == 0.0)
        fail(path, fmt::format("axis {} has zero spacing", first + s));
      g.flipped[s] = spacing < 0.0;
      g.grid.spacing[s] = std::abs(spacing) * scale;
      if (airExists(axis.min) != 0) {
        // "axis mins" is the low end of the first sample's cell when cell-centred, the sample itself otherwise.
        const double min = axis.min * scale;
        const double corner = axis.center == nrrdCenterCell ? min : min - 0.5 * g.grid.spacing[s];
        g.grid.origin[s] = g.flipped[s] ? corner - g.grid.dims[s] * g.grid.spacing[s] : corner;
      }
    }
  }
  if ((!g.grid.spacing.allFinite()) || (g.grid.spacing.array() <= 0.0).any() || !g.grid.origin.allFinite())
    fail(path, "non-finite or non-positive spacing or origin");

  // framesim's exact copies win when they describe the same grid (a tool that edits the geometry without
  // knowing these keys would leave them stale: then the space fields are trusted).
  const auto exact_vector = [&](const char* key) -> std::optional<Eigen::Vector3d> {
    const auto text = key_value(nrrd, key);
    return text ? parse_vector3(*text) : std::nullopt;
  };
  const auto exact_spacing = exact_vector(KEY_SPACING);
  const auto exact_origin = exact_vector(KEY_ORIGIN);
  if (exact_spacing && exact_origin) {
    const double tolerance = 1e-9 * (g.grid.origin.cwiseAbs().maxCoeff() + g.grid.spacing.maxCoeff());
    const bool same = (*exact_spacing - g.grid.spacing).cwiseAbs().maxCoeff() <= tolerance &&
                      (*exact_origin - g.grid.origin).cwiseAbs().maxCoeff() <= tolerance;
    if (same) {
      g.grid.spacing = *exact_spacing;
      g.grid.origin = *exact_origin;
    }
  }
  return g;
}

/// Index into the file's voxel order of our voxel `ijk` (undoing flipped axes).
std::size_t file_voxel(const GridGeometry& g, int i, int j, int k) {
  const Eigen::Vector3i& n = g.grid.dims;
  const std::size_t fi = static_cast<std::size_t>(g.flipped[0] ? n.x() - 1 - i : i);
  const std::size_t fj = static_cast<std::size_t>(g.flipped[1] ? n.y() - 1 - j : j);
  const std::size_t fk = static_cast<std::size_t>(g.flipped[2] ? n.z() - 1 - k : k);
  return fi + static_cast<std::size_t>(n.x()) * (fj + static_cast<std::size_t>(n.y()) * fk);
}

/// All values of the file as doubles, `components` per voxel, reordered into our voxel order.
std::vector<double> values_from(const Nrrd& nrrd, const GridGeometry& g, unsigned components) {
  const auto lookup = nrrdDLookup[nrrd.type];
  const auto n = static_cast<std::size_t>(g.grid.voxel_count());
  std::vector<double> out(n * components);
  std::size_t v = 0;
  for (int k = 0; k < g.grid.dims.z(); ++k)
    for (int j = 0; j < g.grid.dims.y(); ++j)
      for (int i = 0; i < g.grid.dims.x(); ++i, ++v) {
        const std::size_t f = file_voxel(g, i, j, k);
        for (unsigned c = 0; c < components; ++c)
          out[v * components + c] = lookup(nrrd.data, f * components + c);
      }
  return out;
}

/// All key/value pairs of the file except framesim's exact geometry keys, in file order.
std::vector<std::pair<std::string, std::string>> keys_of(const Nrrd& nrrd) {
  std::vector<std::pair<std::string, std::string>> keys;
  if (nrrd.kvpArr == nullptr)
    return keys;
  for (unsigned i = 0; i < nrrd.kvpArr->len; ++i) {
    const char* key = nrrd.kvp[2 * i];
    if (key == nullptr || std::string(key) == KEY_ORIGIN || std::string(key) == KEY_SPACING)
      continue;
    keys.emplace_back(key, nrrd.kvp[2 * i + 1] != nullptr ? nrrd.kvp[2 * i + 1] : "");
  }
  return keys;
}

} // namespace

std::optional<std::string> ComponentImage::key(const std::string& key) const {
  for (const auto& [k, v] : keys)
    if (k == key)
      return v;
  return std::nullopt;
}

void write_component_nrrd(const ComponentImage& image, const std::string& component_names,
                          const std::filesystem::path& path) {
  FRAMESIM_CHECK(image.components > 0, "a component image needs at least one component");
  FRAMESIM_CHECK(image.values.size() % image.components == 0, "{} values for {} components per voxel",
                 image.values.size(), image.components);
  check_grid(image.grid, image.values.size() / image.components);
  std::vector<double> data = image.values; // teem wants a mutable pointer
  const std::lock_guard teem(teem_mutex());
  const std::vector<std::size_t> sizes = {image.components, static_cast<std::size_t>(image.grid.dims.x()),
                                          static_cast<std::size_t>(image.grid.dims.y()),
                                          static_cast<std::size_t>(image.grid.dims.z())};
  auto nrrd = wrap(data.data(), nrrdTypeDouble, sizes, image.grid, component_names.c_str(), path);
  for (const auto& [key, value] : image.keys)
    add_key(*nrrd, path, key.c_str(), value);
  save(*nrrd, path);
}

ComponentImage read_component_nrrd(const std::filesystem::path& path, unsigned components, const std::string& what) {
  const std::lock_guard teem(teem_mutex());
  const auto nrrd = load(path);
  if (nrrd->dim != 4 || nrrd->axis[0].size != components)
    fail(path, fmt::format("{} has 4 axes, the first of size {}; this file has {} axes{}", what, components, nrrd->dim,
                           nrrd->dim > 0 ? fmt::format(", the first of size {}", nrrd->axis[0].size) : ""));
  ComponentImage out;
  const GridGeometry g = grid_from(*nrrd, 1, path);
  out.grid = g.grid;
  out.components = components;
  out.values = values_from(*nrrd, g, components);
  out.keys = keys_of(*nrrd);
  return out;
}

void write_scalar_nrrd(const geometry::VoxelGrid& grid, std::span<const double> values,
                       const std::filesystem::path& path) {
  write_scalar(grid, values, nrrdTypeDouble, path);
}

void write_scalar_nrrd(const geometry::VoxelGrid& grid, std::span<const std::int32_t> values,
                       const std::filesystem::path& path) {
  write_scalar(grid, values, nrrdTypeInt, path);
}

void write_scalar_nrrd(const geometry::VoxelGrid& grid, std::span<const std::uint8_t> values,
                       const std::filesystem::path& path) {
  write_scalar(grid, values, nrrdTypeUChar, path);
}

ScalarImage read_scalar_nrrd(const std::filesystem::path& path) {
  const std::lock_guard teem(teem_mutex());
  const auto nrrd = load(path);
  unsigned first = 0;
  if (nrrd->dim == 4 && nrrd->axis[0].size == 1)
    first = 1;
  else if (nrrd->dim != 3) {
    std::vector<std::size_t> sizes;
    for (unsigned a = 0; a < nrrd->dim; ++a)
      sizes.push_back(nrrd->axis[a].size);
    fail(path, fmt::format("a scalar volume has 3 axes (x, y, z), this file has {} (sizes {})", nrrd->dim,
                           fmt::join(sizes, " ")));
  }
  ScalarImage out;
  const GridGeometry g = grid_from(*nrrd, first, path);
  out.grid = g.grid;
  out.values = values_from(*nrrd, g, 1);
  return out;
}

} // namespace framesim::io
