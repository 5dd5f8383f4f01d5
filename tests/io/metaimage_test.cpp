#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

#include "framesim/core/error.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/io/nrrd.hpp"
#include "support/paths.hpp"

namespace framesim::io {
namespace {

using framesim::testing::fresh_temp_dir;
using framesim::testing::source_dir;
using framesim::testing::write_file;

geometry::VoxelGrid anisotropic_grid() {
  geometry::VoxelGrid grid;
  grid.dims = {7, 5, 3};
  grid.spacing = {0.1, 0.0123456789, 3.3e-3};
  grid.origin = {-0.7, 0.1 + 0.2, 1.0 / 3.0}; // 0.1 + 0.2 != 0.3: non-representable on purpose
  return grid;
}

void expect_grid_bit_equal(const geometry::VoxelGrid& a, const geometry::VoxelGrid& b) {
  EXPECT_EQ(a.dims, b.dims);
  EXPECT_EQ(std::memcmp(a.spacing.data(), b.spacing.data(), sizeof(double) * 3), 0)
      << a.spacing.transpose() << " vs " << b.spacing.transpose();
  EXPECT_EQ(std::memcmp(a.origin.data(), b.origin.data(), sizeof(double) * 3), 0)
      << a.origin.transpose() << " vs " << b.origin.transpose();
}

void expect_grid_near(const geometry::VoxelGrid& a, const geometry::VoxelGrid& b) {
  EXPECT_EQ(a.dims, b.dims);
  // Offsets go through decimal text and ± ½ spacing: a few ulps of the coordinates.
  EXPECT_LT((a.spacing - b.spacing).cwiseAbs().maxCoeff(), 1e-14)
      << a.spacing.transpose() << " vs " << b.spacing.transpose();
  EXPECT_LT((a.origin - b.origin).cwiseAbs().maxCoeff(), 1e-14)
      << a.origin.transpose() << " vs " << b.origin.transpose();
}

void expect_throws_naming(const std::filesystem::path& path, const std::string& fragment) {
  try {
    (void)read_metaimage(path);
    FAIL() << "no InputError for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

/// A MetaImage header as an ordered list of keys, edited by the tests; ElementDataFile stays last.
struct Header {
  std::vector<std::pair<std::string, std::string>> keys = {
      {"ObjectType", "Image"},          {"NDims", "3"},      {"DimSize", "4 3 2"},
      {"ElementSpacing", "0.5 0.25 2"}, {"Offset", "1 2 3"}, {"ElementType", "MET_UCHAR"},
      {"ElementDataFile", "data.raw"}};

  Header& set(const std::string& key, const std::string& value) {
    for (auto& [k, v] : keys)
      if (k == key) {
        v = value;
        return *this;
      }
    keys.insert(keys.end() - 1, {key, value});
    return *this;
  }
  Header& erase(const std::string& key) {
    std::erase_if(keys, [&](const auto& kv) { return kv.first == key; });
    return *this;
  }
  [[nodiscard]] std::string text() const {
    std::string out;
    for (const auto& [k, v] : keys)
      out += k + " = " + v + "\n";
    return out;
  }
};

/// The 24 bytes 0..23 of the default 4 x 3 x 2 uchar image.
std::string ramp_bytes(std::size_t n = 24) {
  std::string bytes(n, '\0');
  for (std::size_t i = 0; i < n; ++i)
    bytes[i] = static_cast<char>(i);
  return bytes;
}

std::filesystem::path write_mhd(const std::filesystem::path& dir, const Header& header, const std::string& raw) {
  write_file(dir / "data.raw", raw);
  return write_file(dir / "image.mhd", header.text());
}

template <class T>
std::string bytes_of(const std::vector<T>& values, bool big_endian) {
  std::string out;
  for (const T& v : values) {
    std::array<char, sizeof(T)> b{};
    std::memcpy(b.data(), &v, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big))
      std::reverse(b.begin(), b.end());
    out.append(b.data(), b.size());
  }
  return out;
}

// ---------------------------------------------------------------------------------------------- round trips

TEST(MetaImage, MhdRoundTripIsBitExact) {
  const unsigned seed = 20251217;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1e6);
  const auto grid = anisotropic_grid();
  std::vector<double> values(static_cast<std::size_t>(grid.voxel_count()));
  for (double& v : values)
    v = normal(rng);
  const auto dir = fresh_temp_dir();
  write_metaimage(grid, values, dir / "field.mhd");
  ASSERT_TRUE(std::filesystem::exists(dir / "field.raw"));
  EXPECT_EQ(std::filesystem::file_size(dir / "field.raw"), values.size() * sizeof(double));
  const auto back = read_metaimage(dir / "field.mhd");
  expect_grid_bit_equal(grid, back.grid);
  ASSERT_EQ(back.values.size(), values.size());
  EXPECT_EQ(std::memcmp(back.values.data(), values.data(), values.size() * sizeof(double)), 0);
}

TEST(MetaImage, MhaRoundTripOfLabels) {
  const auto grid = anisotropic_grid();
  const auto n = static_cast<std::size_t>(grid.voxel_count());
  std::vector<std::int32_t> labels(n);
  std::vector<std::uint8_t> bytes(n);
  for (std::size_t v = 0; v < n; ++v) {
    labels[v] = static_cast<std::int32_t>(v * 7919 % 1000) - 500;
    bytes[v] = static_cast<std::uint8_t>(v * 31 % 256);
  }
  const auto dir = fresh_temp_dir();
  write_metaimage(grid, labels, dir / "labels.mha");
  write_metaimage(grid, bytes, dir / "bytes.mha");
  EXPECT_FALSE(std::filesystem::exists(dir / "labels.raw"));
  const auto back_labels = read_metaimage(dir / "labels.mha");
  const auto back_bytes = read_metaimage(dir / "bytes.mha");
  expect_grid_bit_equal(grid, back_labels.grid);
  expect_grid_bit_equal(grid, back_bytes.grid);
  for (std::size_t v = 0; v < n; ++v) {
    ASSERT_EQ(back_labels.values[v], labels[v]) << v;
    ASSERT_EQ(back_bytes.values[v], bytes[v]) << v;
  }
}

TEST(MetaImage, OffsetIsFirstVoxelCentreAndShiftTranslatesGrid) {
  const auto dir = fresh_temp_dir();
  const auto a = read_metaimage(write_mhd(dir / "a", Header(), ramp_bytes()));
  EXPECT_EQ(a.grid.dims, Eigen::Vector3i(4, 3, 2));
  EXPECT_EQ(a.grid.spacing, Eigen::Vector3d(0.5, 0.25, 2.0));
  EXPECT_EQ(a.grid.origin, Eigen::Vector3d(0.75, 1.875, 2.0)); // Offset − ½ spacing
  EXPECT_EQ(a.grid.centre(Eigen::Vector3i(0, 0, 0)), Eigen::Vector3d(1.0, 2.0, 3.0));
  const auto b = read_metaimage(write_mhd(dir / "b", Header().set("Offset", "11 -2 3.5"), ramp_bytes()));
  EXPECT_EQ(b.grid.dims, a.grid.dims);
  EXPECT_EQ(b.grid.spacing, a.grid.spacing);
  EXPECT_LT((b.grid.origin - a.grid.origin - Eigen::Vector3d(10.0, -4.0, 0.5)).norm(), 1e-14);
  EXPECT_EQ(b.values, a.values);
  // Synonyms of Offset.
  const auto c =
      read_metaimage(write_mhd(dir / "c", Header().erase("Offset").set("Position", "11 -2 3.5"), ramp_bytes()));
  EXPECT_EQ(c.grid.origin, b.grid.origin);
  const auto d =
      read_metaimage(write_mhd(dir / "d", Header().erase("Offset").set("Origin", "11 -2 3.5"), ramp_bytes()));
  EXPECT_EQ(d.grid.origin, b.grid.origin);
  for (std::size_t v = 0; v < 24; ++v)
    EXPECT_EQ(a.values[v], static_cast<double>(v));
}

TEST(MetaImage, UnitScalesSpacingAndOffsetOnly) {
  const auto dir = fresh_temp_dir();
  const auto path =
      write_mhd(dir, Header().set("ElementType", "MET_SHORT"), bytes_of(std::vector<std::int16_t>(24, 1000), false));
  const auto mm = read_metaimage(path, 1e-3);
  EXPECT_LT((mm.grid.spacing - Eigen::Vector3d(0.5e-3, 0.25e-3, 2e-3)).norm(), 1e-18);
  EXPECT_LT((mm.grid.centre(Eigen::Vector3i(0, 0, 0)) - Eigen::Vector3d(1e-3, 2e-3, 3e-3)).norm(), 1e-17);
  EXPECT_EQ(mm.values, std::vector<double>(24, 1000.0));
  try {
    (void)read_metaimage(path, -1.0);
    FAIL() << "no error for a negative unit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unit"), std::string::npos) << e.what();
  }
}

/// The image of `anisotropic_grid()` with value = linear index, stored in the file with the given axis
/// permutation and flips: file axis a runs along grid axis axis[a], reversed when flipped[a].
struct Reoriented {
  Header header;
  std::string raw;
};

Reoriented reoriented(const geometry::VoxelGrid& grid, std::array<int, 3> axis, std::array<bool, 3> flipped) {
  std::array<int, 3> file_dims{};
  for (std::size_t a = 0; a < 3; ++a)
    file_dims[a] = grid.dims[axis[a]];
  std::vector<double> file_values;
  for (int f2 = 0; f2 < file_dims[2]; ++f2)
    for (int f1 = 0; f1 < file_dims[1]; ++f1)
      for (int f0 = 0; f0 < file_dims[0]; ++f0) {
        const std::array<int, 3> f = {f0, f1, f2};
        Eigen::Vector3i ijk;
        for (std::size_t a = 0; a < 3; ++a)
          ijk[axis[a]] = flipped[a] ? file_dims[a] - 1 - f[a] : f[a];
        file_values.push_back(static_cast<double>(grid.index(ijk)));
      }
  // The first file voxel's centre.
  Eigen::Vector3i first;
  for (std::size_t a = 0; a < 3; ++a)
    first[axis[a]] = flipped[a] ? file_dims[a] - 1 : 0;
  const Eigen::Vector3d offset = grid.centre(first);
  std::string matrix;
  std::string spacing;
  for (std::size_t a = 0; a < 3; ++a) {
    for (int s = 0; s < 3; ++s)
      matrix += s == axis[a] ? (flipped[a] ? "-1 " : "1 ") : "0 ";
    spacing += fmt::format("{:.17g} ", grid.spacing[axis[a]]);
  }
  Reoriented r;
  r.header.set("DimSize", fmt::format("{} {} {}", file_dims[0], file_dims[1], file_dims[2]))
      .set("ElementSpacing", spacing)
      .set("Offset", fmt::format("{:.17g} {:.17g} {:.17g}", offset.x(), offset.y(), offset.z()))
      .set("TransformMatrix", matrix)
      .set("ElementType", "MET_DOUBLE");
  r.raw = bytes_of(file_values, std::endian::native == std::endian::big);
  return r;
}

TEST(MetaImage, FlippedAndPermutedTransformGivesSameVoxelsInGridOrder) {
  const auto grid = anisotropic_grid();
  const std::vector<std::pair<std::array<int, 3>, std::array<bool, 3>>> cases = {
      {{0, 1, 2}, {true, false, false}},  {{0, 1, 2}, {false, true, true}}, {{0, 1, 2}, {true, true, true}},
      {{1, 0, 2}, {false, false, false}}, {{2, 0, 1}, {true, false, true}}, {{1, 2, 0}, {false, true, false}}};
  const auto dir = fresh_temp_dir();
  int n = 0;
  for (const auto& [axis, flipped] : cases) {
    SCOPED_TRACE(
        fmt::format("axes {} {} {}, flipped {} {} {}", axis[0], axis[1], axis[2], flipped[0], flipped[1], flipped[2]));
    const auto r = reoriented(grid, axis, flipped);
    const auto image = read_metaimage(write_mhd(dir / std::to_string(n++), r.header, r.raw));
    expect_grid_near(grid, image.grid);
    ASSERT_EQ(image.values.size(), static_cast<std::size_t>(grid.voxel_count()));
    for (std::size_t v = 0; v < image.values.size(); ++v)
      ASSERT_EQ(image.values[v], static_cast<double>(v)) << "voxel " << v;
  }
  // Orientation and Rotation are synonyms of TransformMatrix.
  auto r = reoriented(grid, {0, 1, 2}, {true, false, false});
  r.header.erase("TransformMatrix").set("Orientation", "-1 0 0 0 1 0 0 0 1");
  const auto image = read_metaimage(write_mhd(dir / "orientation", r.header, r.raw));
  expect_grid_near(grid, image.grid);
  EXPECT_EQ(image.values[1], 1.0);
}

TEST(MetaImage, ReadsEveryElementTypeInBothByteOrders) {
  const auto dir = fresh_temp_dir();
  const std::vector<double> expected = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11,
                                        12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 100};
  const auto check = [&](const std::string& type, const std::string& raw, const std::vector<double>& want, bool msb) {
    SCOPED_TRACE(type + (msb ? " MSB" : " LSB"));
    const auto sub = dir / (type + (msb ? "_msb" : "_lsb"));
    const auto image = read_metaimage(
        write_mhd(sub, Header().set("ElementType", type).set("ElementByteOrderMSB", msb ? "True" : "False"), raw));
    EXPECT_EQ(image.values, want);
  };
  std::vector<double> negative = expected;
  negative[3] = -3.0;
  negative[23] = -100.0;
  for (const bool msb : {false, true}) {
    const auto as = [&](auto zero, const std::vector<double>& v) {
      std::vector<decltype(zero)> typed;
      for (double x : v)
        typed.push_back(static_cast<decltype(zero)>(x));
      return bytes_of(typed, msb);
    };
    check("MET_UCHAR", as(std::uint8_t{}, expected), expected, msb);
    check("MET_CHAR", as(std::int8_t{}, negative), negative, msb);
    check("MET_USHORT", as(std::uint16_t{}, expected), expected, msb);
    check("MET_SHORT", as(std::int16_t{}, negative), negative, msb);
    check("MET_UINT", as(std::uint32_t{}, expected), expected, msb);
    check("MET_INT", as(std::int32_t{}, negative), negative, msb);
    check("MET_ULONG", as(std::uint32_t{}, expected), expected, msb);
    check("MET_LONG", as(std::int32_t{}, negative), negative, msb);
    check("MET_ULONG_LONG", as(std::uint64_t{}, expected), expected, msb);
    check("MET_LONG_LONG", as(std::int64_t{}, negative), negative, msb);
    check("MET_FLOAT", as(float{}, negative), negative, msb);
    check("MET_DOUBLE", as(double{}, negative), negative, msb);
  }
  // BinaryDataByteOrderMSB is a synonym.
  const auto image = read_metaimage(
      write_mhd(dir / "binary_msb", Header().set("ElementType", "MET_USHORT").set("BinaryDataByteOrderMSB", "True"),
                bytes_of(std::vector<std::uint16_t>(24, 258), true)));
  EXPECT_EQ(image.values, std::vector<double>(24, 258.0));
}

TEST(MetaImage, IgnoresUnknownKeysAndAnatomicalOrientation) {
  const auto dir = fresh_temp_dir();
  const auto image = read_metaimage(write_mhd(dir,
                                              Header()
                                                  .set("AnatomicalOrientation", "LPS")
                                                  .set("CenterOfRotation", "0 0 0")
                                                  .set("ElementNumberOfChannels", "1")
                                                  .set("SomeVendorKey", "whatever = it says")
                                                  .set("BinaryData", "True")
                                                  .set("CompressedData", "False"),
                                              ramp_bytes()));
  EXPECT_EQ(image.values[23], 23.0);
}

TEST(MetaImage, HeaderSizeSkipsLeadingBytes) {
  const auto dir = fresh_temp_dir();
  const auto skip = read_metaimage(write_mhd(dir / "skip", Header().set("HeaderSize", "5"), "HELLO" + ramp_bytes()));
  EXPECT_EQ(skip.values[23], 23.0);
  const auto end = read_metaimage(write_mhd(dir / "end", Header().set("HeaderSize", "-1"), "anything" + ramp_bytes()));
  EXPECT_EQ(end.values[0], 0.0);
  EXPECT_EQ(end.values[23], 23.0);
}

TEST(MetaImage, ReadsZlibCompressedLocalData) {
  const std::string raw = ramp_bytes();
  std::string packed(compressBound(static_cast<uLong>(raw.size())), '\0');
  uLongf packed_size = static_cast<uLongf>(packed.size());
  ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size, reinterpret_cast<const Bytef*>(raw.data()),
                      static_cast<uLong>(raw.size()), 9),
            Z_OK);
  packed.resize(packed_size);
  const auto dir = fresh_temp_dir();
  auto header = Header().set("CompressedData", "True").set("CompressedDataSize", std::to_string(packed_size));
  header.set("ElementDataFile", "LOCAL");
  const auto image = read_metaimage(write_file(dir / "packed.mha", header.text() + packed));
  EXPECT_EQ(image.values[23], 23.0);
  // A stream shorter than the image.
  std::string short_packed(compressBound(20), '\0');
  uLongf short_size = static_cast<uLongf>(short_packed.size());
  ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(short_packed.data()), &short_size,
                      reinterpret_cast<const Bytef*>(raw.data()), 20, 9),
            Z_OK);
  short_packed.resize(short_size);
  header.erase("CompressedDataSize");
  expect_throws_naming(write_file(dir / "short.mha", header.text() + short_packed), "truncated");
  expect_throws_naming(write_file(dir / "corrupt.mha", header.text() + std::string(30, 'x')), "corrupt");
}

TEST(MetaImage, SteakAssetsAgree) {
  const auto nrrd = read_scalar_nrrd(source_dir() / "examples" / "assets" / "steak_labels.nrrd");
  const auto mhd = read_metaimage(source_dir() / "examples" / "assets" / "steak_labels.mhd");
  EXPECT_EQ(nrrd.grid.dims, Eigen::Vector3i(84, 44, 14));
  expect_grid_bit_equal(nrrd.grid, mhd.grid);
  EXPECT_EQ(nrrd.values, mhd.values);
  EXPECT_LT((nrrd.grid.origin + nrrd.grid.upper()).norm(), 1e-12) << "the steak is centred on the origin";
  EXPECT_EQ(nrrd.grid.spacing, Eigen::Vector3d::Constant(0.0025));
  std::array<int, 4> counts{};
  for (double v : nrrd.values) {
    ASSERT_TRUE(v >= 0 && v <= 3 && v == std::floor(v)) << v;
    ++counts[static_cast<std::size_t>(v)];
  }
  for (int label = 0; label < 4; ++label)
    EXPECT_GT(counts[static_cast<std::size_t>(label)], 0) << "label " << label;
}

// ---------------------------------------------------------------------------------------------- errors

TEST(MetaImageErrors, MissingHeader) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(dir / "nothing.mhd", "does not exist");
  expect_throws_naming(dir, "not a regular file");
}

TEST(MetaImageErrors, MissingRawFile) {
  const auto dir = fresh_temp_dir();
  const auto path = write_file(dir / "image.mhd", Header().text());
  expect_throws_naming(path, "data.raw' does not exist");
}

TEST(MetaImageErrors, RawFileTooShortOrTooLong) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(write_mhd(dir / "short", Header(), ramp_bytes(23)),
                       "truncated: it holds 23 bytes, the image needs 24");
  expect_throws_naming(write_mhd(dir / "long", Header(), ramp_bytes(25)),
                       "too long: it holds 25 bytes, the image needs 24");
  expect_throws_naming(write_mhd(dir / "short_type", Header().set("ElementType", "MET_FLOAT"), ramp_bytes(24)),
                       "the image needs 96");
  auto local = Header().set("ElementDataFile", "LOCAL");
  expect_throws_naming(write_file(dir / "short.mha", local.text() + ramp_bytes(10)), "truncated");
  expect_throws_naming(write_file(dir / "long.mha", local.text() + ramp_bytes(30)), "too long");
}

TEST(MetaImageErrors, WrongValueCounts) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(write_mhd(dir / "dims", Header().set("DimSize", "4 3"), ramp_bytes()),
                       "DimSize = \"4 3\": expected 3 integers, got 2");
  expect_throws_naming(write_mhd(dir / "spacing", Header().set("ElementSpacing", "1 1 1 1"), ramp_bytes()),
                       "expected 3 numbers, got 4");
  expect_throws_naming(write_mhd(dir / "offset", Header().set("Offset", "1 2 x"), ramp_bytes()),
                       "\"x\" is not a finite number");
}

TEST(MetaImageErrors, ZeroOrNegativeSizeOrSpacing) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(write_mhd(dir / "zero_size", Header().set("DimSize", "4 0 2"), ramp_bytes()),
                       "sizes must be positive");
  expect_throws_naming(write_mhd(dir / "negative_size", Header().set("DimSize", "4 -3 2"), ramp_bytes()),
                       "sizes must be positive");
  expect_throws_naming(write_mhd(dir / "zero_spacing", Header().set("ElementSpacing", "0.5 0 2"), ramp_bytes()),
                       "spacings must be positive");
  expect_throws_naming(write_mhd(dir / "negative_spacing", Header().set("ElementSpacing", "-0.5 1 2"), ramp_bytes()),
                       "spacings must be positive");
  expect_throws_naming(
      write_mhd(dir / "element_size", Header().erase("ElementSpacing").set("ElementSize", "1 -1 1"), ramp_bytes()),
      "ElementSize");
}

TEST(MetaImageErrors, UnknownElementType) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(write_mhd(dir, Header().set("ElementType", "MET_HALF"), ramp_bytes()),
                       "MET_HALF\": unknown element type");
}

TEST(MetaImageErrors, MissingRequiredKeys) {
  const auto dir = fresh_temp_dir();
  for (const std::string key : {"NDims", "DimSize", "ElementType", "ElementDataFile"}) {
    SCOPED_TRACE(key);
    expect_throws_naming(write_mhd(dir / key, Header().erase(key), ramp_bytes()), "missing required key " + key);
  }
}

TEST(MetaImageErrors, NotA3dScalarImage) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(write_mhd(dir / "2d", Header().set("NDims", "2"), ramp_bytes()), "NDims = 3");
  expect_throws_naming(write_mhd(dir / "channels", Header().set("ElementNumberOfChannels", "3"), ramp_bytes()),
                       "ElementNumberOfChannels = 1");
  expect_throws_naming(write_mhd(dir / "object", Header().set("ObjectType", "Tube"), ramp_bytes()),
                       "ObjectType = Image");
  expect_throws_naming(write_mhd(dir / "ascii", Header().set("BinaryData", "False"), ramp_bytes()), "ASCII");
  expect_throws_naming(write_mhd(dir / "list", Header().set("ElementDataFile", "LIST"), ramp_bytes()), "several files");
}

TEST(MetaImageErrors, GarbageLines) {
  const auto dir = fresh_temp_dir();
  write_file(dir / "data.raw", ramp_bytes());
  const auto text = Header().text();
  expect_throws_naming(write_file(dir / "no_equals.mhd", "NDims = 3\nthis is not a header\n" + text),
                       "line 2 is not a 'Key = Value' header line");
  expect_throws_naming(write_file(dir / "bad_key.mhd", "Dim Size = 3\n" + text), "line 1 is not");
  expect_throws_naming(write_file(dir / "binary.mhd", std::string("\x89PNG\r\n\x1a\n", 8) + text), "line 1 is not");
  expect_throws_naming(write_file(dir / "repeated.mhd", "NDims = 3\n" + text), "NDims repeats NDims of line 1");
  expect_throws_naming(write_file(dir / "bad_bool.mhd", Header().set("ElementByteOrderMSB", "maybe").text()),
                       "expected True or False");
}

TEST(MetaImageErrors, NonAxisAlignedTransform) {
  const auto dir = fresh_temp_dir();
  const double c = std::cos(0.3);
  const double s = std::sin(0.3);
  expect_throws_naming(write_mhd(dir / "rotated",
                                 Header().set("TransformMatrix", fmt::format("{} {} 0 {} {} 0 0 0 1", c, s, -s, c)),
                                 ramp_bytes()),
                       "only axis-aligned transforms");
  expect_throws_naming(write_mhd(dir / "sheared", Header().set("TransformMatrix", "1 0.5 0 0 1 0 0 0 1"), ramp_bytes()),
                       "only axis-aligned transforms");
  expect_throws_naming(write_mhd(dir / "scaled", Header().set("TransformMatrix", "2 0 0 0 1 0 0 0 1"), ramp_bytes()),
                       "only axis-aligned transforms");
  expect_throws_naming(write_mhd(dir / "singular", Header().set("TransformMatrix", "1 0 0 1 0 0 0 0 1"), ramp_bytes()),
                       "singular");
  expect_throws_naming(write_mhd(dir / "count", Header().set("TransformMatrix", "1 0 0 0 1 0"), ramp_bytes()),
                       "expected 9 numbers");
}

} // namespace
} // namespace framesim::io
