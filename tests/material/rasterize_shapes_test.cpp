#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/material/rasterize_shapes.hpp"

namespace fm = framesim::material;
using framesim::geometry::VoxelGrid;

namespace {

VoxelGrid make_grid(Eigen::Vector3i dims, double h, Eigen::Vector3d origin = Eigen::Vector3d::Zero()) {
  VoxelGrid g;
  g.dims = dims;
  g.spacing = Eigen::Vector3d::Constant(h);
  g.origin = origin;
  return g;
}

const std::vector<fm::Material> MATERIALS = {{"soft", 1e4, 0.3, 1000.0}, {"stiff", 1e7, 0.25, 2000.0}};

fm::MaterialShape shape_of(fm::Shape shape, int material, std::string where) {
  fm::MaterialShape s;
  s.shape = shape;
  s.material = material;
  s.where = std::move(where);
  return s;
}

std::string message_of(const VoxelGrid& grid, const std::vector<fm::MaterialShape>& shapes) {
  try {
    (void)fm::rasterize_shapes(grid, MATERIALS, shapes);
  } catch (const framesim::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "rasterize_shapes did not throw";
  return {};
}

} // namespace

TEST(MaterialRasterize, LaterShapeOverridesEarlier) {
  const VoxelGrid grid = make_grid({10, 10, 10}, 0.1);
  const auto block = shape_of(fm::Box{{0, 0, 0}, {1, 1, 1}}, 0, "s.json: /shapes/0");
  const auto ball = shape_of(fm::Sphere{{0.5, 0.5, 0.5}, 0.3}, 1, "s.json: /shapes/1");

  const auto image = fm::rasterize_shapes(grid, MATERIALS, std::vector{block, ball});
  EXPECT_EQ(image.inside_count(), 1000);
  const auto centre = grid.index({5, 5, 5});
  const auto corner = grid.index({0, 0, 0});
  EXPECT_EQ(image.label[static_cast<std::size_t>(centre)], 1);
  EXPECT_EQ(image.youngs_modulus[static_cast<std::size_t>(centre)], 1e7);
  EXPECT_EQ(image.poisson_ratio[static_cast<std::size_t>(centre)], 0.25);
  EXPECT_EQ(image.density[static_cast<std::size_t>(centre)], 2000.0);
  EXPECT_EQ(image.label[static_cast<std::size_t>(corner)], 0);
  EXPECT_EQ(image.youngs_modulus[static_cast<std::size_t>(corner)], 1e4);
  EXPECT_EQ(image.label_names, (std::vector<std::string>{"soft", "stiff"}));

  // Reversed order: the block, last, claims every voxel.
  const auto reversed = fm::rasterize_shapes(grid, MATERIALS, std::vector{ball, block});
  for (auto label : reversed.label)
    EXPECT_EQ(label, 0);
}

TEST(MaterialRasterize, VoxelBelongsToShapeContainingItsCentreOnly) {
  // 2x2x2 unit voxels; voxel (0,0,0) has its centre at (0.5,0.5,0.5), √0.75 ≈ 0.866 from the corner.
  const VoxelGrid grid = make_grid({2, 2, 2}, 1.0);
  const auto anchor = shape_of(fm::Box{{1.2, 1.2, 1.2}, {2, 2, 2}}, 1, "s.json: /shapes/0");
  const auto covers_corner = shape_of(fm::Sphere{{0, 0, 0}, 0.8}, 0, "s.json: /shapes/1");
  const auto image = fm::rasterize_shapes(grid, MATERIALS, std::vector{anchor, covers_corner});
  EXPECT_EQ(image.inside[0], 0) << "the sphere covers the voxel's corner but not its centre";
  EXPECT_EQ(image.label[0], -1);
  EXPECT_EQ(image.youngs_modulus[0], 0.0);
  EXPECT_EQ(image.inside_count(), 1);

  const auto covers_centre = shape_of(fm::Sphere{{0, 0, 0}, 0.9}, 0, "s.json: /shapes/1");
  const auto image2 = fm::rasterize_shapes(grid, MATERIALS, std::vector{anchor, covers_centre});
  EXPECT_EQ(image2.inside[0], 1);
  EXPECT_EQ(image2.label[0], 0);
}

TEST(MaterialRasterize, LinearAndLogFieldsAtVoxelCentres) {
  const VoxelGrid grid = make_grid({10, 1, 1}, 0.1);
  auto bar = shape_of(fm::Box{{0, 0, 0}, {1, 0.1, 0.1}}, 0, "s.json: /shapes/0");
  // Log E from the first to the last voxel centre: E_i = 1e4 · 100^(i/9).
  bar.youngs_modulus = fm::ScalarField::ramp(0, 0.05, 0.95, 1e4, 1e6, fm::Interpolation::LOG);
  // Linear ν over the whole bar: ν(x) = 0.1 + 0.3 x.
  bar.poisson_ratio = fm::ScalarField::ramp(0, 0.0, 1.0, 0.1, 0.4, fm::Interpolation::LINEAR);
  const auto image = fm::rasterize_shapes(grid, MATERIALS, std::vector{bar});
  for (int i = 0; i < 10; ++i) {
    const auto v = static_cast<std::size_t>(i);
    const double x = 0.05 + 0.1 * i;
    EXPECT_NEAR(image.youngs_modulus[v], 1e4 * std::pow(100.0, i / 9.0), 1e-9 * image.youngs_modulus[v]) << i;
    EXPECT_NEAR(image.poisson_ratio[v], 0.1 + 0.3 * x, 1e-12) << i;
    EXPECT_EQ(image.density[v], 1000.0);
    EXPECT_EQ(image.label[v], 0);
  }
  EXPECT_EQ(image.youngs_modulus[0], 1e4);
  EXPECT_EQ(image.youngs_modulus[9], 1e6);
}

TEST(MaterialRasterize, ObliqueCylinderMatchesDistanceToAxis) {
  const VoxelGrid grid = make_grid({20, 20, 20}, 0.05, {-0.5, -0.5, -0.5});
  const Eigen::Vector3d a(-0.3, -0.2, -0.35);
  const Eigen::Vector3d b(0.35, 0.25, 0.3);
  const double r = 0.12;
  const auto cylinder = shape_of(fm::Cylinder{a, b, r}, 1, "s.json: /shapes/0");
  const auto image = fm::rasterize_shapes(grid, MATERIALS, std::vector{cylinder});
  std::int64_t inside = 0;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const Eigen::Vector3d p = grid.centre(v);
    const Eigen::Vector3d axis = b - a;
    const double t = (p - a).dot(axis) / axis.squaredNorm();
    const bool expected = t >= 0 && t <= 1 && (p - a - t * axis).norm() <= r;
    EXPECT_EQ(image.inside[static_cast<std::size_t>(v)] != 0, expected) << "voxel " << v;
    inside += expected;
  }
  // Volume check: π r² |b − a| within 10% at this resolution.
  const double volume = static_cast<double>(inside) * grid.voxel_volume();
  EXPECT_NEAR(volume, std::numbers::pi * r * r * (b - a).norm(), 0.1 * std::numbers::pi * r * r * (b - a).norm());
}

TEST(MaterialRasterize, FieldOutOfRangeAtAVoxelNamesShapeAndValue) {
  const VoxelGrid grid = make_grid({10, 1, 1}, 0.1);
  auto bar = shape_of(fm::Box{{0, 0, 0}, {1, 0.1, 0.1}}, 0, "bar.json: /shapes/3");
  bar.poisson_ratio = fm::ScalarField::ramp(0, 0.0, 1.0, 0.3, 0.7);
  const std::string what = message_of(grid, {bar});
  EXPECT_NE(what.find("bar.json: /shapes/3/nu"), std::string::npos) << what;
  EXPECT_NE(what.find("[0, 0.5)"), std::string::npos) << what;
  EXPECT_NE(what.find("value 0.52"), std::string::npos) << what; // ν = 0.3 + 0.4 · 0.55 at the first offending centre

  auto soft = shape_of(fm::Box{{0, 0, 0}, {1, 0.1, 0.1}}, 0, "bar.json: /shapes/0");
  soft.youngs_modulus = fm::ScalarField::ramp(0, 0.0, 1.0, 1e4, -1e4);
  const std::string what_e = message_of(grid, {soft});
  EXPECT_NE(what_e.find("/shapes/0/E"), std::string::npos) << what_e;
  EXPECT_NE(what_e.find("> 0 and at most 1e20 Pa"), std::string::npos) << what_e;
}

TEST(MaterialRasterize, OverriddenInvalidValuesDoNotMatter) {
  // An invalid field in voxels a later shape claims is never evaluated.
  const VoxelGrid grid = make_grid({10, 1, 1}, 0.1);
  auto bad = shape_of(fm::Box{{0, 0, 0}, {1, 0.1, 0.1}}, 0, "s.json: /shapes/0");
  bad.density = fm::ScalarField::constant(-1.0);
  const auto cover = shape_of(fm::Box{{0, 0, 0}, {1, 0.1, 0.1}}, 1, "s.json: /shapes/1");
  EXPECT_NO_THROW((void)fm::rasterize_shapes(grid, MATERIALS, std::vector{bad, cover}));
}

TEST(MaterialRasterize, EmptyImageIsAnInputError) {
  const VoxelGrid grid = make_grid({4, 4, 4}, 0.1);
  const auto far = shape_of(fm::Sphere{{5, 5, 5}, 0.2}, 0, "far.json: /shapes/0");
  const std::string what = message_of(grid, {far});
  EXPECT_NE(what.find("empty image: no voxel centre lies inside any shape"), std::string::npos) << what;
  EXPECT_NE(what.find("4x4x4"), std::string::npos) << what;
  EXPECT_NE(what.find("far.json: /shapes/0 (sphere)"), std::string::npos) << what;
}
