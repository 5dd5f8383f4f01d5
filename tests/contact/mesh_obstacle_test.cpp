// Triangle-mesh obstacles: the signed distance grid against brute force and analytic SDFs, the tricubic
// interpolant's derivatives and continuity, its extension outside the grid, signs from the winding number, motion
// and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framesim/contact/mesh_obstacle.hpp"
#include "framesim/contact/obstacle.hpp"
#include "framesim/core/error.hpp"
#include "framesim/geometry/mesh_primitives.hpp"
#include "framesim/geometry/winding_number.hpp"
#include "support/finite_difference.hpp"

namespace framesim::contact {
namespace {

/// Seeds of the randomised tests: FRAMESIM_TEST_SEED when set (to rerun a failure), else a fixed list.
std::vector<std::uint32_t> seeds() {
  if (const char* env = std::getenv("FRAMESIM_TEST_SEED"))
    return {static_cast<std::uint32_t>(std::stoul(env))};
  return {1, 2, 3};
}

Eigen::Vector3d random_direction(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

/// Distance from p to the segment [a, b].
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double u = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + u * ab)).norm();
}

/// Reference point–triangle distance written differently from the library's (plane projection, else the nearest
/// edge), for non-degenerate triangles.
double triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d q = p - n.dot(p - a) * n;
  const bool inside =
      (b - a).cross(q - a).dot(n) >= 0.0 && (c - b).cross(q - b).dot(n) >= 0.0 && (a - c).cross(q - c).dot(n) >= 0.0;
  if (inside)
    return std::abs(n.dot(p - a));
  return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

double brute_force_distance(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles)
    d = std::min(d, triangle_distance(p, mesh.vertices[static_cast<std::size_t>(t[0])],
                                      mesh.vertices[static_cast<std::size_t>(t[1])],
                                      mesh.vertices[static_cast<std::size_t>(t[2])]));
  return d;
}

Eigen::Vector3d node_position(const MeshObstacle& obstacle, const Eigen::Vector3i& index) {
  return obstacle.origin() + obstacle.cell() * index.cast<double>();
}

template <class F>
void for_each_node(const MeshObstacle& obstacle, F&& f) {
  const Eigen::Vector3i n = obstacle.node_counts();
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i)
        f(Eigen::Vector3i(i, j, k));
}

/// Runs `f` and expects an InputError whose message contains `text`.
void expect_input_error(const std::function<void()>& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one mentioning \"" << text << "\")";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

/// Largest distance from the sphere of `radius` about the origin to `mesh` (vertices on the sphere): the faceting
/// error r − min over triangles of the distance from the centre to the triangle.
double faceting_error(const geometry::TriangleMesh& mesh, double radius) {
  return radius - brute_force_distance(mesh, Eigen::Vector3d::Zero());
}

// ---------------------------------------------------------------------------------------------------------------

TEST(MeshObstacle, GridCoversThePaddedBounds) {
  const geometry::TriangleMesh mesh =
      geometry::box_surface(Eigen::Vector3d(-0.5, -0.2, 0), Eigen::Vector3d(0.5, 0.2, 1), 1);
  const MeshObstacle obstacle(mesh, 0.1);
  EXPECT_EQ(obstacle.kind(), ObstacleKind::MESH);
  EXPECT_DOUBLE_EQ(obstacle.cell(), 0.1);
  const Eigen::Vector3d lo = obstacle.origin();
  const Eigen::Vector3d hi = lo + 0.1 * (obstacle.node_counts() - Eigen::Vector3i::Ones()).cast<double>();
  // Default padding 4 cells, rounded up to whole cells on each axis: ceil(span / cell) + 1 nodes.
  EXPECT_EQ(obstacle.node_counts(), Eigen::Vector3i(19, 13, 19));
  EXPECT_TRUE(((Eigen::Vector3d(-0.5, -0.2, 0) - lo).array() >= 0.4 - 1e-12).all()) << lo.transpose();
  EXPECT_TRUE(((hi - Eigen::Vector3d(0.5, 0.2, 1)).array() >= 0.4 - 1e-12).all()) << hi.transpose();
  const MeshObstacle padded(mesh, 0.1, 0.35);
  EXPECT_EQ(padded.node_counts(), Eigen::Vector3i(18, 12, 18));
  const geometry::TriangleMesh surface = obstacle.rest_surface(1.0);
  EXPECT_EQ(surface.vertices, mesh.vertices);
  EXPECT_EQ(surface.triangles, mesh.triangles);
}

TEST(MeshObstacle, NodeValuesAreExactDistancesWithWindingNumberSigns) {
  // A non-convex closed mesh (the sign carried along rows must cross several regions) against brute force.
  const geometry::TriangleMesh torus = geometry::torus(0.5, 0.2, 12, 6);
  const MeshObstacle obstacle(torus, 0.1, 0.3);
  int inside = 0;
  for_each_node(obstacle, [&](const Eigen::Vector3i& index) {
    const Eigen::Vector3d p = node_position(obstacle, index);
    const double d = brute_force_distance(torus, p);
    const double value = obstacle.node_value(index);
    ASSERT_NEAR(std::abs(value), d, 1e-12) << "node " << index.transpose();
    if (d > 1e-9) {
      ASSERT_EQ(value < 0.0, geometry::winding_number(torus, p) >= 0.5) << "node " << index.transpose();
    }
    inside += value < 0.0 ? 1 : 0;
    // The interpolant passes through the nodes.
    ASSERT_NEAR(obstacle.rest_distance(p).value, value, 1e-12) << "node " << index.transpose();
  });
  EXPECT_GT(inside, 10);
}

TEST(MeshObstacle, OpenMeshSignFollowsTheWindingNumber) {
  // A box without its top: no carried signs, every node asks the winding number (w ≈ 5/6 at the centre, falling
  // to ½ across the opening).
  geometry::TriangleMesh open =
      geometry::box_surface(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.5), 2);
  open.triangles.resize(open.triangles.size() - open.triangles.size() / 6); // the +z face's triangles come last
  ASSERT_GT(geometry::winding_number(open, Eigen::Vector3d::Zero()), 0.7);
  const MeshObstacle obstacle(open, 0.1);
  for_each_node(obstacle, [&](const Eigen::Vector3i& index) {
    const Eigen::Vector3d p = node_position(obstacle, index);
    const double w = geometry::winding_number(open, p);
    if (std::abs(w - 0.5) > 0.05 && std::abs(obstacle.node_value(index)) > 1e-9) {
      ASSERT_EQ(obstacle.node_value(index) < 0.0, w >= 0.5) << "node " << index.transpose() << " w " << w;
    }
  });
  EXPECT_LT(obstacle.rest_distance(Eigen::Vector3d::Zero()).value, 0.0);
  EXPECT_GT(obstacle.rest_distance(Eigen::Vector3d(0, 0, -0.8)).value, 0.0);
}

TEST(MeshObstacle, BoxMeshMatchesTheAnalyticBox) {
  const Eigen::Vector3d h(0.4, 0.3, 0.25);
  const BoxObstacle box(Eigen::Vector3d::Zero(), h);
  const MeshObstacle obstacle(geometry::box_surface(-h, h, 3), 0.05);
  // The mesh is the box exactly, so the nodes carry the exact box SDF (up to round-off).
  for_each_node(obstacle, [&](const Eigen::Vector3i& index) {
    ASSERT_NEAR(obstacle.node_value(index), box.rest_distance(node_position(obstacle, index)).value, 1e-12);
  });
  // Between nodes: Catmull–Rom reproduces affine functions, so wherever the SDF is one affine function (one face's
  // distance) over the point's whole 4 x 4 x 4 node stencil the interpolant is exact up to round-off. Elsewhere
  // the error comes from the SDF's kinks: write s = a + ½(b − a) + ½|b − a| across a ridge between faces a and b
  // (b − a affine with gradient components ±1 on two axes); only ½|b − a| is not reproduced, and 1D Catmull–Rom
  // of |x| with nodes spaced `cell` errs by at most 3/8 cell (kink midway between nodes), so the error stays
  // below ½ · 3/8 · (1 + 1) cell = 3/8 cell. (The edges' curvature outside, C¹, costs less.)
  const auto affine_stencil = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3i i = ((x - obstacle.origin()) / obstacle.cell()).array().floor().cast<int>();
    const Eigen::Vector3d g = box.rest_distance(node_position(obstacle, i)).gradient;
    for (int c = -1; c <= 2; ++c)
      for (int b = -1; b <= 2; ++b)
        for (int a = -1; a <= 2; ++a)
          if (box.rest_distance(node_position(obstacle, i + Eigen::Vector3i(a, b, c))).gradient != g)
            return false;
    return true;
  };
  for (std::uint32_t seed : seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> offset(-2.0 * obstacle.cell(), 2.0 * obstacle.cell());
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    double worst = 0.0;
    int affine = 0;
    for (int n = 0; n < 200; ++n) {
      // A point on a random face, moved up to two cells along the normal and off the face.
      Eigen::Vector3d q(unit(rng) * h.x(), unit(rng) * h.y(), unit(rng) * h.z());
      const auto axis = static_cast<Eigen::Index>(rng() % 3);
      q[axis] = (rng() % 2 == 0 ? 1.0 : -1.0) * h[axis];
      const Eigen::Vector3d x = q + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
      const double error = std::abs(obstacle.rest_distance(x).value - box.rest_distance(x).value);
      worst = std::max(worst, error);
      if (affine_stencil(x)) {
        EXPECT_LT(error, 1e-12) << x.transpose();
        ++affine;
      }
    }
    EXPECT_LT(worst, 0.375 * obstacle.cell());
    EXPECT_GT(affine, 20); // the exact case was exercised
  }
}

TEST(MeshObstacle, SphereMeshMatchesTheAnalyticSphereNearTheSurface) {
  const double r = 0.5;
  const geometry::TriangleMesh mesh = geometry::icosphere(r, 3);
  const SphereObstacle sphere(Eigen::Vector3d::Zero(), r);
  const MeshObstacle obstacle(mesh, 0.04);
  // Two error sources. Faceting: the mesh lies between the sphere and the sphere shrunk by `facets` (the largest
  // distance from a triangle to the sphere), so the mesh SDF is within `facets` of the sphere's. Interpolation:
  // O(cell²) where the mesh SDF is not smooth at the cell scale (inside ridges between faces meeting at the
  // dihedral angle δ ≈ 0.1 rad here, edges outside); bounded by cell² / r (= 0.0032 m, i.e. 0.08 cell) with the
  // curvature 1/r as the constant.
  const double facets = faceting_error(mesh, r);
  const double tolerance = facets + obstacle.cell() * obstacle.cell() / r;
  for (std::uint32_t seed : seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> offset(-2.0 * obstacle.cell(), 2.0 * obstacle.cell());
    double worst = 0.0;
    for (int n = 0; n < 200; ++n) {
      const Eigen::Vector3d x = (r + offset(rng)) * random_direction(rng);
      const SignedDistance sd = obstacle.rest_distance(x);
      worst = std::max(worst, std::abs(sd.value - sphere.rest_distance(x).value));
      // The interpolated gradient stays close to the exact SDF's unit gradient.
      EXPECT_NEAR(sd.gradient.norm(), 1.0, 0.2) << x.transpose();
      EXPECT_GT(sd.gradient.dot(x.normalized()), 0.95) << x.transpose();
    }
    EXPECT_LT(worst, tolerance) << "faceting " << facets << " cell " << obstacle.cell();
  }
  // Deep inside the SDF has a cone-like kink at the centre (all faces about equally near), where the interpolant
  // rounds it off by a fraction of a cell.
  EXPECT_NEAR(obstacle.rest_distance(Eigen::Vector3d::Zero()).value, -(r - facets), obstacle.cell());
  EXPECT_LT(obstacle.rest_distance(Eigen::Vector3d(0.1, -0.2, 0.05)).value, 0.0);
  EXPECT_GT(obstacle.rest_distance(Eigen::Vector3d(0.3, 0.4, 0.2)).value, 0.0);
}

TEST(MeshObstacle, GradientAndHessianAreTheInterpolantsDerivatives) {
  const geometry::TriangleMesh mesh = geometry::icosphere(0.5, 2);
  const MeshObstacle obstacle(mesh, 0.06);
  const Eigen::Vector3d lo = obstacle.origin();
  const Eigen::Vector3d hi = lo + obstacle.cell() * (obstacle.node_counts() - Eigen::Vector3i::Ones()).cast<double>();
  const auto sdf = [&](const Eigen::VectorXd& y) { return obstacle.rest_distance(Eigen::Vector3d(y)); };
  // Within a cell the interpolant is a tricubic polynomial, so the central differences' truncation error
  // h²·|s'''| / 6 is ~1e-12 · 1/cell² and the round-off eps·|s|/h ~1e-10: 1e-6 relative is a wide margin. The
  // Hessian jumps across cell faces, so points within 1e-4 cells of a face (where a difference straddles it) are
  // skipped.
  const auto near_face = [&](const Eigen::Vector3d& x) { // on the axes where x is within the grid
    const Eigen::Vector3d u = (x - lo) / obstacle.cell();
    for (int a = 0; a < 3; ++a)
      if (x[a] >= lo[a] && x[a] <= hi[a] && std::abs(u[a] - std::round(u[a])) < 1e-4)
        return true;
    return false;
  };
  for (std::uint32_t seed : seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int n = 0; n < 40; ++n) {
      // Inside the grid, the outermost cells (with the extrapolated ghost node) included.
      const Eigen::Vector3d x = lo + Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(hi - lo);
      if (near_face(x))
        continue;
      const SignedDistance sd = obstacle.rest_distance(x);
      const Eigen::VectorXd fd_gradient = testing::finite_difference_gradient(
          [&](const Eigen::VectorXd& y) { return sdf(y).value; }, Eigen::VectorXd(x));
      const Eigen::MatrixXd fd_hessian = testing::finite_difference_jacobian(
          [&](const Eigen::VectorXd& y) { return Eigen::VectorXd(sdf(y).gradient); }, Eigen::VectorXd(x));
      EXPECT_LT(testing::relative_error(sd.gradient, fd_gradient), 1e-6) << x.transpose();
      EXPECT_LT(testing::relative_error(sd.hessian, fd_hessian, 1.0), 1e-6) << x.transpose();
      EXPECT_LT((sd.hessian - sd.hessian.transpose()).norm(), 1e-12 * (1.0 + sd.hessian.norm()));
    }
    int outside = 0;
    for (int n = 0; n < 10; ++n) {
      // Outside the grid: beyond one face (one axis out) or an edge or corner (more axes out), kept 0.05 m off the
      // planes where the clamped point changes axis set.
      Eigen::Vector3d x = lo + Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(hi - lo);
      for (int a = 0; a < 3; ++a)
        if (unit(rng) < 0.4)
          x[a] = unit(rng) < 0.5 ? lo[a] - 0.05 - unit(rng) : hi[a] + 0.05 + unit(rng);
      if (near_face(x) || ((x.array() - lo.array()).abs() < 0.05).any() ||
          ((x.array() - hi.array()).abs() < 0.05).any())
        continue;
      outside += x == x.cwiseMax(lo).cwiseMin(hi) ? 0 : 1;
      const SignedDistance sd = obstacle.rest_distance(x);
      const Eigen::VectorXd fd_gradient = testing::finite_difference_gradient(
          [&](const Eigen::VectorXd& y) { return sdf(y).value; }, Eigen::VectorXd(x));
      const Eigen::MatrixXd fd_hessian = testing::finite_difference_jacobian(
          [&](const Eigen::VectorXd& y) { return Eigen::VectorXd(sdf(y).gradient); }, Eigen::VectorXd(x));
      EXPECT_LT(testing::relative_error(sd.gradient, fd_gradient), 1e-6) << x.transpose();
      EXPECT_LT(testing::relative_error(sd.hessian, fd_hessian, 1.0), 1e-6) << x.transpose();
    }
    EXPECT_GE(outside, 3);
  }
}

TEST(MeshObstacle, GradientIsContinuousAcrossCellFaces) {
  const geometry::TriangleMesh mesh = geometry::icosphere(0.5, 2);
  const MeshObstacle obstacle(mesh, 0.06);
  const Eigen::Vector3i n = obstacle.node_counts();
  // Across a face x = node plane the value and the gradient are continuous (C¹); only the Hessian may jump. With
  // ε = 1e-9 cells either side, a continuous gradient differs by about 2ε·|H| ≈ 1e-8.
  const double eps = 1e-9 * obstacle.cell();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double largest_hessian_jump = 0.0;
  for (int plane : {1, 2, n.x() / 2, n.x() - 2}) {
    for (int m = 0; m < 10; ++m) {
      Eigen::Vector3d x = obstacle.origin() +
                          obstacle.cell() * Eigen::Vector3d(plane, unit(rng) * (n.y() - 1), unit(rng) * (n.z() - 1));
      const SignedDistance below = obstacle.rest_distance(x - eps * Eigen::Vector3d::UnitX());
      const SignedDistance above = obstacle.rest_distance(x + eps * Eigen::Vector3d::UnitX());
      EXPECT_NEAR(below.value, above.value, 1e-9) << "plane " << plane;
      EXPECT_LT((below.gradient - above.gradient).norm(), 1e-6) << "plane " << plane;
      largest_hessian_jump = std::max(largest_hessian_jump, (below.hessian - above.hessian).norm());
    }
  }
  // The Hessian does jump (the test would be vacuous on an interpolant smoother than C¹).
  EXPECT_GT(largest_hessian_jump, 1e-3);
}

TEST(MeshObstacle, ExtensionOutsideTheGrid) {
  const geometry::TriangleMesh mesh = geometry::icosphere(0.5, 2);
  const MeshObstacle obstacle(mesh, 0.1);
  const Eigen::Vector3d lo = obstacle.origin();
  const Eigen::Vector3d hi = lo + obstacle.cell() * (obstacle.node_counts() - Eigen::Vector3i::Ones()).cast<double>();
  const SphereObstacle sphere(Eigen::Vector3d::Zero(), 0.5);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(hi.x() + 2.0, 0.1, -0.2),
                                   Eigen::Vector3d(lo.x() - 1, hi.y() + 1, 0.3), Eigen::Vector3d(5, -6, 7)}) {
    const Eigen::Vector3d clamped = x.cwiseMax(lo).cwiseMin(hi);
    const SignedDistance sd = obstacle.rest_distance(x);
    EXPECT_NEAR(sd.value, (x - clamped).norm() + obstacle.rest_distance(clamped).value, 1e-12);
    EXPECT_GT(sd.value, 0.0);
    // The extension overestimates the true distance by at most the grid box's reach beyond the surface.
    EXPECT_GT(sd.value, sphere.rest_distance(x).value - 0.1);
  }
  const SignedDistance face = obstacle.rest_distance(Eigen::Vector3d(hi.x() + 2.0, 0.1, -0.2));
  EXPECT_NEAR(face.gradient.x(), 1.0, 1e-12); // straight out of the face the distance grows at unit rate
}

TEST(MeshObstacle, MovesWithItsMotion) {
  MeshObstacle obstacle(geometry::icosphere(0.5, 2), 0.08);
  RigidMotion motion;
  motion.translation = Eigen::Vector3d(0.3, 0, -0.1);
  motion.axis = Eigen::Vector3d(0, 1, 1);
  motion.angle = 1.1;
  motion.duration = 1.0;
  obstacle.set_motion(motion);
  std::mt19937 rng(11);
  for (int n = 0; n < 10; ++n) {
    const Eigen::Vector3d p = 0.55 * random_direction(rng);
    const Eigen::Vector3d x = motion.apply(p, 0.7);
    const SignedDistance rest = obstacle.rest_distance(p);
    const SignedDistance moving = obstacle.distance(x, 0.7);
    EXPECT_NEAR(moving.value, rest.value, 1e-12);
    EXPECT_LT((moving.gradient - motion.rotation(0.7) * rest.gradient).norm(), 1e-12);
  }
  const geometry::TriangleMesh moved = obstacle.surface(2.0, 1.0);
  EXPECT_LT((moved.vertices[0] - motion.apply(obstacle.rest_surface(1.0).vertices[0], 2.0)).norm(), 1e-14);
}

TEST(MeshObstacle, InvalidInputThrowsInputError) {
  const geometry::TriangleMesh sphere = geometry::icosphere(1.0, 1);
  expect_input_error([] { MeshObstacle(geometry::TriangleMesh{}, 0.1); }, "0 triangles");
  geometry::TriangleMesh points_only;
  points_only.vertices = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  expect_input_error([&] { MeshObstacle(points_only, 0.1); }, "0 triangles and 2 vertices");
  expect_input_error([&] { MeshObstacle(sphere, 0.0); }, "cell size 0 must be > 0");
  expect_input_error([&] { MeshObstacle(sphere, -0.1); }, "cell size -0.1 must be > 0");
  expect_input_error([&] { MeshObstacle(sphere, std::numeric_limits<double>::quiet_NaN()); }, "cell size");
  expect_input_error([&] { MeshObstacle(sphere, 0.1, 0.2); }, "padding 0.2 must be >= 3 cells");
  expect_input_error([&] { MeshObstacle(sphere, 1e-3); }, "exceeds the limit of 2^27");
  geometry::TriangleMesh bad_index = sphere;
  bad_index.triangles[3][1] = 1000;
  expect_input_error([&] { MeshObstacle(bad_index, 0.1); }, "triangle 3 has vertex index 1000");
  geometry::TriangleMesh bad_vertex = sphere;
  bad_vertex.vertices[2].x() = std::numeric_limits<double>::infinity();
  expect_input_error([&] { MeshObstacle(bad_vertex, 0.1); }, "vertex 2");
}

} // namespace
} // namespace framesim::contact
