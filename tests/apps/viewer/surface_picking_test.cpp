// pick_surface / interpolate / nearest_vertex on the closed unit cube [0,1]³ made of 12 triangles.
#include <gtest/gtest.h>

#include <vector>

#include "core/surface_picking.hpp"

namespace framesim::viewer {
namespace {

using Triangle = std::array<std::int32_t, 3>;

struct Mesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Triangle> triangles;
};

/// The unit cube: vertex i has coordinates (bit 0, bit 1, bit 2) of i; two triangles per face, mixed orientation
/// on purpose (picking must not care which way a triangle faces).
Mesh unit_cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

OrbitCamera::Ray ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  return {origin, direction.normalized()};
}

void expect_consistent(const SurfaceHit& hit, const Mesh& m) {
  EXPECT_NEAR(hit.barycentric.sum(), 1.0, 1e-14);
  EXPECT_GE(hit.barycentric.minCoeff(), 0.0);
  const Triangle& t = m.triangles[static_cast<std::size_t>(hit.triangle)];
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k)
    p += hit.barycentric[k] * m.positions[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
  EXPECT_TRUE(hit.point.isApprox(p, 1e-14));
}

TEST(ViewerSurfacePicking, RayFromOutsideHitsNearestFace) {
  const Mesh m = unit_cube();
  // From below the cube, aimed up at (0.3, 0.6): the bottom face z = 0 is 2 away, the top face 3.
  const auto hit = pick_surface(ray({0.3, 0.6, -2.0}, {0, 0, 1}), m.positions, m.triangles);
  ASSERT_TRUE(hit.has_value());
  EXPECT_TRUE(hit->point.isApprox(Eigen::Vector3d(0.3, 0.6, 0.0), 1e-14));
  EXPECT_NEAR(hit->distance, 2.0, 1e-14);
  EXPECT_LT(hit->triangle, 2); // one of the z = 0 triangles
  expect_consistent(*hit, m);

  // An oblique ray onto the face x = 1, from the +x side.
  const Eigen::Vector3d target(1.0, 0.25, 0.8);
  const Eigen::Vector3d origin = target + Eigen::Vector3d(2.0, -0.5, 0.4);
  const auto oblique = pick_surface(ray(origin, target - origin), m.positions, m.triangles);
  ASSERT_TRUE(oblique.has_value());
  EXPECT_TRUE(oblique->point.isApprox(target, 1e-14));
  EXPECT_NEAR(oblique->distance, (target - origin).norm(), 1e-13);
  EXPECT_GE(oblique->triangle, 10);
  expect_consistent(*oblique, m);
}

TEST(ViewerSurfacePicking, RayThatMissesOrPointsAwayReturnsNothing) {
  const Mesh m = unit_cube();
  EXPECT_FALSE(pick_surface(ray({1.5, 0.5, -1.0}, {0, 0, 1}), m.positions, m.triangles).has_value());
  EXPECT_FALSE(pick_surface(ray({0.5, 0.5, -1.0}, {0, 0, -1}), m.positions, m.triangles).has_value());
  EXPECT_FALSE(pick_surface(ray({0.5, 0.5, -1.0}, {0, 0, 1}), m.positions, {}).has_value());
}

TEST(ViewerSurfacePicking, RayFromInsideHitsTheFaceInFront) {
  const Mesh m = unit_cube();
  const auto hit = pick_surface(ray({0.5, 0.4, 0.3}, {0, 1, 0}), m.positions, m.triangles);
  ASSERT_TRUE(hit.has_value());
  EXPECT_TRUE(hit->point.isApprox(Eigen::Vector3d(0.5, 1.0, 0.3), 1e-14));
  EXPECT_NEAR(hit->distance, 0.6, 1e-14);
  expect_consistent(*hit, m);
}

TEST(ViewerSurfacePicking, InterpolateRestPositionsGivesTheHitPoint) {
  const Mesh m = unit_cube();
  const auto hit = pick_surface(ray({-1.0, 0.2, 0.7}, {1, 0.1, -0.05}), m.positions, m.triangles);
  ASSERT_TRUE(hit.has_value());
  expect_consistent(*hit, m);
  EXPECT_TRUE(interpolate(*hit, m.positions, m.triangles).isApprox(hit->point, 1e-14));
  // A translated and scaled rest shape interpolates to the same map of the hit point.
  std::vector<Eigen::Vector3d> rest;
  for (const Eigen::Vector3d& p : m.positions)
    rest.push_back(2.0 * p + Eigen::Vector3d(1, -1, 0.5));
  EXPECT_TRUE(interpolate(*hit, rest, m.triangles).isApprox(2.0 * hit->point + Eigen::Vector3d(1, -1, 0.5), 1e-14));
}

TEST(ViewerSurfacePicking, DegenerateTrianglesAreIgnored) {
  Mesh m = unit_cube();
  // Zero-area triangles (repeated corners) lying along the ray's path in front of the cube.
  m.positions.emplace_back(0.5, 0.5, -1.0);
  m.positions.emplace_back(0.5, 0.5, -0.5);
  // And three collinear points across the path, the middle one on the ray.
  m.positions.emplace_back(0.0, 0.5, -1.0);
  m.positions.emplace_back(1.0, 0.5, -1.0);
  const std::int32_t a = 8, b = 9, c = 10, d = 11;
  m.triangles.insert(m.triangles.begin(),
                     {Triangle{a, a, b}, Triangle{a, b, b}, Triangle{a, b, a}, Triangle{c, d, a}, Triangle{c, a, d}});
  const auto hit = pick_surface(ray({0.5, 0.5, -2.0}, {0, 0, 1}), m.positions, m.triangles);
  ASSERT_TRUE(hit.has_value());
  EXPECT_GE(hit->triangle, 5);
  EXPECT_NEAR(hit->distance, 2.0, 1e-14);
  EXPECT_TRUE(hit->barycentric.allFinite());
}

TEST(ViewerSurfacePicking, NearestVertex) {
  const Mesh m = unit_cube();
  EXPECT_EQ(nearest_vertex({0.9, 0.1, 0.8}, m.positions), 5);
  EXPECT_EQ(nearest_vertex({-3.0, -3.0, -3.0}, m.positions), 0);
  EXPECT_EQ(nearest_vertex({0.0, 0.0, 0.0}, {}), -1);
}

TEST(ViewerSurfacePicking, CameraRayPicksWhatItsCentreShows) {
  const Mesh m = unit_cube();
  OrbitCamera camera;
  camera.fit(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()));
  const auto hit = pick_surface(camera.ray(0.0, 0.0, 1.0), m.positions, m.triangles);
  ASSERT_TRUE(hit.has_value());
  // The centre ray aims at the cube's centre, so it enters through the surface between the eye and the centre.
  const Eigen::Vector3d centre(0.5, 0.5, 0.5);
  EXPECT_NEAR(hit->distance + (hit->point - centre).norm(), camera.distance(), 1e-12);
  EXPECT_NEAR(camera.project(hit->point, 1.0).head<2>().norm(), 0.0, 1e-12);
}

} // namespace
} // namespace framesim::viewer
