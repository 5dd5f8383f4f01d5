// h-convergence of the reference FEM on the homogeneous cantilever against Timoshenko beam theory: free length
// L = 2 m behind a clamped voxel layer, section 0.4 × 0.4 m, E = 1e6 Pa, ν = 0, end shear P = 1 N as a uniform
// traction on the x = L face. δ = P L³ / (3 E I) + P L / (κ G A), κ = 10 (1 + ν) / (12 + 11 ν) (Cowper).
// The mesh is refined by splitting every voxel (model.subdivision) so the clamp stays in place.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "fem/fem_cantilever.hpp"

namespace framesim {
namespace {

TEST(FemCantilever, ConvergesToTimoshenkoUnderRefinement) {
  // Voxel 0.1 m: 21 × 4 × 4 voxels; s = 1, 2: 336 and 2688 elements.
  std::vector<double> errors;
  for (int s : {1, 2}) {
    const testing::CantileverResult r = testing::solve_fem_cantilever(0.1, s, 0.0);
    errors.push_back(r.tip_deflection / r.timoshenko - 1.0);
    std::cout << fmt::format("voxel 0.1, subdivision {}: {} DOFs, tip {:.6e} m, Timoshenko {:.6e} m, error {:+.3f}%\n",
                             s, r.dofs, r.tip_deflection, r.timoshenko, 100.0 * errors.back());
  }
  // The quadratic element does not lock: already within 1% on 4 elements through the depth, within 0.5% on 8.
  EXPECT_LT(std::abs(errors[0]), 0.01);
  EXPECT_LT(std::abs(errors[1]), 0.005);
}

} // namespace
} // namespace framesim
