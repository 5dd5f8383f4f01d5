// The hexahedral mesh of a material image: counts, shared nodes, geometry, regions and point location.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <string>

#include "framesim/core/error.hpp"
#include "framesim/fem/hex_mesh.hpp"

namespace framesim {
namespace {

using fem::HEX20_NODES;

// A grid of `dims` voxels (spacing h, origin o) whose voxels (i, j, k) with inside(i, j, k) are material.
material::MaterialImage image_of(const Eigen::Vector3i& dims, const std::function<bool(int, int, int)>& inside,
                                 const Eigen::Vector3d& h = Eigen::Vector3d(0.1, 0.2, 0.15),
                                 const Eigen::Vector3d& o = Eigen::Vector3d(-0.3, 0.5, 1.0)) {
  geometry::VoxelGrid grid;
  grid.dims = dims;
  grid.spacing = h;
  grid.origin = o;
  material::MaterialImage m = material::MaterialImage::empty(grid);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const Eigen::Vector3i c = grid.coords(v);
    if (!inside(c.x(), c.y(), c.z()))
      continue;
    const auto u = static_cast<std::size_t>(v);
    m.inside[u] = 1;
    m.youngs_modulus[u] = 1e5;
    m.poisson_ratio[u] = 0.3;
    m.density[u] = 1000.0;
    m.label[u] = 0;
  }
  return m;
}

material::MaterialImage full(const Eigen::Vector3i& dims) {
  return image_of(dims, [](int, int, int) { return true; });
}

// An L-shaped 3×3×2 block with holes: shared faces, edges and corners, and outside voxels inside the grid.
material::MaterialImage l_shape() {
  return image_of({3, 3, 2}, [](int i, int j, int k) { return (i == 0 || j == 0) && !(i == 2 && k == 1); });
}

TEST(HexMesh, Counts) {
  struct Case {
    Eigen::Vector3i dims;
    int s;
    int elements, nodes;
  };
  for (const Case& c : {Case{{1, 1, 1}, 1, 1, 20}, Case{{2, 1, 1}, 1, 2, 32}, Case{{2, 2, 2}, 1, 8, 81},
                        Case{{1, 1, 1}, 2, 8, 81}, Case{{1, 1, 1}, 3, 27, 3 * 3 * 4 * 4 + 64}}) {
    const fem::HexMesh mesh = fem::build_hex_mesh(full(c.dims), c.s);
    EXPECT_EQ(mesh.element_count(), c.elements) << c.dims.transpose() << " s " << c.s;
    EXPECT_EQ(mesh.node_count(), c.nodes) << c.dims.transpose() << " s " << c.s;
  }
}

TEST(HexMesh, NodesAreSharedAndSitOnTheirElements) {
  const material::MaterialImage m = l_shape();
  for (int s = 1; s <= 3; ++s) {
    SCOPED_TRACE(::testing::Message() << "s " << s);
    const fem::HexMesh mesh = fem::build_hex_mesh(m, s);
    ASSERT_EQ(mesh.element_count(), m.inside_count() * s * s * s);
    EXPECT_EQ(mesh.element_size, m.grid.spacing / s);
    // No two nodes at the same place (sorted lexicographically, neighbours differ by a lattice step).
    std::vector<Eigen::Vector3d> sorted = mesh.nodes;
    std::sort(sorted.begin(), sorted.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    const double tol = 1e-9;
    for (std::size_t i = 0; i + 1 < sorted.size(); ++i)
      EXPECT_GT((sorted[i + 1] - sorted[i]).norm(), 0.25 * mesh.element_size.minCoeff());
    const auto& reference = fem::hex20_node_coordinates();
    std::vector<int> used(mesh.nodes.size(), 0);
    for (std::int32_t e = 0; e < mesh.element_count(); ++e) {
      const auto ue = static_cast<std::size_t>(e);
      const auto& element = mesh.elements[ue];
      for (int a = 0; a < HEX20_NODES; ++a) {
        const auto n = static_cast<std::size_t>(element[static_cast<std::size_t>(a)]);
        used[n] = 1;
        const Eigen::Vector3d expected =
            mesh.element_origin[ue] +
            (0.5 * (reference[static_cast<std::size_t>(a)].array() + 1.0) * mesh.element_size.array()).matrix();
        EXPECT_LT((mesh.nodes[n] - expected).norm(), tol) << "element " << e << " node " << a;
        EXPECT_LT((mesh.position(e, reference[static_cast<std::size_t>(a)]) - mesh.nodes[n]).norm(), tol);
      }
      // The element lies in its voxel.
      const std::int64_t v = mesh.element_voxel[ue];
      const Eigen::Vector3d lower = m.grid.origin + m.grid.coords(v).cast<double>().cwiseProduct(m.grid.spacing);
      EXPECT_TRUE(((mesh.element_origin[ue] - lower).array() > -tol).all());
      EXPECT_TRUE(((mesh.element_origin[ue] + mesh.element_size - lower - m.grid.spacing).array() < tol).all());
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), 1), mesh.node_count()) << "every node belongs to an element";
  }
}

TEST(HexMesh, VoxelsOwnConsecutiveElements) {
  const material::MaterialImage m = l_shape();
  const int s = 2;
  const fem::HexMesh mesh = fem::build_hex_mesh(m, s);
  ASSERT_EQ(mesh.voxel_first_element.size(), static_cast<std::size_t>(m.grid.voxel_count()));
  std::int32_t next = 0;
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
    const std::int32_t first = mesh.voxel_first_element[static_cast<std::size_t>(v)];
    if (!m.inside[static_cast<std::size_t>(v)]) {
      EXPECT_EQ(first, -1);
      continue;
    }
    EXPECT_EQ(first, next);
    for (std::int32_t e = first; e < first + mesh.elements_per_voxel(); ++e)
      EXPECT_EQ(mesh.element_voxel[static_cast<std::size_t>(e)], v);
    next += mesh.elements_per_voxel();
  }
  EXPECT_EQ(next, mesh.element_count());
}

TEST(HexMesh, NodesOfVoxelsInABox) {
  const material::MaterialImage m = full({3, 1, 1});
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 1);
  const double h = m.grid.spacing.x();
  const Eigen::Vector3d lo = m.grid.origin;
  const Eigen::Vector3d hi = m.grid.upper();
  // The first voxel's centre only: its element's 20 nodes.
  const Eigen::AlignedBox3d first(lo, Eigen::Vector3d(lo.x() + h, hi.y(), hi.z()));
  std::vector<std::int32_t> expected(mesh.elements[0].begin(), mesh.elements[0].end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(fem::nodes_of_voxels_in(mesh, first), expected);
  // Two voxel centres: 32 nodes, sorted and unique.
  const std::vector<std::int32_t> two =
      fem::nodes_of_voxels_in(mesh, Eigen::AlignedBox3d(lo, Eigen::Vector3d(lo.x() + 1.6 * h, hi.y(), hi.z())));
  EXPECT_EQ(two.size(), 32u);
  EXPECT_TRUE(std::is_sorted(two.begin(), two.end()));
  EXPECT_EQ(std::adjacent_find(two.begin(), two.end()), two.end());
  // A box touching the face of the first voxel but not its centre: nothing.
  EXPECT_TRUE(fem::nodes_of_voxels_in(mesh, Eigen::AlignedBox3d(lo - Eigen::Vector3d::Constant(1.0),
                                                                Eigen::Vector3d(lo.x() + 0.4 * h, hi.y(), hi.z())))
                  .empty());
}

TEST(HexMesh, LocateRoundTrip) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  const material::MaterialImage m = l_shape();
  for (int s = 1; s <= 2; ++s) {
    const fem::HexMesh mesh = fem::build_hex_mesh(m, s);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int found = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d p =
          m.grid.origin + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(m.grid.upper() - m.grid.origin);
      const auto v = m.grid.find_voxel(p);
      if (!v || !m.inside[static_cast<std::size_t>(*v)])
        continue;
      ++found;
      const std::optional<fem::ElementPoint> point = fem::locate(mesh, p);
      ASSERT_TRUE(point.has_value());
      EXPECT_EQ(mesh.element_voxel[static_cast<std::size_t>(point->element)], *v);
      EXPECT_TRUE((point->xi.array().abs() <= 1.0).all());
      EXPECT_LT((mesh.position(point->element, point->xi) - p).norm(), 1e-12);
    }
    EXPECT_GT(found, 50);
  }
}

TEST(HexMesh, LocateNearAndFarFromTheSurface) {
  const material::MaterialImage m = image_of(
      {4, 4, 4}, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; }, Eigen::Vector3d::Constant(0.1),
      Eigen::Vector3d::Zero());
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 2);
  // The inside voxel occupies [0.1, 0.2]³. On its upper face (which floor assigns to the outside voxel above).
  const Eigen::Vector3d on_face(0.13, 0.17, 0.2);
  const auto a = fem::locate(mesh, on_face);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->xi.z(), 1.0, 1e-12);
  EXPECT_LT((mesh.position(a->element, a->xi) - on_face).norm(), 1e-12);
  // Half a voxel outside, off a corner: projected onto the corner element.
  const Eigen::Vector3d near(0.24, 0.07, 0.23);
  const auto b = fem::locate(mesh, near);
  ASSERT_TRUE(b.has_value());
  EXPECT_LT((mesh.position(b->element, b->xi) - Eigen::Vector3d(0.2, 0.1, 0.2)).norm(), 1e-12);
  EXPECT_TRUE((b->xi.array().abs() <= 1.0).all());
  // More than one voxel from the inside centre (0.15, 0.15, 0.15) along x: nothing; far away or off the grid too.
  EXPECT_FALSE(fem::locate(mesh, Eigen::Vector3d(0.26, 0.15, 0.15)).has_value());
  EXPECT_FALSE(fem::locate(mesh, Eigen::Vector3d(0.35, 0.35, 0.35)).has_value());
  EXPECT_FALSE(fem::locate(mesh, Eigen::Vector3d(-5.0, 0.15, 0.15)).has_value());
  EXPECT_FALSE(fem::locate(mesh, Eigen::Vector3d(1e30, 0.15, 0.15)).has_value());
}

TEST(HexMesh, RejectsBadSubdivisionAndEmptyImages) {
  const material::MaterialImage m = full({1, 1, 1});
  for (int s : {0, -1, 5}) {
    try {
      (void)fem::build_hex_mesh(m, s);
      ADD_FAILURE() << "subdivision " << s << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("model.subdivision"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)fem::build_hex_mesh(image_of({2, 2, 2}, [](int, int, int) { return false; }), 1), InputError);
}

} // namespace
} // namespace framesim
