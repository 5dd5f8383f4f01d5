#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/vti_writer.hpp"
#include "python_vtk.hpp"
#include "support/paths.hpp"

namespace framesim::io {
namespace {

using framesim::testing::fresh_temp_dir;

TEST(VtiWriter, VtkReadsGridAndAllArrayTypes) {
  if (!framesim::testing::python_vtk_available())
    GTEST_SKIP() << FRAMESIM_PYTHON << " cannot import vtk (python3-vtk9)";
  geometry::VoxelGrid grid;
  grid.dims = {4, 3, 2};
  grid.spacing = {0.1, 0.25, 1.0 / 3.0};
  grid.origin = {-1.5, 0.1 + 0.2, 2e-3};
  const auto n = static_cast<std::size_t>(grid.voxel_count());
  std::vector<double> e(n);
  std::vector<float> f(n);
  std::vector<std::int32_t> label(n);
  std::vector<std::uint8_t> inside(n);
  std::vector<double> vec(3 * n);
  for (std::size_t v = 0; v < n; ++v) {
    e[v] = 1e3 * static_cast<double>(v) + 1.0 / 7.0;
    f[v] = 0.5f * static_cast<float>(v) + 0.1f;
    label[v] = static_cast<std::int32_t>(v) - 10;
    inside[v] = static_cast<std::uint8_t>(v % 2);
    for (int c = 0; c < 3; ++c)
      vec[3 * v + static_cast<std::size_t>(c)] = static_cast<double>(v) + 0.1 * c;
  }
  const std::vector<DataArray> arrays = {
      DataArray::scalars<double>("E [Pa] <&\"'>", e),       DataArray::scalars<float>("float", f),
      DataArray::scalars<std::int32_t>("label", label),     DataArray::scalars<std::uint8_t>("inside", inside),
      DataArray{"vector", std::span<const double>(vec), 3},
  };
  const auto dir = fresh_temp_dir();
  write_vti(grid, arrays, dir / "grid.vti");
  const auto dump = framesim::testing::vtk_dump(dir, dir / "grid.vti");

  EXPECT_EQ(dump.dimensions, (std::vector<int>{5, 4, 3})); // corners: dims + 1 points
  EXPECT_EQ(dump.spacing, (std::vector<double>{grid.spacing.x(), grid.spacing.y(), grid.spacing.z()}));
  EXPECT_EQ(dump.origin, (std::vector<double>{grid.origin.x(), grid.origin.y(), grid.origin.z()}));
  EXPECT_EQ(dump.active_scalars, "E [Pa] <&\"'>");
  ASSERT_EQ(dump.arrays.size(), 5u);
  const std::vector<std::string> types = {"double", "float", "int", "unsigned_char", "double"};
  for (std::size_t a = 0; a < arrays.size(); ++a) {
    SCOPED_TRACE(arrays[a].name);
    EXPECT_EQ(dump.arrays[a].name, arrays[a].name);
    EXPECT_EQ(dump.arrays[a].components, arrays[a].components);
    EXPECT_EQ(dump.arrays[a].tuples, static_cast<long>(n));
    EXPECT_EQ(dump.arrays[a].type, types[a]);
  }
  EXPECT_EQ(dump.arrays[0].values, e);
  EXPECT_EQ(dump.arrays[1].values, std::vector<double>(f.begin(), f.end()));
  EXPECT_EQ(dump.arrays[2].values, std::vector<double>(label.begin(), label.end()));
  EXPECT_EQ(dump.arrays[3].values, std::vector<double>(inside.begin(), inside.end()));
  EXPECT_EQ(dump.arrays[4].values, vec);
}

TEST(VtiWriter, VtkReadsZlibCompressedArraysOfAnyBlockCount) {
  if (!framesim::testing::python_vtk_available())
    GTEST_SKIP() << FRAMESIM_PYTHON << " cannot import vtk (python3-vtk9)";
  // 64 × 64 × 32 doubles are exactly one block (1 MiB, no partial block); × 40 they are one full block and a
  // partial one; the bytes one partial block.
  for (const int nz : {32, 40}) {
    SCOPED_TRACE(::testing::Message() << "nz " << nz);
    geometry::VoxelGrid grid;
    grid.dims = {64, 64, nz};
    grid.spacing = {0.01, 0.01, 0.02};
    const auto n = static_cast<std::size_t>(grid.voxel_count());
    std::vector<double> smooth(n);
    std::vector<std::uint8_t> inside(n);
    for (std::size_t v = 0; v < n; ++v) {
      // A frame's weight: zero outside its support (most voxels), smooth inside.
      smooth[v] = v % 4096 < 1024 ? std::sin(1e-3 * static_cast<double>(v % 4096)) : 0.0;
      inside[v] = static_cast<std::uint8_t>(v % 3 == 0);
    }
    const std::vector<DataArray> arrays = {DataArray::scalars<double>("smooth", smooth),
                                           DataArray::scalars<std::uint8_t>("inside", inside)};
    const auto dir = fresh_temp_dir();
    write_vti(grid, arrays, dir / "raw.vti");
    write_vti(grid, arrays, dir / "zlib.vti", VtkCompression::ZLIB);
    EXPECT_LT(std::filesystem::file_size(dir / "zlib.vti"), std::filesystem::file_size(dir / "raw.vti") / 2);
    const auto dump = framesim::testing::vtk_dump(dir, dir / "zlib.vti");
    ASSERT_EQ(dump.arrays.size(), 2u);
    EXPECT_EQ(dump.arrays[0].values, smooth);
    EXPECT_EQ(dump.arrays[1].values, std::vector<double>(inside.begin(), inside.end()));
  }
}

TEST(VtiWriter, NoArraysIsStillValid) {
  if (!framesim::testing::python_vtk_available())
    GTEST_SKIP() << FRAMESIM_PYTHON << " cannot import vtk (python3-vtk9)";
  geometry::VoxelGrid grid;
  grid.dims = {1, 1, 1};
  const auto dir = fresh_temp_dir();
  write_vti(grid, {}, dir / "empty.vti");
  const auto dump = framesim::testing::vtk_dump(dir, dir / "empty.vti");
  EXPECT_EQ(dump.dimensions, (std::vector<int>{2, 2, 2}));
  EXPECT_TRUE(dump.arrays.empty());
}

TEST(VtiWriter, WrongArraySizeIsAProgrammerError) {
  geometry::VoxelGrid grid;
  grid.dims = {2, 2, 2};
  const std::vector<double> too_short(7);
  const std::vector<DataArray> arrays = {DataArray::scalars<double>("x", too_short)};
  EXPECT_THROW(write_vti(grid, arrays, fresh_temp_dir() / "x.vti"), InternalError);
}

TEST(VtiWriter, UnwritablePathThrowsInputErrorNamingIt) {
  geometry::VoxelGrid grid;
  grid.dims = {1, 1, 1};
  const auto path = fresh_temp_dir() / "missing_dir" / "x.vti";
  try {
    write_vti(grid, {}, path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace framesim::io
