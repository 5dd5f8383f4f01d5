#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/nrrd.hpp"
#include "support/paths.hpp"

namespace framesim::io {
namespace {

using framesim::testing::fresh_temp_dir;
using framesim::testing::write_file;

geometry::VoxelGrid anisotropic_grid() {
  geometry::VoxelGrid grid;
  grid.dims = {7, 5, 3};
  grid.spacing = {0.1, 0.0123456789, 3.3e-3};
  grid.origin = {-0.7, 0.1 + 0.2, 1.0 / 3.0}; // 0.1 + 0.2 != 0.3: non-representable on purpose
  return grid;
}

material::MaterialImage random_material(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto m = material::MaterialImage::empty(anisotropic_grid());
  for (std::size_t v = 0; v < m.inside.size(); ++v) {
    if (unit(rng) < 0.3)
      continue; // outside
    m.inside[v] = 1;
    m.youngs_modulus[v] = std::pow(10.0, 3.0 + 6.0 * unit(rng));
    m.poisson_ratio[v] = 0.49 * unit(rng);
    m.density[v] = 500.0 + 1500.0 * unit(rng);
    m.label[v] = static_cast<std::int32_t>(rng() % 3);
  }
  m.label_names = {"bone", "fat \"soft\"", "muscle\\weird\nname"};
  return m;
}

template <class T>
void expect_bytes_equal(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(T)), 0) << what;
}

void expect_grid_bit_equal(const geometry::VoxelGrid& a, const geometry::VoxelGrid& b) {
  EXPECT_EQ(a.dims, b.dims);
  EXPECT_EQ(std::memcmp(a.spacing.data(), b.spacing.data(), sizeof(double) * 3), 0)
      << a.spacing.transpose() << " vs " << b.spacing.transpose();
  EXPECT_EQ(std::memcmp(a.origin.data(), b.origin.data(), sizeof(double) * 3), 0)
      << a.origin.transpose() << " vs " << b.origin.transpose();
}

void expect_throws_naming(const std::filesystem::path& path, const std::string& fragment, auto&& read) {
  try {
    read(path);
    FAIL() << "no InputError for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(NrrdMaterial, RoundTripIsBitExact) {
  const unsigned seed = 20240611;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const auto dir = fresh_temp_dir();
  const auto original = random_material(seed);
  write_material_nrrd(original, dir / "material.nrrd");
  const auto back = read_material_nrrd(dir / "material.nrrd");
  expect_grid_bit_equal(original.grid, back.grid);
  expect_bytes_equal(original.youngs_modulus, back.youngs_modulus, "E");
  expect_bytes_equal(original.poisson_ratio, back.poisson_ratio, "nu");
  expect_bytes_equal(original.density, back.density, "rho");
  expect_bytes_equal(original.inside, back.inside, "inside");
  expect_bytes_equal(original.label, back.label, "label");
  EXPECT_EQ(original.label_names, back.label_names);
}

TEST(NrrdMaterial, DetachedHeaderRoundTrip) {
  const auto dir = fresh_temp_dir();
  const auto original = random_material(7);
  write_material_nrrd(original, dir / "material.nhdr");
  const auto back = read_material_nrrd(dir / "material.nhdr");
  expect_grid_bit_equal(original.grid, back.grid);
  expect_bytes_equal(original.youngs_modulus, back.youngs_modulus, "E");
}

TEST(NrrdMaterial, SpaceOriginIsFirstVoxelCentre) {
  const auto dir = fresh_temp_dir();
  write_material_nrrd(random_material(1), dir / "m.nrrd");
  // Read as a plain header: the first 4 KiB hold it (the data follows a blank line).
  std::ifstream in(dir / "m.nrrd", std::ios::binary);
  std::string header(4096, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<std::size_t>(in.gcount()));
  header = header.substr(0, header.find("\n\n"));
  EXPECT_NE(header.find("space origin: (-0.649999999"), std::string::npos) << header;
  EXPECT_NE(header.find("kinds: list space space space"), std::string::npos) << header;
}

TEST(NrrdMaterial, ScalarFileIsNotAMaterialImage) {
  const auto dir = fresh_temp_dir();
  const auto grid = anisotropic_grid();
  write_scalar_nrrd(grid, std::vector<double>(static_cast<std::size_t>(grid.voxel_count()), 1.0), dir / "s.nrrd");
  expect_throws_naming(dir / "s.nrrd", "4 axes", [](const auto& p) { return read_material_nrrd(p); });
}

TEST(NrrdMaterial, InvalidValuesAreRejected) {
  const auto dir = fresh_temp_dir();
  auto m = random_material(3);
  for (std::size_t v = 0; v < m.inside.size(); ++v)
    if (m.inside[v] != 0) {
      m.youngs_modulus[v] = -1.0;
      break;
    }
  write_material_nrrd(m, dir / "bad.nrrd");
  expect_throws_naming(dir / "bad.nrrd", "Young's modulus", [](const auto& p) { return read_material_nrrd(p); });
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
  expect_throws_naming(dir / "nope.nrrd", "does not exist", [](const auto& p) { return read_material_nrrd(p); });
  expect_throws_naming(dir / "nope.nrrd", "does not exist", [](const auto& p) { return read_scalar_nrrd(p); });
}

TEST(NrrdErrors, DirectoryIsNotAFile) {
  const auto dir = fresh_temp_dir();
  expect_throws_naming(dir, "not a regular file", [](const auto& p) { return read_scalar_nrrd(p); });
}

TEST(NrrdErrors, EmptyFileNamesPathAndTeemMessage) {
  const auto dir = fresh_temp_dir();
  write_file(dir / "empty.nrrd", "");
  expect_throws_naming(dir / "empty.nrrd", "cannot read", [](const auto& p) { return read_material_nrrd(p); });
}

TEST(NrrdErrors, GarbageFileNamesPath) {
  const auto dir = fresh_temp_dir();
  write_file(dir / "garbage.nrrd", std::string("\x89PNG\r\n\x1a\n garbage \x01\x02\x03", 20));
  expect_throws_naming(dir / "garbage.nrrd", "cannot read", [](const auto& p) { return read_material_nrrd(p); });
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

TEST(NrrdErrors, UnwritablePathNamesPath) {
  const auto dir = fresh_temp_dir();
  const auto path = dir / "no" / "such" / "dir" / "m.nrrd";
  try {
    write_material_nrrd(random_material(1), path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(NrrdErrors, MalformedLabelNames) {
  const auto dir = fresh_temp_dir();
  write_file(dir / "m.nrrd", "NRRD0004\ntype: double\ndimension: 4\nsizes: 5 1 1 1\n"
                             "framesim_label_names:=[1,2\nencoding: ascii\n\n1 0.3 1000 1 0\n");
  expect_throws_naming(dir / "m.nrrd", "framesim_label_names", [](const auto& p) { return read_material_nrrd(p); });
}

} // namespace
} // namespace framesim::io
