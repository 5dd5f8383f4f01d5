#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/nrrd.hpp"
#include "io/nrrd_test_util.hpp"
#include "support/paths.hpp"

namespace framesim::io {
namespace {

using framesim::testing::anisotropic_grid;
using framesim::testing::expect_bytes_equal;
using framesim::testing::expect_grid_bit_equal;
using framesim::testing::expect_throws_naming;
using framesim::testing::fresh_temp_dir;
using framesim::testing::write_file;

/// Two components per voxel with values of every magnitude and sign, and keys that need escaping.
ComponentImage random_components(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  ComponentImage image;
  image.grid = anisotropic_grid();
  image.components = 2;
  image.values.resize(2 * static_cast<std::size_t>(image.grid.voxel_count()));
  for (auto& v : image.values)
    v = normal(rng) * std::pow(10.0, 6.0 * normal(rng));
  image.keys = {{"first_key", "a value with spaces"}, {"second_key", "[\"json\", 1]"}};
  return image;
}

TEST(NrrdComponents, RoundTripIsBitExactWithKeysInOrder) {
  const unsigned seed = 20240611;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const auto dir = fresh_temp_dir();
  const auto original = random_components(seed);
  write_component_nrrd(original, "a,b", dir / "c.nrrd");
  const auto back = read_component_nrrd(dir / "c.nrrd", 2, "a pair field");
  expect_grid_bit_equal(original.grid, back.grid);
  EXPECT_EQ(back.components, 2U);
  expect_bytes_equal(original.values, back.values, "values");
  EXPECT_EQ(back.keys, original.keys); // the exact geometry keys are not among them
  EXPECT_EQ(back.key("second_key"), original.keys[1].second);
  EXPECT_FALSE(back.key("framesim_origin").has_value());
}

TEST(NrrdComponents, ComponentAxisIsAListAxis) {
  const auto dir = fresh_temp_dir();
  write_component_nrrd(random_components(1), "a,b", dir / "c.nrrd");
  std::ifstream in(dir / "c.nrrd", std::ios::binary);
  std::string header(4096, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<std::size_t>(in.gcount()));
  header = header.substr(0, header.find("\n\n"));
  EXPECT_NE(header.find("kinds: list space space space"), std::string::npos) << header;
  EXPECT_NE(header.find("sizes: 2 7 5 3"), std::string::npos) << header;
}

TEST(NrrdComponents, WrongComponentCountIsRejected) {
  const auto dir = fresh_temp_dir();
  write_component_nrrd(random_components(2), "a,b", dir / "c.nrrd");
  expect_throws_naming(dir / "c.nrrd", "a triple field has 4 axes, the first of size 3",
                       [](const auto& p) { return read_component_nrrd(p, 3, "a triple field"); });
  const auto grid = anisotropic_grid();
  write_scalar_nrrd(grid, std::vector<double>(static_cast<std::size_t>(grid.voxel_count()), 1.0), dir / "s.nrrd");
  expect_throws_naming(dir / "s.nrrd", "4 axes", [](const auto& p) { return read_component_nrrd(p, 2, "a pair"); });
}

TEST(NrrdScalar, RoundTripIsBitExact) {
  const auto dir = fresh_temp_dir();
  const auto grid = anisotropic_grid();
  std::mt19937 rng(42);
  std::normal_distribution<double> normal;
  std::vector<double> values(static_cast<std::size_t>(grid.voxel_count()));
  for (auto& v : values)
    v = normal(rng) * 1e5;
  write_scalar_nrrd(grid, values, dir / "s.nrrd");
  const auto back = read_scalar_nrrd(dir / "s.nrrd");
  expect_grid_bit_equal(grid, back.grid);
  expect_bytes_equal(values, back.values, "values");
}

TEST(NrrdScalar, IntegerTypesConvertToDouble) {
  const auto dir = fresh_temp_dir();
  const auto grid = anisotropic_grid();
  const auto n = static_cast<std::size_t>(grid.voxel_count());
  std::vector<std::int32_t> labels(n);
  std::vector<std::uint8_t> mask(n);
  for (std::size_t v = 0; v < n; ++v) {
    labels[v] = static_cast<std::int32_t>(v) - 50;
    mask[v] = static_cast<std::uint8_t>(v % 2);
  }
  write_scalar_nrrd(grid, labels, dir / "labels.nrrd");
  write_scalar_nrrd(grid, mask, dir / "mask.nrrd");
  const auto l = read_scalar_nrrd(dir / "labels.nrrd");
  const auto m = read_scalar_nrrd(dir / "mask.nrrd");
  expect_grid_bit_equal(grid, l.grid);
  for (std::size_t v = 0; v < n; ++v) {
    EXPECT_EQ(l.values[v], labels[v]);
    EXPECT_EQ(m.values[v], mask[v]);
  }
}

TEST(NrrdScalar, ForeignHeaderWithMillimetresAndFlippedAxis) {
  // A hand-written file in the style of medical images: uint8, mm, a negative x direction.
  const auto dir = fresh_temp_dir();
  const std::string header = "NRRD0004\n"
                             "type: uint8\n"
                             "dimension: 3\n"
                             "space dimension: 3\n"
                             "sizes: 3 2 1\n"
                             "space directions: (-2,0,0) (0,0.5,0) (0,0,1)\n"
                             "space units: \"mm\" \"mm\" \"mm\"\n"
                             "space origin: (10,0,0)\n"
                             "encoding: ascii\n"
                             "\n"
                             "1 2 3\n4 5 6\n";
  write_file(dir / "foreign.nrrd", header);
  const auto s = read_scalar_nrrd(dir / "foreign.nrrd");
  EXPECT_EQ(s.grid.dims, Eigen::Vector3i(3, 2, 1));
  EXPECT_DOUBLE_EQ(s.grid.spacing.x(), 2e-3);
  EXPECT_DOUBLE_EQ(s.grid.spacing.y(), 0.5e-3);
  // Samples at x = 10, 8, 6 mm: the lowest centre is 6 mm, its cell starts at 5 mm.
  EXPECT_NEAR(s.grid.origin.x(), 5e-3, 1e-15);
  EXPECT_NEAR(s.grid.origin.y(), -0.25e-3, 1e-15);
  const std::vector<double> expected = {3, 2, 1, 6, 5, 4};
  EXPECT_EQ(s.values, expected);
}

TEST(NrrdScalar, RotatedGridIsRejected) {
  const auto dir = fresh_temp_dir();
  write_file(dir / "rotated.nrrd", "NRRD0004\ntype: float\ndimension: 3\nspace dimension: 3\nsizes: 1 1 1\n"
                                   "space directions: (0,1,0) (1,0,0) (0,0,1)\nencoding: ascii\n\n1\n");
  expect_throws_naming(dir / "rotated.nrrd", "axis-aligned", [](const auto& p) { return read_scalar_nrrd(p); });
}

TEST(NrrdErrors, MissingFileNamesPath) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(dir / "nope.nrrd", "does not exist",
                       [](const auto& p) { return read_component_nrrd(p, 2, "a pair field"); });
  expect_throws_naming(dir / "nope.nrrd", "does not exist", [](const auto& p) { return read_scalar_nrrd(p); });
}

TEST(NrrdErrors, DirectoryIsNotAFile) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(dir, "not a regular file", [](const auto& p) { return read_scalar_nrrd(p); });
}

TEST(NrrdErrors, EmptyFileNamesPathAndTeemMessage) {
  const auto dir = fresh_temp_dir();
  write_file(dir / "empty.nrrd", "");
  expect_throws_naming(dir / "empty.nrrd", "cannot read",
                       [](const auto& p) { return read_component_nrrd(p, 2, "a pair field"); });
}

TEST(NrrdErrors, GarbageFileNamesPath) {
  const auto dir = fresh_temp_dir();
  write_file(dir / "garbage.nrrd", std::string("\x89PNG\r\n\x1a\n garbage \x01\x02\x03", 20));
  expect_throws_naming(dir / "garbage.nrrd", "cannot read",
                       [](const auto& p) { return read_component_nrrd(p, 2, "a pair field"); });
  write_file(dir / "bad_header.nrrd", "NRRD0004\ntype: double\ndimension: banana\n\n");
  expect_throws_naming(dir / "bad_header.nrrd", "cannot read", [](const auto& p) { return read_scalar_nrrd(p); });
}

TEST(NrrdErrors, TruncatedDataNamesPath) {
  const auto dir = fresh_temp_dir();
  write_file(dir / "short.nrrd", "NRRD0004\ntype: double\ndimension: 3\nsizes: 10 10 10\nencoding: raw\n\nabc");
  expect_throws_naming(dir / "short.nrrd", "cannot read", [](const auto& p) { return read_scalar_nrrd(p); });
}

TEST(NrrdErrors, WrongSizesUnknownEncodingAndTypeNamePath) {
  const auto dir = fresh_temp_dir();
  // Three sizes for a dimension of 2, and a 2D image where a volume is needed.
  write_file(dir / "sizes.nrrd", "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2 2\nencoding: raw\n\n12345678");
  expect_throws_naming(dir / "sizes.nrrd", "cannot read", [](const auto& p) { return read_scalar_nrrd(p); });
  write_file(dir / "flat.nrrd", "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n\n1234");
  expect_throws_naming(dir / "flat.nrrd", "", [](const auto& p) { return read_scalar_nrrd(p); });
  write_file(dir / "encoding.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: morse\n\n.");
  expect_throws_naming(dir / "encoding.nrrd", "cannot read", [](const auto& p) { return read_scalar_nrrd(p); });
  write_file(dir / "type.nrrd", "NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\n.");
  expect_throws_naming(dir / "type.nrrd", "cannot read", [](const auto& p) { return read_scalar_nrrd(p); });
}

} // namespace
} // namespace framesim::io
