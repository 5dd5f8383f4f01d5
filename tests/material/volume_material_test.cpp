#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/io/nrrd.hpp"
#include "framesim/material/volume_material.hpp"
#include "support/paths.hpp"

namespace framesim::material {
namespace {

using framesim::testing::fresh_temp_dir;
using framesim::testing::source_dir;

constexpr int AIR = 0;
constexpr int MEAT = 1;
constexpr int FAT = 2;
constexpr int BONE = 3;

/// The steak of examples/assets/steak_labels.* (see scripts/make_assets_volume.py): 0 air, 1 meat, 2 fat, 3 bone
/// on 84 x 44 x 14 voxels of 2.5 mm centred on the origin. Deterministic; the asset test checks both agree.
io::ScalarImage steak_labels() {
  io::ScalarImage image;
  image.grid.dims = {84, 44, 14};
  image.grid.spacing = Eigen::Vector3d::Constant(0.0025);
  image.grid.origin = -0.5 * image.grid.dims.cast<double>().cwiseProduct(image.grid.spacing);
  image.values.assign(static_cast<std::size_t>(image.grid.voxel_count()), AIR);
  for (std::int64_t v = 0; v < image.grid.voxel_count(); ++v) {
    const Eigen::Vector3i s = image.grid.coords(v) - Eigen::Vector3i(2, 2, 1); // slab coordinates
    if ((s.array() < 0).any() || (s.array() >= Eigen::Array3i(80, 40, 12)).any())
      continue;
    int label = s.y() >= 36 ? FAT : MEAT;
    const bool crossbar = s.x() >= 20 && s.x() < 60 && s.y() >= 24 && s.y() < 28;
    const bool stem = s.x() >= 38 && s.x() < 42 && s.y() >= 6 && s.y() < 24;
    if (crossbar || stem)
      label = BONE;
    image.values[static_cast<std::size_t>(v)] = label;
  }
  return image;
}

std::vector<Material> steak_materials() {
  return {{"meat", 60e3, 0.45, 1060.0}, {"fat", 20e3, 0.48, 920.0}, {"bone", 10e9, 0.3, 1900.0}};
}

std::vector<LabelMaterial> steak_table() {
  return {{AIR, LabelMaterial::OUTSIDE}, {MEAT, 0}, {FAT, 1}, {BONE, 2}};
}

io::ScalarImage small_image(std::vector<double> values) {
  io::ScalarImage image;
  image.grid.dims = {3, 2, 2};
  image.grid.spacing = {0.1, 0.2, 0.3};
  image.grid.origin = {1.0, 2.0, 3.0};
  image.values = std::move(values);
  return image;
}

void expect_input_error(const std::string& fragment, auto&& build) {
  try {
    (void)build();
    FAIL() << "no InputError (expected one containing \"" << fragment << "\")";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

/// Every array of `m` has one entry per voxel and inside / outside voxels follow MaterialImage's convention.
void expect_consistent(const MaterialImage& m) {
  const auto n = static_cast<std::size_t>(m.grid.voxel_count());
  ASSERT_EQ(m.youngs_modulus.size(), n);
  ASSERT_EQ(m.poisson_ratio.size(), n);
  ASSERT_EQ(m.density.size(), n);
  ASSERT_EQ(m.inside.size(), n);
  ASSERT_EQ(m.label.size(), n);
  for (std::size_t v = 0; v < n; ++v) {
    if (m.inside[v] != 0) {
      ASSERT_GT(m.youngs_modulus[v], 0.0) << v;
      ASSERT_GE(m.poisson_ratio[v], 0.0) << v;
      ASSERT_LT(m.poisson_ratio[v], 0.5) << v;
      ASSERT_GT(m.density[v], 0.0) << v;
      ASSERT_GE(m.label[v], 0) << v;
      ASSERT_LT(static_cast<std::size_t>(m.label[v]), m.label_names.size()) << v;
    } else {
      ASSERT_EQ(m.youngs_modulus[v], 0.0) << v;
      ASSERT_EQ(m.poisson_ratio[v], 0.0) << v;
      ASSERT_EQ(m.density[v], 0.0) << v;
      ASSERT_EQ(m.label[v], -1) << v;
    }
  }
}

// ---------------------------------------------------------------------------------------------- labels

TEST(VolumeMaterialLabels, MapsLabelsToMaterials) {
  const auto materials = steak_materials();
  const std::vector<LabelMaterial> table = {{1, 0}, {2, 1}, {5, 2}, {9, LabelMaterial::OUTSIDE}};
  const auto image = small_image({0, 1, 2, 5, 9, 1, 1, 2, 0, 0, 5, 1});
  const auto m = material_from_labels(image, table, materials, "test");
  expect_consistent(m);
  EXPECT_EQ(m.grid.dims, image.grid.dims);
  EXPECT_EQ(m.grid.origin, image.grid.origin);
  EXPECT_EQ(m.grid.spacing, image.grid.spacing);
  EXPECT_EQ(m.label_names, (std::vector<std::string>{"meat", "fat", "bone"}));
  EXPECT_EQ(m.label, (std::vector<std::int32_t>{-1, 0, 1, 2, -1, 0, 0, 1, -1, -1, 2, 0}));
  EXPECT_EQ(m.inside_count(), 8);
  EXPECT_EQ(m.youngs_modulus[3], 10e9);
  EXPECT_EQ(m.poisson_ratio[2], 0.48);
  EXPECT_EQ(m.density[1], 1060.0);
}

TEST(VolumeMaterialLabels, LabelZeroIsInsideWhenTheTableMapsIt) {
  const auto materials = steak_materials();
  const std::vector<LabelMaterial> table = {{0, 1}, {1, LabelMaterial::OUTSIDE}};
  const auto m = material_from_labels(small_image({0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1}), table, materials, "test");
  expect_consistent(m);
  EXPECT_EQ(m.inside_count(), 6);
  EXPECT_EQ(m.label[0], 1);
  EXPECT_EQ(m.label[1], -1);
}

TEST(VolumeMaterialLabels, UnknownLabelsAreNamedWithTheirVoxelCounts) {
  const auto materials = steak_materials();
  const std::vector<LabelMaterial> table = {{1, 0}};
  expect_input_error("steak.nrrd (/material_image/labels): labels -4 (1 voxel), 7 (3 voxels), 9 (2 voxels) are not "
                     "in the label table",
                     [&] {
                       return material_from_labels(small_image({0, 1, 7, 7, 9, 1, 7, -4, 9, 0, 1, 1}), table, materials,
                                                   "steak.nrrd (/material_image/labels)");
                     });
  expect_input_error("label 7 (1 voxel) is not in the label table", [&] {
    return material_from_labels(small_image({0, 1, 7, 1, 1, 1, 1, 1, 1, 0, 1, 1}), table, materials, "test");
  });
}

TEST(VolumeMaterialLabels, NonIntegralOrNonFiniteLabelsAreErrors) {
  const auto materials = steak_materials();
  const auto table = steak_table();
  expect_input_error("test: voxel (1, 1, 0): label values must be integers, got 1.5", [&] {
    return material_from_labels(small_image({0, 1, 1, 1, 1.5, 1, 1, 1, 1, 1, 1, 1}), table, materials, "test");
  });
  expect_input_error("voxel (2, 1, 1): label values must be integers, got nan", [&] {
    return material_from_labels(
        small_image({0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, std::numeric_limits<double>::quiet_NaN()}), table, materials,
        "test");
  });
}

TEST(VolumeMaterialLabels, ImageWithoutInsideVoxelsIsAnError) {
  const auto materials = steak_materials();
  expect_input_error("test: no voxel is inside", [&] {
    return material_from_labels(small_image(std::vector<double>(12, 0.0)), steak_table(), materials, "test");
  });
}

TEST(VolumeMaterialLabels, BadTablesAndMaterialsAreErrors) {
  const auto materials = steak_materials();
  const auto image = small_image(std::vector<double>(12, 1.0));
  expect_input_error("test: label 1 appears more than once", [&] {
    const std::vector<LabelMaterial> table = {{1, 0}, {1, 1}};
    return material_from_labels(image, table, materials, "test");
  });
  expect_input_error("test: label 1 refers to material 3, but there are 3 materials", [&] {
    const std::vector<LabelMaterial> table = {{1, 3}};
    return material_from_labels(image, table, materials, "test");
  });
  expect_input_error("test: label 1 refers to material -2", [&] {
    const std::vector<LabelMaterial> table = {{1, -2}};
    return material_from_labels(image, table, materials, "test");
  });
  auto bad = materials;
  bad[1].poisson_ratio = 0.5;
  expect_input_error("test: material 1 (\"fat\"): Poisson ratio must be in [0, 0.5), got 0.5", [&] {
    const std::vector<LabelMaterial> table = {{1, 1}};
    return material_from_labels(image, table, bad, "test");
  });
  // An unused invalid material is not an error.
  const std::vector<LabelMaterial> table = {{1, 0}};
  EXPECT_EQ(material_from_labels(image, table, bad, "test").inside_count(), 12);
}

TEST(VolumeMaterialLabels, NrrdLabelImageRoundTrip) {
  const auto steak = steak_labels();
  std::vector<std::int32_t> labels(steak.values.begin(), steak.values.end());
  const auto dir = fresh_temp_dir();
  io::write_scalar_nrrd(steak.grid, std::span<const std::int32_t>(labels), dir / "steak.nrrd");
  const auto image = io::read_scalar_nrrd(dir / "steak.nrrd");
  const auto m = material_from_labels(image, steak_table(), steak_materials(), "steak.nrrd");
  expect_consistent(m);
  EXPECT_EQ(std::memcmp(m.grid.origin.data(), steak.grid.origin.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(std::memcmp(m.grid.spacing.data(), steak.grid.spacing.data(), sizeof(double) * 3), 0);
  for (std::size_t v = 0; v < labels.size(); ++v)
    ASSERT_EQ(m.label[v], labels[v] - 1) << v; // label value l maps to material l - 1, air to -1
}

TEST(VolumeMaterialLabels, SteakAssetsMatchTheGenerator) {
  const auto steak = steak_labels();
  for (const char* name : {"steak_labels.nrrd", "steak_labels.mhd"}) {
    SCOPED_TRACE(name);
    const auto path = source_dir() / "examples" / "assets" / name;
    const auto image = std::string(name).ends_with(".nrrd") ? io::read_scalar_nrrd(path) : io::read_metaimage(path);
    EXPECT_EQ(image.grid.dims, steak.grid.dims);
    EXPECT_LT((image.grid.origin - steak.grid.origin).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_EQ(image.grid.spacing, steak.grid.spacing);
    EXPECT_EQ(image.values, steak.values);
    const auto m = material_from_labels(image, steak_table(), steak_materials(), path.string());
    EXPECT_EQ(m.inside_count(), 80 * 40 * 12);
  }
}

// ---------------------------------------------------------------------------------------------- fields

TEST(VolumeMaterialFields, InsideWhereYoungsModulusIsPositive) {
  const auto E = small_image({0, 1e5, 2e5, 0, 3e5, 4e5, 0, 0, 5e5, 6e5, 7e5, 8e5});
  const auto nu = small_image({0.9, 0.1, 0.2, -1, 0.3, 0.4, 0.5, 0.5, 0.45, 0.0, 0.1, 0.2});
  const auto rho = small_image({0, 1000, 1100, 0, 1200, 1300, 0, -5, 1400, 1500, 1600, 1700});
  const auto m = material_from_fields(E, &nu, &rho, 0.3, 1000.0, "fields");
  expect_consistent(m);
  EXPECT_EQ(m.inside_count(), 8);
  EXPECT_EQ(m.label_names, std::vector<std::string>{"volume"});
  for (std::size_t v = 0; v < 12; ++v) {
    if (E.values[v] == 0.0)
      continue;
    EXPECT_EQ(m.label[v], 0);
    EXPECT_EQ(m.youngs_modulus[v], E.values[v]);
    EXPECT_EQ(m.poisson_ratio[v], nu.values[v]);
    EXPECT_EQ(m.density[v], rho.values[v]);
  }
}

TEST(VolumeMaterialFields, DefaultsFillMissingImages) {
  const auto E = small_image({0, 1e5, 2e5, 0, 3e5, 4e5, 0, 0, 5e5, 6e5, 7e5, 8e5});
  const auto m = material_from_fields(E, nullptr, nullptr, 0.3, 1000.0, "fields");
  expect_consistent(m);
  EXPECT_EQ(m.poisson_ratio[1], 0.3);
  EXPECT_EQ(m.density[11], 1000.0);
  expect_input_error("fields: the Poisson ratio must be in [0, 0.5), got 0.5",
                     [&] { return material_from_fields(E, nullptr, nullptr, 0.5, 1000.0, "fields"); });
  expect_input_error("fields: the density must be > 0 and at most 1e+10 kg/m^3, got 0",
                     [&] { return material_from_fields(E, nullptr, nullptr, 0.3, 0.0, "fields"); });
}

TEST(VolumeMaterialFields, BadValuesNameTheVoxel) {
  auto E = small_image(std::vector<double>(12, 1e5));
  E.values[5] = -1.0;
  expect_input_error(
      "fields: voxel (2, 1, 0): Young's modulus must be 0 (outside) or > 0 and at most 1e+20 Pa, got -1 Pa",
      [&] { return material_from_fields(E, nullptr, nullptr, 0.3, 1000.0, "fields"); });
  E.values[5] = std::numeric_limits<double>::quiet_NaN();
  expect_input_error("voxel (2, 1, 0): Young's modulus must be 0 (outside) or > 0 and at most 1e+20 Pa, got nan",
                     [&] { return material_from_fields(E, nullptr, nullptr, 0.3, 1000.0, "fields"); });
  E.values[5] = 1e5;
  auto nu = small_image(std::vector<double>(12, 0.3));
  nu.values[7] = 0.5;
  expect_input_error("fields: voxel (1, 0, 1): Poisson ratio must be in [0, 0.5) inside, got 0.5",
                     [&] { return material_from_fields(E, &nu, nullptr, 0.3, 1000.0, "fields"); });
  auto rho = small_image(std::vector<double>(12, 1000.0));
  rho.values[11] = 0.0;
  expect_input_error("fields: voxel (2, 1, 1): density must be > 0 and at most 1e+10 kg/m^3 inside, got 0 kg/m^3",
                     [&] { return material_from_fields(E, nullptr, &rho, 0.3, 1000.0, "fields"); });
  expect_input_error("fields: no voxel is inside", [&] {
    return material_from_fields(small_image(std::vector<double>(12, 0.0)), nullptr, nullptr, 0.3, 1000.0, "fields");
  });
}

TEST(VolumeMaterialFields, ImagesMustShareOneGrid) {
  const auto E = small_image(std::vector<double>(12, 1e5));
  auto nu = small_image(std::vector<double>(12, 0.3));
  nu.grid.origin.x() = 1.5;
  expect_input_error("fields: the Poisson ratio image's grid (dims 3 2 2, spacing 0.1 0.2 0.3 m, origin 1.5 2 3 m) "
                     "differs from the Young's modulus image's grid",
                     [&] { return material_from_fields(E, &nu, nullptr, 0.3, 1000.0, "fields"); });
  io::ScalarImage rho;
  rho.grid = E.grid;
  rho.grid.dims = {2, 3, 2};
  rho.values.assign(12, 1000.0);
  expect_input_error("the density image's grid (dims 2 3 2",
                     [&] { return material_from_fields(E, nullptr, &rho, 0.3, 1000.0, "fields"); });
  // Rounding differences far below the voxel size are accepted.
  nu.grid.origin.x() = std::nextafter(E.grid.origin.x(), 2.0);
  EXPECT_EQ(material_from_fields(E, &nu, nullptr, 0.3, 1000.0, "fields").inside_count(), 12);
}

TEST(VolumeMaterialFields, FromMetaImageFiles) {
  const auto E = small_image({0, 1e5, 2e5, 0, 3e5, 4e5, 0, 0, 5e5, 6e5, 7e5, 8e5});
  const auto dir = fresh_temp_dir();
  io::write_metaimage(E.grid, E.values, dir / "E.mhd");
  io::write_metaimage(E.grid, std::vector<double>(12, 0.25), dir / "nu.mha");
  const auto E_back = io::read_metaimage(dir / "E.mhd");
  const auto nu_back = io::read_metaimage(dir / "nu.mha");
  const auto m = material_from_fields(E_back, &nu_back, nullptr, 0.3, 1000.0, "E.mhd");
  expect_consistent(m);
  EXPECT_EQ(m.inside_count(), 8);
  EXPECT_EQ(m.poisson_ratio[1], 0.25);
  EXPECT_EQ(m.youngs_modulus, E.values);
}

} // namespace
} // namespace framesim::material
