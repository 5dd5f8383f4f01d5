#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "distance/material_blocks.hpp"
#include "framesim/core/error.hpp"
#include "framesim/distance/metric.hpp"

namespace framesim::distance {
namespace {

using framesim::testing::grid_of;
using framesim::testing::material_of;

material::MaterialImage three_voxels() {
  // Voxel 0: E = 2e6 (the stiffest), voxel 1: outside, voxel 2: E = 5e5.
  return material_of(grid_of({3, 1, 1}), [](const Eigen::Vector3i& c) {
    return c.x() == 0 ? 2e6 : c.x() == 1 ? 0.0 : 5e5;
  });
}

TEST(DistanceMetric, EuclideanIsOneInsideZeroOutside) {
  const Slowness s = slowness(three_voxels(), Metric::EUCLIDEAN);
  EXPECT_EQ(s.values, (std::vector<double>{1.0, 0.0, 1.0}));
  EXPECT_EQ(s.reference_modulus, 0.0);
}

TEST(DistanceMetric, ComplianceIsReferenceOverE) {
  const Slowness s = slowness(three_voxels(), Metric::COMPLIANCE);
  EXPECT_EQ(s.reference_modulus, 2e6);
  EXPECT_EQ(s.values, (std::vector<double>{1.0, 0.0, 4.0}));
}

TEST(DistanceMetric, ComplianceRejectsNonPositiveOrNonFiniteE) {
  for (const double bad :
       {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    material::MaterialImage m = three_voxels();
    m.youngs_modulus[2] = bad;
    try {
      (void)slowness(m, Metric::COMPLIANCE);
      FAIL() << "no InputError for E = " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("voxel 2"), std::string::npos) << e.what();
    }
    // The Euclidean metric does not look at E.
    EXPECT_NO_THROW((void)slowness(m, Metric::EUCLIDEAN));
  }
}

} // namespace
} // namespace framesim::distance
