#pragma once
/// Helpers of the NRRD tests (tests/io/nrrd_test.cpp, tests/material/material_nrrd_test.cpp): a grid whose
/// origin and spacing are not representable exactly, bitwise comparisons, and the InputError check.
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/geometry/voxel_grid.hpp"

namespace framesim::testing {

inline geometry::VoxelGrid anisotropic_grid() {
  geometry::VoxelGrid grid;
  grid.dims = {7, 5, 3};
  grid.spacing = {0.1, 0.0123456789, 3.3e-3};
  grid.origin = {-0.7, 0.1 + 0.2, 1.0 / 3.0}; // 0.1 + 0.2 != 0.3: non-representable on purpose
  return grid;
}

template <class T>
void expect_bytes_equal(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(T)), 0) << what;
}

inline void expect_grid_bit_equal(const geometry::VoxelGrid& a, const geometry::VoxelGrid& b) {
  EXPECT_EQ(a.dims, b.dims);
  EXPECT_EQ(std::memcmp(a.spacing.data(), b.spacing.data(), sizeof(double) * 3), 0)
      << a.spacing.transpose() << " vs " << b.spacing.transpose();
  EXPECT_EQ(std::memcmp(a.origin.data(), b.origin.data(), sizeof(double) * 3), 0)
      << a.origin.transpose() << " vs " << b.origin.transpose();
}

inline void expect_throws_naming(const std::filesystem::path& path, const std::string& fragment, auto&& read) {
  try {
    read(path);
    FAIL() << "no InputError for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

} // namespace framesim::testing
