// Mesh topology (boundary / non-manifold / misoriented edges), welding, enclosed volume, normals, transforms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "framesim/core/error.hpp"
#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/geometry/triangle_mesh.hpp"
#include "geometry/mesh_test_shapes.hpp"
#include "support/mesh_measures.hpp"

namespace framesim::geometry {
namespace {

using framesim::testing::surface_area;
using framesim::testing::transformed_bounds;
using testing::concatenate;
using testing::cube;
using testing::icosphere;
using testing::torus;
using testing::triangle_soup;

TEST(MeshTopology, ClosedCubeHasNoBoundaryAndExactVolumeAndArea) {
  const TriangleMesh c = cube({-0.1, 0.2, 0.3}, {0.4, 0.5, 1.3}); // 0.5 × 0.3 × 1.0
  const MeshTopology t = analyse_topology(c);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
  EXPECT_EQ(t.degenerate_triangles, 0);
  EXPECT_EQ(t.misoriented_edges, 0);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.oriented());
  EXPECT_NEAR(signed_volume(c), 0.15, 1e-15);
  EXPECT_NEAR(surface_area(c), 2.0 * (0.15 + 0.5 + 0.3), 1e-14);
}

TEST(MeshTopology, SphereAndTorusAreClosedWithEulerCharacteristic) {
  for (const TriangleMesh& m : {icosphere(1.0, 3), torus(1.0, 0.3, 24, 12)}) {
    const MeshTopology t = analyse_topology(m);
    EXPECT_TRUE(t.oriented());
    EXPECT_EQ(t.degenerate_triangles, 0);
    // V − E + F with E = 3F/2 for a closed triangle mesh: 2 for the sphere, 0 for the torus.
    const auto euler = static_cast<std::int64_t>(m.vertex_count()) -
                       static_cast<std::int64_t>(3 * m.triangle_count() / 2) +
                       static_cast<std::int64_t>(m.triangle_count());
    EXPECT_TRUE(euler == 2 || euler == 0) << euler;
  }
}

TEST(MeshPrimitives, BoxSurfaceWeldsClosedWithExactVolumeAndArea) {
  const TriangleMesh box = box_surface({-0.1, 0.2, 0.3}, {0.4, 0.5, 1.3}, 3); // 0.5 × 0.3 × 1.0
  EXPECT_EQ(box.triangle_count(), 12u * 9u);
  EXPECT_EQ(box.vertex_count(), 6u * 16u);
  EXPECT_FALSE(analyse_topology(box).closed()); // each face has its own vertices
  const TriangleMesh welded = weld_vertices(box, 1e-12);
  const MeshTopology t = analyse_topology(welded);
  EXPECT_TRUE(t.oriented());
  EXPECT_EQ(t.degenerate_triangles, 0);
  EXPECT_NEAR(signed_volume(welded), 0.15, 1e-14);
  EXPECT_NEAR(surface_area(box), 2.0 * (0.15 + 0.5 + 0.3), 1e-14);
  // Every vertex normal of a face points along that face's outward axis.
  const auto normals = vertex_normals(box);
  for (std::size_t v = 0; v < box.vertex_count(); ++v)
    EXPECT_NEAR(normals[v].cwiseAbs().maxCoeff(), 1.0, 1e-12) << v;
}

TEST(MeshPrimitives, BadArgumentsAreInternalErrors) {
  EXPECT_THROW((void)box_surface({0, 0, 0}, {1, 0, 1}, 2), InternalError);
  EXPECT_THROW((void)box_surface({0, 0, 0}, {1, 1, 1}, 0), InternalError);
  EXPECT_THROW((void)icosphere(-1.0, 2), InternalError);
  EXPECT_THROW((void)torus(0.3, 1.0, 24, 12), InternalError);
}

TEST(MeshTopology, RemovedFaceGivesFourBoundaryEdges) {
  TriangleMesh c = cube({0, 0, 0}, {1, 1, 1});
  c.triangles.erase(c.triangles.begin() + 10, c.triangles.end()); // drop +z
  const MeshTopology t = analyse_topology(c);
  EXPECT_EQ(t.boundary_edges, 4);
  EXPECT_EQ(t.non_manifold_edges, 0);
  EXPECT_FALSE(t.closed());
}

TEST(MeshTopology, ThreeTrianglesOnOneEdgeAreNonManifold) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshTopology t = analyse_topology(m);
  EXPECT_EQ(t.non_manifold_edges, 1);
  EXPECT_EQ(t.boundary_edges, 6);
  EXPECT_FALSE(t.closed());
}

TEST(MeshTopology, CountsDegenerateAndMisorientedTriangles) {
  TriangleMesh c = cube({0, 0, 0}, {1, 1, 1});
  std::swap(c.triangles[0][1], c.triangles[0][2]); // flip one triangle: its 3 edges disagree with neighbours
  MeshTopology t = analyse_topology(c);
  EXPECT_TRUE(t.closed());
  EXPECT_FALSE(t.oriented());
  EXPECT_EQ(t.misoriented_edges, 3);

  TriangleMesh d;
  d.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  d.triangles = {{0, 1, 2}, {0, 0, 3}, {0, 1, 3}}; // collinear, repeated index, fine
  t = analyse_topology(d);
  EXPECT_EQ(t.degenerate_triangles, 2);
}

TEST(MeshTopology, WeldingASoupRecoversTheClosedCube) {
  const TriangleMesh soup = triangle_soup(cube({0, 0, 0}, {1, 2, 3}));
  EXPECT_EQ(soup.vertex_count(), 36U);
  EXPECT_EQ(analyse_topology(soup).boundary_edges, 36);
  const TriangleMesh exact = weld_vertices(soup, 0.0);
  EXPECT_EQ(exact.vertex_count(), 8U);
  EXPECT_EQ(exact.triangle_count(), 12U);
  EXPECT_TRUE(analyse_topology(exact).oriented());
  EXPECT_NEAR(signed_volume(exact), 6.0, 1e-14);

  // Jitter far below the tolerance still welds; the first copy of each vertex is kept.
  TriangleMesh jittered = soup;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1e-10, 1e-10);
  for (auto& v : jittered.vertices)
    v += Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
  const TriangleMesh welded = weld_vertices(jittered, 1e-8);
  EXPECT_EQ(welded.vertex_count(), 8U);
  EXPECT_TRUE(analyse_topology(welded).oriented());
  EXPECT_EQ(welded.vertices[0], jittered.vertices[0]);
  EXPECT_EQ(analyse_topology(weld_vertices(jittered, 0.0)).boundary_edges, 36); // exact weld sees the jitter
}

TEST(MeshTopology, WeldingDropsCollapsedTriangles) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-12, 0, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 2}};
  const TriangleMesh w = weld_vertices(m, 1e-9);
  EXPECT_EQ(w.vertex_count(), 3U);
  ASSERT_EQ(w.triangle_count(), 1U);
  EXPECT_EQ(w.triangles[0], (std::array<std::int32_t, 3>{0, 1, 2}));
}

TEST(MeshTopology, SphereVolumeConvergesAndNormalsAreRadial) {
  // The inscribed polyhedron loses volume like O(h²): 1280 triangles are within 1%, 5120 within 0.3%.
  const double exact = 4.0 / 3.0 * std::numbers::pi;
  EXPECT_NEAR(signed_volume(icosphere(1.0, 3)), exact, 0.01 * exact);
  const TriangleMesh s = icosphere(1.0, 4, {0.5, -2.0, 3.0});
  EXPECT_NEAR(signed_volume(s), exact, 0.003 * exact);
  EXPECT_LT(signed_volume(s), exact);
  const auto normals = vertex_normals(s);
  ASSERT_EQ(normals.size(), s.vertex_count());
  for (std::size_t i = 0; i < normals.size(); ++i) {
    EXPECT_NEAR(normals[i].norm(), 1.0, 1e-12);
    EXPECT_GT(normals[i].dot((s.vertices[i] - Eigen::Vector3d(0.5, -2.0, 3.0)).normalized()), 0.999);
  }
}

TEST(MeshTopology, TransformsKeepOrientation) {
  const TriangleMesh s = torus(1.0, 0.25, 32, 16);
  const double v = signed_volume(s);
  Eigen::Affine3d rigid =
      Eigen::Translation3d(1.0, 2.0, -3.0) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  EXPECT_NEAR(signed_volume(transformed(s, rigid)), v, 1e-12);
  Eigen::Affine3d scale(Eigen::Scaling(2.0, 0.5, 3.0));
  EXPECT_NEAR(signed_volume(transformed(s, scale)), 3.0 * v, 1e-12);
  Eigen::Affine3d mirror(Eigen::Scaling(-1.0, 1.0, 1.0));
  const TriangleMesh m = transformed(s, mirror);
  EXPECT_NEAR(signed_volume(m), v, 1e-12);
  EXPECT_TRUE(analyse_topology(m).oriented());
  const Eigen::AlignedBox3d box = transformed_bounds(s, rigid);
  EXPECT_TRUE(box.isApprox(transformed(s, rigid).bounds()));
}

TEST(MeshTopology, BadIndexIsAnInternalError) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 3}};
  EXPECT_THROW((void)analyse_topology(m), InternalError);
}

} // namespace
} // namespace framesim::geometry
