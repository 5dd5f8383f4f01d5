// Mesh voxelisation (ray crossings and generalised winding number) against exact volumes, each other, and rigid
// shifts; and the winding number itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/geometry/mesh_voxelizer.hpp"
#include "framesim/geometry/triangle_mesh.hpp"
#include "framesim/geometry/winding_number.hpp"
#include "geometry/mesh_test_shapes.hpp"
#include "support/mesh_measures.hpp"

namespace framesim::geometry {
namespace {

using framesim::testing::surface_area;
using framesim::testing::winding_numbers;
using testing::concatenate;
using testing::cube;
using testing::icosphere;
using testing::torus;
using testing::triangle_soup;

/// A 64³ grid of 1/64 m voxels around the origin (a power-of-two spacing, so centres are exact dyadics).
VoxelGrid unit_grid(int n = 64) {
  VoxelGrid g;
  g.dims = Eigen::Vector3i::Constant(n);
  g.spacing = Eigen::Vector3d::Constant(1.0 / n);
  g.origin = Eigen::Vector3d::Constant(-0.5);
  return g;
}

std::int64_t count(const std::vector<std::uint8_t>& mask) {
  std::int64_t n = 0;
  for (std::uint8_t x : mask)
    n += x;
  return n;
}

std::int64_t differences(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  EXPECT_EQ(a.size(), b.size());
  std::int64_t n = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    n += a[i] != b[i] ? 1 : 0;
  return n;
}

std::vector<std::uint8_t> voxelize(const TriangleMesh& m, const VoxelGrid& g, MeshVoxelizeMethod method,
                                   MeshVoxelizeReport* report = nullptr) {
  MeshVoxelizeOptions options;
  options.method = method;
  return voxelize_mesh(m, g, options, report);
}

/// Voxelised volume against the mesh's exact enclosed volume: a voxel is misclassified only when the surface
/// passes between its centre and ... its boundary, so |V_vox − V| <= area · max spacing / 2 (a loose bound; the
/// measured error is far smaller because errors of both signs cancel).
void expect_volume_close(const TriangleMesh& m, const VoxelGrid& g, const char* what) {
  MeshVoxelizeReport report;
  const auto mask = voxelize_mesh(m, g, {}, &report);
  EXPECT_EQ(report.method, MeshVoxelizeMethod::PARITY) << what;
  EXPECT_TRUE(report.signed_crossings) << what;
  EXPECT_EQ(report.inside_voxels, count(mask)) << what;
  const double v_vox = static_cast<double>(count(mask)) * g.voxel_volume();
  const double v = signed_volume(m);
  const double bound = surface_area(m) * g.spacing.maxCoeff() / 2.0;
  EXPECT_LE(std::abs(v_vox - v), bound) << what;
  // Measured (64³, h = 1/64): sphere r = 0.3 (19 voxels): 3.8e-4 relative, 0.5% of `bound`; torus with a tube
  // of radius 0.1 (6.4 voxels): −1.5% relative, 9.7% of `bound` (sampling the thin tube's cross-section by rows
  // of centres aliases; the analytic torus on the same grid is off by a similar amount, see the next test).
  EXPECT_LE(std::abs(v_vox - v), 0.15 * bound) << what << ": error " << v_vox - v << ", bound " << bound;
  std::printf("[ measure  ] %s: V = %.6g, V_vox − V = %.3g (%.2g relative, %.2g of the bound)\n", what, v, v_vox - v,
              (v_vox - v) / v, std::abs(v_vox - v) / bound);
}

TEST(MeshVoxelizer, SphereAndTorusVolumesWithinTheVoxelBoundaryTolerance) {
  const VoxelGrid g = unit_grid();
  expect_volume_close(icosphere(0.3, 4, {0.013, -0.007, 0.021}), g, "sphere");
  expect_volume_close(torus(0.28, 0.1, 96, 48, {0.011, 0.003, -0.017}), g, "torus");
}

TEST(MeshVoxelizer, TorusMaskMatchesTheAnalyticTorusExceptWithinTheChordError) {
  // The mesh is inscribed in the analytic torus: its surface lies within the chord sagitta of the analytic one,
  // (R + r)(1 − cos(π/nu)) + r(1 − cos(π/nv)) ≈ 4.1e-4 m here, so only centres that close may differ.
  const VoxelGrid g = unit_grid();
  const double major = 0.28;
  const double minor = 0.1;
  const Eigen::Vector3d centre(0.011, 0.003, -0.017);
  const auto mask = voxelize_mesh(torus(major, minor, 96, 48, centre), g);
  const double sagitta =
      (major + minor) * (1.0 - std::cos(std::numbers::pi / 96)) + minor * (1.0 - std::cos(std::numbers::pi / 48));
  std::int64_t analytic = 0;
  std::int64_t far_mismatches = 0;
  std::int64_t near_mismatches = 0;
  for (std::int64_t v = 0; v < g.voxel_count(); ++v) {
    const Eigen::Vector3d p = g.centre(v) - centre;
    const double distance = std::hypot(std::hypot(p.x(), p.y()) - major, p.z()) - minor; // signed, < 0 inside
    const bool inside = distance < 0.0;
    analytic += inside ? 1 : 0;
    if (inside != (mask[static_cast<std::size_t>(v)] != 0)) {
      ++(std::abs(distance) <= sagitta ? near_mismatches : far_mismatches);
    }
  }
  EXPECT_EQ(far_mismatches, 0);
  std::printf("[ measure  ] torus: %lld voxels (analytic torus %lld), %lld differ within the chord error\n",
              static_cast<long long>(count(mask)), static_cast<long long>(analytic),
              static_cast<long long>(near_mismatches));
}

TEST(MeshVoxelizer, AxisAlignedCubeCountsExactlyTheCentresInside) {
  const VoxelGrid g = unit_grid();
  // Faces between centres: centres x_i = −0.5 + (i + ½)/64 in [−0.21, 0.17] are i = 19 .. 42 (24 of them), etc.
  const TriangleMesh c = cube({-0.21, -0.3, -0.05}, {0.17, 0.1, 0.33});
  std::int64_t expected = 1;
  for (int k = 0; k < 3; ++k) {
    int n = 0;
    for (int i = 0; i < g.dims[k]; ++i) {
      const double x = g.origin[k] + (i + 0.5) * g.spacing[k];
      n += (x >= c.bounds().min()[k] && x <= c.bounds().max()[k]) ? 1 : 0;
    }
    expected *= n;
  }
  for (const auto method : {MeshVoxelizeMethod::PARITY, MeshVoxelizeMethod::WINDING_NUMBER}) {
    const auto mask = voxelize(c, g, method);
    EXPECT_EQ(count(mask), expected);
    for (std::int64_t v = 0; v < g.voxel_count(); ++v)
      if (mask[static_cast<std::size_t>(v)] != 0) {
        EXPECT_TRUE(c.bounds().contains(g.centre(v))) << v;
      }
  }
}

TEST(MeshVoxelizer, ParityAndWindingNumberAgreeOnClosedMeshes) {
  const VoxelGrid g = unit_grid();
  const Eigen::Affine3d rotation(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -2, 0.5).normalized()));
  const std::vector<std::pair<const char*, TriangleMesh>> meshes = {
      {"sphere", icosphere(0.3, 3, {0.013, -0.007, 0.021})},
      {"torus", torus(0.28, 0.1, 48, 24, {0.011, 0.003, -0.017})},
      {"rotated cube", transformed(cube({-0.2, -0.25, -0.15}, {0.21, 0.18, 0.2}), rotation)},
      // Faces exactly on voxel-centre planes (x = 0, y = 1/128 ...): rays graze edges and vertices.
      {"aligned cube", cube({-0.25 + 1.0 / 128, 1.0 / 128, -1.0 / 128}, {0.25 + 1.0 / 128, 0.25 + 1.0 / 128, 0.125})},
  };
  for (const auto& [name, mesh] : meshes) {
    MeshVoxelizeReport parity_report;
    MeshVoxelizeReport winding_report;
    const auto parity = voxelize(mesh, g, MeshVoxelizeMethod::PARITY, &parity_report);
    const auto winding = voxelize(mesh, g, MeshVoxelizeMethod::WINDING_NUMBER, &winding_report);
    EXPECT_EQ(parity_report.method, MeshVoxelizeMethod::PARITY);
    EXPECT_EQ(winding_report.method, MeshVoxelizeMethod::WINDING_NUMBER);
    EXPECT_GT(count(parity), 1000) << name;
    // Centres off the surface must agree. Only the aligned cube has centres ON the surface (on its faces), where
    // either answer is right: there every difference must be such a centre.
    std::int64_t off_surface_mismatches = 0;
    const Eigen::AlignedBox3d box = mesh.bounds();
    for (std::size_t v = 0; v < parity.size(); ++v) {
      if (parity[v] == winding[v])
        continue;
      const Eigen::Vector3d c = g.centre(static_cast<std::int64_t>(v));
      const double to_face = std::min((c - box.min()).cwiseAbs().minCoeff(), (c - box.max()).cwiseAbs().minCoeff());
      const bool on_surface = name == std::string("aligned cube") && box.contains(c) && to_face < 1e-12;
      if (!on_surface)
        ++off_surface_mismatches;
    }
    EXPECT_EQ(off_surface_mismatches, 0) << name << ": " << differences(parity, winding) << " differences";
  }
}

TEST(MeshVoxelizer, SoupOfDuplicatedVerticesIsWeldedAndVoxelisedAsTheCube) {
  const VoxelGrid g = unit_grid(32);
  const TriangleMesh c = cube({-0.21, -0.3, -0.05}, {0.17, 0.1, 0.33});
  MeshVoxelizeReport report;
  const auto soup_mask = voxelize_mesh(triangle_soup(c), g, {}, &report);
  EXPECT_EQ(report.merged_vertices, 36 - 8);
  EXPECT_TRUE(report.topology.oriented());
  EXPECT_EQ(report.method, MeshVoxelizeMethod::PARITY);
  EXPECT_EQ(differences(soup_mask, voxelize_mesh(c, g)), 0);
}

TEST(MeshVoxelizer, CubeWithAHoleUsesTheWindingNumberAndStaysClose) {
  const VoxelGrid g = unit_grid();
  const TriangleMesh full = cube({-0.21, -0.3, -0.05}, {0.17, 0.1, 0.33});
  TriangleMesh open = full;
  open.triangles.erase(open.triangles.begin() + 10, open.triangles.end()); // no +z face
  MeshVoxelizeReport report;
  const auto mask = voxelize_mesh(open, g, {}, &report);
  EXPECT_EQ(report.method, MeshVoxelizeMethod::WINDING_NUMBER);
  EXPECT_EQ(report.topology.boundary_edges, 4);
  EXPECT_EQ(report.summary(), "mesh has 4 boundary edges: generalised winding number");
  // Just below the missing face w is still above ½ except very near the hole's plane. Measured: 0 of the 14400
  // voxels differ from the closed cube on this grid (the top layer of centres is 0.0025 m below the hole); we
  // allow 2%.
  const auto reference = voxelize_mesh(full, g);
  const std::int64_t diff = differences(mask, reference);
  std::printf("[ measure  ] cube with a hole: %lld of %lld voxels differ from the closed cube\n",
              static_cast<long long>(diff), static_cast<long long>(count(reference)));
  EXPECT_LE(diff, count(reference) / 50);
}

TEST(MeshVoxelizer, OverlappingCubesGiveTheirUnion) {
  const VoxelGrid g = unit_grid();
  const TriangleMesh a = cube({-0.3, -0.2, -0.1}, {0.1, 0.2, 0.3});
  const TriangleMesh b = cube({-0.05, -0.11, 0.01}, {0.31, 0.13, 0.4});
  const auto ma = voxelize_mesh(a, g);
  const auto mb = voxelize_mesh(b, g);
  std::vector<std::uint8_t> either(ma.size());
  for (std::size_t v = 0; v < ma.size(); ++v)
    either[v] = (ma[v] | mb[v]);
  MeshVoxelizeReport report;
  const TriangleMesh both = concatenate(a, b);
  EXPECT_EQ(differences(voxelize_mesh(both, g, {}, &report), either), 0);
  EXPECT_TRUE(report.topology.closed()); // self-intersecting but closed: signed crossings count the overlap twice
  EXPECT_TRUE(report.signed_crossings);
  EXPECT_EQ(differences(voxelize(both, g, MeshVoxelizeMethod::WINDING_NUMBER), either), 0);
}

TEST(MeshVoxelizer, ReversedOrientationAndTranslationByWholeVoxels) {
  const VoxelGrid g = unit_grid();
  const TriangleMesh s = torus(0.25, 0.09, 64, 32, {0.011, 0.003, -0.017});
  const auto mask = voxelize_mesh(s, g);
  TriangleMesh reversed = s;
  for (auto& t : reversed.triangles)
    std::swap(t[1], t[2]);
  EXPECT_EQ(differences(voxelize_mesh(reversed, g), mask), 0);

  const Eigen::Vector3i shift(3, -2, 5);
  const TriangleMesh moved =
      transformed(s, Eigen::Affine3d(Eigen::Translation3d(shift.cast<double>().cwiseProduct(g.spacing))));
  for (const auto method : {MeshVoxelizeMethod::PARITY, MeshVoxelizeMethod::WINDING_NUMBER}) {
    const auto base = voxelize(s, g, method);
    const auto shifted = voxelize(moved, g, method);
    std::int64_t mismatches = 0;
    for (std::int64_t v = 0; v < g.voxel_count(); ++v) {
      const Eigen::Vector3i ijk = g.coords(v);
      const Eigen::Vector3i src = ijk - shift;
      const std::uint8_t expected = g.contains(src) ? base[static_cast<std::size_t>(g.index(src))] : 0;
      mismatches += shifted[static_cast<std::size_t>(v)] != expected ? 1 : 0;
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_EQ(count(shifted), count(base)); // the torus stays inside the grid
  }
}

TEST(MeshVoxelizer, EmptyAndFarAwayMeshesGiveEmptyMasks) {
  const VoxelGrid g = unit_grid(8);
  MeshVoxelizeReport report;
  EXPECT_EQ(count(voxelize_mesh(TriangleMesh{}, g, {}, &report)), 0);
  EXPECT_EQ(report.inside_voxels, 0);
  EXPECT_EQ(count(voxelize_mesh(icosphere(0.2, 2, {5.0, 0.0, 0.0}), g)), 0);
  EXPECT_EQ(count(voxelize(icosphere(0.2, 2, {5.0, 0.0, 0.0}), g, MeshVoxelizeMethod::WINDING_NUMBER)), 0);
  // A sphere containing the whole grid fills it.
  EXPECT_EQ(count(voxelize_mesh(icosphere(3.0, 2), g)), g.voxel_count());
}

TEST(WindingNumber, SolidAngleOfAnOctantAndClosedSphereValues) {
  // The triangle (e_x, e_y, e_z) covers one octant of the view from the origin: 4π/8.
  EXPECT_NEAR(solid_angle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, Eigen::Vector3d::Zero()), std::numbers::pi / 2, 1e-14);
  EXPECT_NEAR(solid_angle({1, 0, 0}, {0, 0, 1}, {0, 1, 0}, Eigen::Vector3d::Zero()), -std::numbers::pi / 2, 1e-14);
  const TriangleMesh s = icosphere(1.0, 2);
  EXPECT_NEAR(winding_number(s, {0.1, 0.2, -0.3}), 1.0, 1e-12);
  EXPECT_NEAR(winding_number(s, {0.9, 0.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(winding_number(s, {1.1, 0.3, 0.0}), 0.0, 1e-12);
  EXPECT_NEAR(winding_number(s, {10.0, -3.0, 2.0}), 0.0, 1e-12);
}

TEST(WindingNumber, HalfSphereGivesOneHalfAtItsCentre) {
  // Keep the triangles of the upper half (z of the centroid > 0): an open bowl seen from the centre covers 2π
  // exactly only in the limit of a flat rim; the icosphere's jagged rim is within 1% of it.
  const TriangleMesh s = icosphere(1.0, 4);
  TriangleMesh bowl;
  bowl.vertices = s.vertices;
  for (const auto& t : s.triangles) {
    const double z = s.vertices[static_cast<std::size_t>(t[0])].z() + s.vertices[static_cast<std::size_t>(t[1])].z() +
                     s.vertices[static_cast<std::size_t>(t[2])].z();
    if (z > 0.0)
      bowl.triangles.push_back(t);
  }
  EXPECT_NEAR(winding_number(bowl, Eigen::Vector3d::Zero()), 0.5, 0.01);
  // On the axis at height h the opening (a unit disc) subtends 2π(1 − |h|/√(1 + h²)): from above, w is 1 minus
  // that over 4π; from below, w is that over 4π (the bowl is seen through the disc).
  const double disc = 0.5 * (1.0 - 0.8 / std::sqrt(1.0 + 0.8 * 0.8));
  EXPECT_NEAR(winding_number(bowl, {0.0, 0.0, 0.8}), 1.0 - disc, 0.01);
  EXPECT_NEAR(winding_number(bowl, {0.0, 0.0, -0.8}), disc, 0.01);
}

TEST(WindingNumber, TreeMatchesTheExactSumAndBatchMatchesSingle) {
  const TriangleMesh t = torus(1.0, 0.35, 80, 40);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> coord(-1.6, 1.6);
  std::vector<Eigen::Vector3d> points(400);
  for (auto& p : points)
    p = {coord(rng), coord(rng), 0.5 * coord(rng)};
  const std::vector<double> exact = winding_numbers(t, points);
  for (const auto& [beta, tolerance] : {std::pair{2.0, 0.03}, std::pair{3.0, 0.01}}) {
    const WindingNumberTree tree(t, beta);
    const std::vector<double> fast = tree.evaluate(points);
    double worst = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      worst = std::max(worst, std::abs(fast[i] - exact[i]));
      EXPECT_EQ(fast[i], tree(points[i]));
    }
    // Measured worst error of the second-order expansion over these 400 points (seed 12345): 0.022 for β = 2,
    // 0.0074 for β = 3 (0.0029 for β = 4); the error concentrates where a cluster is just beyond β radii.
    EXPECT_LT(worst, tolerance) << "beta " << beta;
    std::printf("[ measure  ] winding number tree, beta %g: worst |fast − exact| = %.2g over %zu points\n", beta, worst,
                points.size());
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(exact[i], winding_number(t, points[i])); // same summation order
    EXPECT_LT(std::abs(exact[i] - std::round(exact[i])), 1e-9) << "closed mesh: integer winding numbers";
  }
}

} // namespace
} // namespace framesim::geometry
