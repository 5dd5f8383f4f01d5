// Surface mesh files: OBJ / STL / PLY round trips and every malformed-file error path.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "framesim/core/error.hpp"
#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/io/mesh_reader.hpp"
#include "geometry/mesh_test_shapes.hpp"
#include "support/mesh_measures.hpp"
#include "support/paths.hpp"

namespace framesim::io {
namespace {

using framesim::testing::fresh_temp_dir;
using framesim::testing::write_file;

/// Expects read_mesh(path) to throw an InputError whose message names the file and contains `what`.
void expect_input_error(const std::filesystem::path& path, const std::string& what) {
  try {
    (void)read_mesh(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

/// Same triangles corner by corner (assimp keeps the triangle order and each triangle's corner order; it may
/// renumber the vertices). `tolerance` absolute, metres.
void expect_same_triangles(const geometry::TriangleMesh& a, const geometry::TriangleMesh& b, double tolerance) {
  ASSERT_EQ(a.triangle_count(), b.triangle_count());
  double worst = 0.0;
  for (std::size_t t = 0; t < a.triangle_count(); ++t)
    for (std::size_t k = 0; k < 3; ++k)
      worst = std::max(worst, (a.vertices[static_cast<std::size_t>(a.triangles[t][k])] -
                               b.vertices[static_cast<std::size_t>(b.triangles[t][k])])
                                  .cwiseAbs()
                                  .maxCoeff());
  EXPECT_LE(worst, tolerance);
}

TEST(MeshReader, ObjRoundTripKeepsTrianglesAndTopology) {
  const auto dir = fresh_temp_dir();
  const geometry::TriangleMesh torus = geometry::testing::torus(1.5, 0.4, 24, 12, {0.1, -0.2, 0.3});
  write_obj(torus, dir / "torus.obj");
  const geometry::TriangleMesh back = read_mesh(dir / "torus.obj");
  // assimp stores float: the round trip is exact to float precision (|x| < 2: 2^-23·2 ≈ 2.4e-7).
  expect_same_triangles(torus, back, 2.5e-7);
  EXPECT_EQ(back.vertex_count(), torus.vertex_count()); // JoinIdenticalVertices keeps the sharing
  EXPECT_TRUE(geometry::analyse_topology(back).oriented());

  write_obj(torus, dir / "torus_normals.OBJ", geometry::vertex_normals(torus));
  expect_same_triangles(torus, read_mesh(dir / "torus_normals.OBJ"), 2.5e-7);
}

TEST(MeshReader, BinaryStlRoundTripIsFloatExactAndWeldsToTheClosedMesh) {
  const auto dir = fresh_temp_dir();
  const geometry::TriangleMesh sphere = geometry::testing::icosphere(0.7, 2, {1.0, 2.0, 3.0});
  write_stl(sphere, dir / "sphere.stl");
  EXPECT_EQ(std::filesystem::file_size(dir / "sphere.stl"), 84 + 50 * sphere.triangle_count());
  const geometry::TriangleMesh back = read_mesh(dir / "sphere.stl");
  ASSERT_EQ(back.triangle_count(), sphere.triangle_count());
  for (std::size_t t = 0; t < back.triangle_count(); ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      const Eigen::Vector3d& exact = sphere.vertices[static_cast<std::size_t>(sphere.triangles[t][k])];
      const Eigen::Vector3d got = back.vertices[static_cast<std::size_t>(back.triangles[t][k])];
      // Each coordinate is the float nearest to the written double: representable, and within half a float ulp.
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(static_cast<double>(static_cast<float>(got[d])), got[d]);
        EXPECT_LE(std::abs(got[d] - exact[d]), 0x1p-24 * std::abs(exact[d])) << "triangle " << t << " corner " << k;
      }
    }
  EXPECT_TRUE(geometry::analyse_topology(geometry::weld_vertices(back, 0.0)).oriented());
}

TEST(MeshReader, AsciiStlAndPlyAndQuadsAreRead) {
  const auto dir = fresh_temp_dir();
  const std::string facet = "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                            "endfacet\n";
  const geometry::TriangleMesh stl = read_mesh(write_file(dir / "one.stl", "solid one\n" + facet + "endsolid one\n"));
  EXPECT_EQ(stl.triangle_count(), 1U);

  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const geometry::TriangleMesh tet = read_mesh(write_file(dir / "tet.ply", ply));
  EXPECT_EQ(tet.triangle_count(), 4U);
  EXPECT_NEAR(std::abs(geometry::signed_volume(tet)), 1.0 / 6.0, 1e-7);

  // A quad is triangulated; a line element next to it is ignored.
  const geometry::TriangleMesh quad =
      read_mesh(write_file(dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nl 1 3\n"));
  EXPECT_EQ(quad.triangle_count(), 2U);
  EXPECT_NEAR(framesim::testing::surface_area(quad), 1.0, 1e-7);
}

TEST(MeshReader, MalformedFilesFailWithTheirName) {
  const auto dir = fresh_temp_dir();
  expect_input_error(dir / "missing.obj", "does not exist");
  expect_input_error(write_file(dir / "mesh.xyz", "v 0 0 0\n"), "unknown mesh extension '.xyz'");
  expect_input_error(write_file(dir / "noext", "v 0 0 0\n"), "unknown mesh extension");
  std::filesystem::create_directories(dir / "folder.obj");
  expect_input_error(dir / "folder.obj", "not a regular file");
  expect_input_error(write_file(dir / "empty.obj", ""), "empty file");
  expect_input_error(write_file(dir / "empty.stl", ""), "empty file");
  expect_input_error(write_file(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"), "non-finite");
  expect_input_error(write_file(dir / "inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 inf\nf 1 2 3\n"), "non-finite");
  expect_input_error(write_file(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\nl 1 2\n"), "");
  expect_input_error(write_file(dir / "vertices.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "");
  expect_input_error(write_file(dir / "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"), "");
  expect_input_error(write_file(dir / "garbage.ply", "this is not a ply file\n"), "not a PLY file");
  // Found by the reader fuzz test: without "end_header" assimp's PLY reader never returned (now io::read_ply).
  expect_input_error(write_file(dir / "no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                                    "property float y\nproperty float z\n0 0 0\n1 0 0\n0 1 0\n"),
                     "\"end_header\"");

  // Truncated binary STL: a valid file cut in the middle of its second triangle, and one cut in the header.
  const geometry::TriangleMesh c = geometry::testing::cube({0, 0, 0}, {1, 1, 1});
  write_stl(c, dir / "whole.stl");
  std::ifstream in(dir / "whole.stl", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  expect_input_error(write_file(dir / "cut.stl", bytes.substr(0, 84 + 50 + 20)), "truncated");
  expect_input_error(write_file(dir / "header.stl", bytes.substr(0, 40)), "truncated");
}

TEST(MeshReader, BinaryPlyInBothByteOrders) {
  const auto dir = fresh_temp_dir();
  for (const bool big : {false, true}) {
    std::string ply = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                      "property uchar red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const auto put = [&](const void* p, std::size_t n) {
      const auto* b = static_cast<const char*>(p);
      std::string bytes(b, n);
      if (big == (std::endian::native == std::endian::little))
        std::reverse(bytes.begin(), bytes.end());
      ply += bytes;
    };
    const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5}};
    for (const auto& v : xyz) {
      for (const double c : v)
        put(&c, 8);
      ply += '\x7f'; // red, skipped
    }
    ply += '\x04'; // one quad
    for (const std::int32_t i : {0, 1, 2, 3})
      put(&i, 4);
    const geometry::TriangleMesh quad = read_mesh(write_file(dir / (big ? "big.ply" : "little.ply"), ply));
    ASSERT_EQ(quad.vertex_count(), 4u) << big;
    ASSERT_EQ(quad.triangle_count(), 2u) << big; // the quad as a fan
    EXPECT_EQ(quad.vertices[3], Eigen::Vector3d(0, 1, 0.5)) << big;
    EXPECT_EQ(quad.triangles[1], (std::array<std::int32_t, 3>{0, 2, 3})) << big;
    // Cut inside the face data: an error, not a crash.
    expect_input_error(write_file(dir / "cut.ply", ply.substr(0, ply.size() - 3)), "data ends early");
  }
}

TEST(MeshReader, UnwritablePathsFailWithTheirName) {
  const auto dir = fresh_temp_dir();
  const geometry::TriangleMesh c = geometry::testing::cube({0, 0, 0}, {1, 1, 1});
  for (const auto& path : {dir / "no" / "such" / "dir.obj", dir / "no" / "such" / "dir.stl"}) {
    try {
      if (path.extension() == ".obj")
        write_obj(c, path);
      else
        write_stl(c, path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
}

} // namespace
} // namespace framesim::io
