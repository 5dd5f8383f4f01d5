#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/nrrd.hpp"
#include "framesim/material/material_nrrd.hpp"
#include "io/nrrd_test_util.hpp"
#include "support/paths.hpp"

namespace framesim::material {
namespace {

MaterialImage random_material(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto m = MaterialImage::empty(testing::anisotropic_grid());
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

TEST(NrrdMaterial, RoundTripIsBitExact) {
  const unsigned seed = 20240611;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const auto dir = testing::fresh_temp_dir();
  const auto original = random_material(seed);
  write_material_nrrd(original, dir / "material.nrrd");
  const auto back = read_material_nrrd(dir / "material.nrrd");
  testing::expect_grid_bit_equal(original.grid, back.grid);
  testing::expect_bytes_equal(original.youngs_modulus, back.youngs_modulus, "E");
  testing::expect_bytes_equal(original.poisson_ratio, back.poisson_ratio, "nu");
  testing::expect_bytes_equal(original.density, back.density, "rho");
  testing::expect_bytes_equal(original.inside, back.inside, "inside");
  testing::expect_bytes_equal(original.label, back.label, "label");
  EXPECT_EQ(original.label_names, back.label_names);
}

TEST(NrrdMaterial, DetachedHeaderRoundTrip) {
  const auto dir = testing::fresh_temp_dir();
  const auto original = random_material(7);
  write_material_nrrd(original, dir / "material.nhdr");
  const auto back = read_material_nrrd(dir / "material.nhdr");
  testing::expect_grid_bit_equal(original.grid, back.grid);
  testing::expect_bytes_equal(original.youngs_modulus, back.youngs_modulus, "E");
}

TEST(NrrdMaterial, SpaceOriginIsFirstVoxelCentre) {
  const auto dir = testing::fresh_temp_dir();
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
  const auto dir = testing::fresh_temp_dir();
  const auto grid = testing::anisotropic_grid();
  io::write_scalar_nrrd(grid, std::vector<double>(static_cast<std::size_t>(grid.voxel_count()), 1.0), dir / "s.nrrd");
  testing::expect_throws_naming(dir / "s.nrrd", "4 axes", [](const auto& p) { return read_material_nrrd(p); });
}

TEST(NrrdMaterial, InvalidValuesAreRejected) {
  const auto dir = testing::fresh_temp_dir();
  auto m = random_material(3);
  for (std::size_t v = 0; v < m.inside.size(); ++v)
    if (m.inside[v] != 0) {
      m.youngs_modulus[v] = -1.0;
      break;
    }
  write_material_nrrd(m, dir / "bad.nrrd");
  testing::expect_throws_naming(dir / "bad.nrrd", "Young's modulus",
                                [](const auto& p) { return read_material_nrrd(p); });
}

TEST(NrrdMaterial, UnwritablePathNamesPath) {
  const auto dir = testing::fresh_temp_dir();
  const auto path = dir / "no" / "such" / "dir" / "m.nrrd";
  try {
    write_material_nrrd(random_material(1), path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(NrrdMaterial, MalformedLabelNames) {
  const auto dir = testing::fresh_temp_dir();
  testing::write_file(dir / "m.nrrd", "NRRD0004\ntype: double\ndimension: 4\nsizes: 5 1 1 1\n"
                                      "framesim_label_names:=[1,2\nencoding: ascii\n\n1 0.3 1000 1 0\n");
  testing::expect_throws_naming(dir / "m.nrrd", "framesim_label_names",
                                [](const auto& p) { return read_material_nrrd(p); });
}

} // namespace
} // namespace framesim::material
