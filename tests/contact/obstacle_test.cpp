// Analytic obstacles (plane, sphere, box, capsule): exact values at known points, gradients and Hessians against
// central differences, the SDF invariants (|∇s| = 1, symmetric Hessian), surfaces, rigid motion and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framesim/contact/obstacle.hpp"
#include "framesim/contact/signed_distance.hpp"
#include "framesim/core/error.hpp"
#include "framesim/geometry/mesh_topology.hpp"
#include "support/finite_difference.hpp"

namespace framesim::contact {
namespace {

/// Seeds of the randomised tests: FRAMESIM_TEST_SEED when set (to rerun a failure), else a fixed list.
std::vector<std::uint32_t> seeds() {
  if (const char* env = std::getenv("FRAMESIM_TEST_SEED"))
    return {static_cast<std::uint32_t>(std::stoul(env))};
  return {1, 2, 3, 17, 12345};
}

Eigen::Vector3d random_point(std::mt19937& rng, double half_size) {
  std::uniform_real_distribution<double> u(-half_size, half_size);
  return {u(rng), u(rng), u(rng)};
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().toRotationMatrix();
}

/// Gradient against central differences of the value, Hessian against central differences of the gradient.
/// The analytic SDFs are smooth away from their kinks with derivatives of size 1/d (d >= 0.05 m from any kink
/// here), so with h = 1e-6 the truncation error h²·|s'''| is about 1e-9 and the round-off eps·|s|/h about 1e-10:
/// 1e-6 relative leaves a wide margin. The Hessian's floor of 1 (1/m) makes the comparison absolute where the
/// Hessian vanishes (planes, box faces), since there the difference quotient is pure round-off.
void expect_derivatives_match(const std::function<SignedDistance(const Eigen::Vector3d&)>& sdf,
                              const Eigen::Vector3d& x) {
  const SignedDistance sd = sdf(x);
  const Eigen::VectorXd fd_gradient = testing::finite_difference_gradient(
      [&](const Eigen::VectorXd& y) { return sdf(Eigen::Vector3d(y)).value; }, Eigen::VectorXd(x));
  const Eigen::MatrixXd fd_hessian = testing::finite_difference_jacobian(
      [&](const Eigen::VectorXd& y) { return Eigen::VectorXd(sdf(Eigen::Vector3d(y)).gradient); }, Eigen::VectorXd(x));
  EXPECT_LT(testing::relative_error(sd.gradient, fd_gradient), 1e-6) << "x = " << x.transpose();
  EXPECT_LT(testing::relative_error(sd.hessian, fd_hessian, 1.0), 1e-6) << "x = " << x.transpose();
  EXPECT_LT((sd.hessian - sd.hessian.transpose()).norm(), 1e-14 * (1.0 + sd.hessian.norm()));
}

void expect_distance(const SignedDistance& sd, double value, const Eigen::Vector3d& gradient) {
  EXPECT_NEAR(sd.value, value, 1e-14);
  EXPECT_LT((sd.gradient - gradient).norm(), 1e-14) << sd.gradient.transpose();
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

/// The surface mesh is closed, outward (positive volume close to `volume`, within `relative` for faceting), and its
/// vertices lie on the zero level set.
void expect_surface(const Obstacle& obstacle, double volume, double relative) {
  const geometry::TriangleMesh mesh = obstacle.rest_surface(1.0);
  ASSERT_GT(mesh.triangle_count(), 0u);
  EXPECT_NEAR(geometry::signed_volume(mesh), volume, relative * volume);
  for (const Eigen::Vector3d& v : mesh.vertices)
    EXPECT_NEAR(obstacle.rest_distance(v).value, 0.0, 1e-12) << v.transpose();
}

constexpr double NAN_VALUE = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------------------------

TEST(Obstacle, KindNames) {
  EXPECT_EQ(obstacle_kind_name(ObstacleKind::PLANE), "plane");
  EXPECT_EQ(obstacle_kind_name(ObstacleKind::SPHERE), "sphere");
  EXPECT_EQ(obstacle_kind_name(ObstacleKind::BOX), "box");
  EXPECT_EQ(obstacle_kind_name(ObstacleKind::CAPSULE), "capsule");
  EXPECT_EQ(obstacle_kind_name(ObstacleKind::MESH), "mesh");
  EXPECT_EQ(PlaneObstacle(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()).kind(), ObstacleKind::PLANE);
  EXPECT_EQ(SphereObstacle(Eigen::Vector3d::Zero(), 1.0).kind(), ObstacleKind::SPHERE);
  EXPECT_EQ(BoxObstacle(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()).kind(), ObstacleKind::BOX);
  EXPECT_EQ(CapsuleObstacle(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1.0).kind(), ObstacleKind::CAPSULE);
}

TEST(Obstacle, PlaneValuesAndSurface) {
  const PlaneObstacle plane(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 2));
  EXPECT_DOUBLE_EQ(plane.normal().norm(), 1.0);
  expect_distance(plane.rest_distance(Eigen::Vector3d(3, 4, 5)), 4.0, Eigen::Vector3d::UnitZ());
  expect_distance(plane.rest_distance(Eigen::Vector3d(-3, 4, -1)), -2.0, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(plane.rest_distance(Eigen::Vector3d(1, 2, 3)).hessian.isZero(0.0));

  const PlaneObstacle tilted(Eigen::Vector3d(1, -1, 0.5), Eigen::Vector3d(1, 2, -2));
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, -2) / 3.0;
  EXPECT_NEAR(tilted.rest_distance(Eigen::Vector3d(1, -1, 0.5) + 0.7 * n).value, 0.7, 1e-14);
  expect_derivatives_match([&](const Eigen::Vector3d& x) { return tilted.rest_distance(x); },
                           Eigen::Vector3d(0.3, 0.2, -0.1));

  const geometry::TriangleMesh patch = tilted.rest_surface(2.5);
  ASSERT_EQ(patch.triangle_count(), 2u);
  for (const Eigen::Vector3d& v : patch.vertices) {
    EXPECT_NEAR(tilted.rest_distance(v).value, 0.0, 1e-14);
    EXPECT_NEAR((v - tilted.point()).norm(), 2.5 * std::numbers::sqrt2, 1e-12); // corners of the square
  }
  for (const auto& t : patch.triangles) {
    const Eigen::Vector3d& a = patch.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = patch.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = patch.vertices[static_cast<std::size_t>(t[2])];
    EXPECT_GT((b - a).cross(c - a).dot(n), 0.0); // counter-clockwise seen from the free side
  }
}

TEST(Obstacle, SphereValuesAtKnownPoints) {
  const Eigen::Vector3d c(1, 2, 3);
  const SphereObstacle sphere(c, 0.5);
  expect_distance(sphere.rest_distance(c + Eigen::Vector3d(2, 0, 0)), 1.5, Eigen::Vector3d::UnitX());
  expect_distance(sphere.rest_distance(c + Eigen::Vector3d(0, -0.3, 0)), -0.2, -Eigen::Vector3d::UnitY());
  expect_distance(sphere.rest_distance(c + Eigen::Vector3d(0, 0.6, 0.8)), 0.5, Eigen::Vector3d(0, 0.6, 0.8));
  // At the centre the SDF has no derivative: some unit gradient and a zero Hessian, never NaN.
  const SignedDistance centre = sphere.rest_distance(c);
  EXPECT_DOUBLE_EQ(centre.value, -0.5);
  EXPECT_DOUBLE_EQ(centre.gradient.norm(), 1.0);
  EXPECT_TRUE(centre.hessian.isZero(0.0));
  expect_surface(sphere, 4.0 / 3.0 * std::numbers::pi * 0.125, 0.02);
}

TEST(Obstacle, SphereGradientAndHessianMatchFiniteDifferences) {
  for (std::uint32_t seed : seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(seed);
    const SphereObstacle sphere(random_point(rng, 1.0), 0.4);
    for (int n = 0; n < 20; ++n) {
      const Eigen::Vector3d x = sphere.centre() + random_point(rng, 1.0);
      if ((x - sphere.centre()).norm() < 0.05)
        continue; // the centre is the only kink
      expect_derivatives_match([&](const Eigen::Vector3d& y) { return sphere.rest_distance(y); }, x);
      EXPECT_NEAR(sphere.rest_distance(x).gradient.norm(), 1.0, 1e-14);
    }
  }
}

TEST(Obstacle, BoxValuesAtKnownPoints) {
  const BoxObstacle box(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3));
  expect_distance(box.rest_distance(Eigen::Vector3d(2, 0, 0)), 1.0, Eigen::Vector3d::UnitX());     // face
  expect_distance(box.rest_distance(Eigen::Vector3d(0, 0, -3.5)), 0.5, -Eigen::Vector3d::UnitZ()); // face
  expect_distance(box.rest_distance(Eigen::Vector3d(2, 3, 0)), std::numbers::sqrt2,                // edge
                  Eigen::Vector3d(1, 1, 0) / std::numbers::sqrt2);
  expect_distance(box.rest_distance(Eigen::Vector3d(-2, 3, 4)), std::sqrt(3.0), // corner
                  Eigen::Vector3d(-1, 1, 1) / std::sqrt(3.0));
  expect_distance(box.rest_distance(Eigen::Vector3d(0.5, 0, 0)), -0.5, Eigen::Vector3d::UnitX()); // inside
  expect_distance(box.rest_distance(Eigen::Vector3d(0, -1.8, 0.5)), -0.2, -Eigen::Vector3d::UnitY());
  expect_distance(box.rest_distance(Eigen::Vector3d::Zero()), -1.0, Eigen::Vector3d::UnitX());
  // Hessians: 0 on a face region, the edge's (P − n nᵀ)/d with P the projector onto its normal plane.
  EXPECT_TRUE(box.rest_distance(Eigen::Vector3d(2, 0, 0)).hessian.isZero(0.0));
  Eigen::Matrix3d edge = Eigen::Matrix3d::Zero();
  edge.topLeftCorner<2, 2>() << 0.5, -0.5, -0.5, 0.5;
  EXPECT_LT((box.rest_distance(Eigen::Vector3d(2, 3, 0)).hessian - edge / std::numbers::sqrt2).norm(), 1e-14);

  // A quarter turn about z puts the box's x axis along world y.
  const Eigen::Matrix3d quarter =
      Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const BoxObstacle turned(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 2, 3), quarter);
  const SignedDistance sd = turned.rest_distance(Eigen::Vector3d(1, 3, 1));
  EXPECT_NEAR(sd.value, 1.0, 1e-14);
  EXPECT_LT((sd.gradient - Eigen::Vector3d::UnitY()).norm(), 1e-14);
  EXPECT_NEAR(turned.rest_distance(Eigen::Vector3d(3.5, 1, 1)).value, 0.5, 1e-14);
  expect_surface(turned, 48.0, 1e-12);
}

TEST(Obstacle, BoxGradientAndHessianMatchFiniteDifferences) {
  for (std::uint32_t seed : seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(seed);
    const Eigen::Vector3d h(0.3, 0.5, 0.7);
    const BoxObstacle box(random_point(rng, 1.0), h, random_rotation(rng));
    int tested = 0;
    while (tested < 30) {
      const Eigen::Vector3d q = random_point(rng, 1.2);
      const Eigen::Vector3d d = q.cwiseAbs() - h;
      // Keep away from the kinks: the planes where the nearest feature changes outside (some d_i = 0) and the
      // ridges inside where two faces are equally near.
      if (d.maxCoeff() > 0.0 && d.cwiseAbs().minCoeff() < 0.05)
        continue;
      if (d.maxCoeff() <= 0.0) {
        Eigen::Vector3d sorted = d;
        std::sort(sorted.data(), sorted.data() + 3);
        if (sorted[2] - sorted[1] < 0.05)
          continue;
      }
      const Eigen::Vector3d x = box.centre() + box.rotation() * q;
      expect_derivatives_match([&](const Eigen::Vector3d& y) { return box.rest_distance(y); }, x);
      EXPECT_NEAR(box.rest_distance(x).gradient.norm(), 1.0, 1e-14);
      ++tested;
    }
  }
}

TEST(Obstacle, CapsuleValuesAtKnownPoints) {
  const CapsuleObstacle capsule(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 2), 0.5);
  expect_distance(capsule.rest_distance(Eigen::Vector3d(1, 0, 1)), 0.5, Eigen::Vector3d::UnitX()); // cylinder
  expect_distance(capsule.rest_distance(Eigen::Vector3d(0, 0, 3)), 0.5, Eigen::Vector3d::UnitZ()); // top cap
  expect_distance(capsule.rest_distance(Eigen::Vector3d(0, 0.6, -0.8)), 0.5, Eigen::Vector3d(0, 0.6, -0.8));
  expect_distance(capsule.rest_distance(Eigen::Vector3d(0, -0.2, 1.5)), -0.3, -Eigen::Vector3d::UnitY());
  // Cylinder Hessian (I − n nᵀ − t tᵀ)/d, cap Hessian (I − n nᵀ)/d.
  const Eigen::Matrix3d side = capsule.rest_distance(Eigen::Vector3d(1, 0, 1)).hessian;
  EXPECT_LT((side - Eigen::Vector3d(0, 1, 0).asDiagonal().toDenseMatrix()).norm(), 1e-14);
  const Eigen::Matrix3d cap = capsule.rest_distance(Eigen::Vector3d(0, 0, 3)).hessian;
  EXPECT_LT((cap - Eigen::Vector3d(1, 1, 0).asDiagonal().toDenseMatrix()).norm(), 1e-14);
  // On the axis: a unit gradient orthogonal to the axis, zero Hessian.
  const SignedDistance axis = capsule.rest_distance(Eigen::Vector3d(0, 0, 1));
  EXPECT_DOUBLE_EQ(axis.value, -0.5);
  EXPECT_NEAR(axis.gradient.norm(), 1.0, 1e-14);
  EXPECT_NEAR(axis.gradient.z(), 0.0, 1e-14);
  EXPECT_TRUE(axis.hessian.isZero(0.0));
  const double r = 0.5;
  expect_surface(capsule, std::numbers::pi * r * r * 2.0 + 4.0 / 3.0 * std::numbers::pi * r * r * r, 0.02);

  // a == b is a sphere.
  const CapsuleObstacle ball(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 1), 0.5);
  const SphereObstacle sphere(Eigen::Vector3d(1, 1, 1), 0.5);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(2, 1, 1), Eigen::Vector3d(1.1, 0.8, 1.3)}) {
    EXPECT_NEAR(ball.rest_distance(x).value, sphere.rest_distance(x).value, 1e-14);
    EXPECT_LT((ball.rest_distance(x).gradient - sphere.rest_distance(x).gradient).norm(), 1e-14);
    EXPECT_LT((ball.rest_distance(x).hessian - sphere.rest_distance(x).hessian).norm(), 1e-13);
  }
  expect_surface(ball, 4.0 / 3.0 * std::numbers::pi * r * r * r, 0.02);
}

TEST(Obstacle, CapsuleGradientAndHessianMatchFiniteDifferences) {
  for (std::uint32_t seed : seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(seed);
    const Eigen::Vector3d a = random_point(rng, 0.5);
    const Eigen::Vector3d b = random_point(rng, 0.5);
    const CapsuleObstacle capsule(a, b, 0.3);
    const double length = (b - a).norm();
    int tested = 0;
    while (tested < 30) {
      const Eigen::Vector3d x = random_point(rng, 1.2);
      // Kinks: the axis segment itself; the Hessian jumps on the planes through a and b normal to the axis.
      const double along = (x - a).dot(b - a) / length; // metres from a along the axis
      if (std::abs(along) < 0.05 || std::abs(along - length) < 0.05)
        continue;
      if ((x - (a + std::clamp(along / length, 0.0, 1.0) * (b - a))).norm() < 0.05)
        continue;
      expect_derivatives_match([&](const Eigen::Vector3d& y) { return capsule.rest_distance(y); }, x);
      EXPECT_NEAR(capsule.rest_distance(x).gradient.norm(), 1.0, 1e-14);
      ++tested;
    }
  }
}

TEST(Obstacle, InvalidParametersThrowInputError) {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const Eigen::Vector3d bad(0, NAN_VALUE, 0);
  expect_input_error([&] { SphereObstacle(o, -1.0); }, "radius -1 must be > 0");
  expect_input_error([&] { SphereObstacle(o, 0.0); }, "radius 0 must be > 0");
  expect_input_error([&] { SphereObstacle(o, NAN_VALUE); }, "radius");
  expect_input_error([&] { SphereObstacle(bad, 1.0); }, "centre");
  expect_input_error([&] { BoxObstacle(o, Eigen::Vector3d(1, 0, 1)); }, "half extents (1, 0, 1) must all be > 0");
  expect_input_error([&] { BoxObstacle(o, Eigen::Vector3d(1, -2, 1)); }, "half extents");
  expect_input_error([&] { BoxObstacle(o, Eigen::Vector3d::Ones(), 2.0 * Eigen::Matrix3d::Identity()); },
                     "must be a rotation matrix");
  expect_input_error([&] { BoxObstacle(o, Eigen::Vector3d::Ones(), Eigen::Vector3d(1, 1, -1).asDiagonal()); },
                     "det = -1");
  expect_input_error([&] { CapsuleObstacle(o, Eigen::Vector3d::UnitX(), 0.0); }, "capsule obstacle: radius 0");
  expect_input_error([&] { CapsuleObstacle(o, bad, 1.0); }, "end point b");
  expect_input_error([&] { PlaneObstacle(o, Eigen::Vector3d::Zero()); }, "normal (0, 0, 0) must be non-zero");
  expect_input_error([&] { PlaneObstacle(bad, Eigen::Vector3d::UnitZ()); }, "plane obstacle: point");

  SphereObstacle sphere(o, 1.0);
  RigidMotion spin;
  spin.axis = Eigen::Vector3d::Zero();
  spin.angle = 0.3;
  expect_input_error([&] { sphere.set_motion(spin); }, "axis");
  RigidMotion drift;
  drift.velocity = bad;
  expect_input_error([&] { sphere.set_motion(drift); }, "must be finite");
  EXPECT_TRUE(sphere.motion().is_static()); // a rejected motion leaves the obstacle as it was
}

// ---------------------------------------------------------------------------------------------------------------
// Motion

RigidMotion test_motion() {
  RigidMotion m;
  m.translation = Eigen::Vector3d(0.1, -0.2, 0.3);
  m.axis = Eigen::Vector3d(1, 1, 0);
  m.origin = Eigen::Vector3d(0.5, 0, 0);
  m.velocity = Eigen::Vector3d(0.05, 0, -0.02);
  m.angle = 0.7;
  m.duration = 2.0;
  return m;
}

TEST(Obstacle, RigidMotionFollowsItsDefinition) {
  const RigidMotion m = test_motion();
  EXPECT_TRUE(RigidMotion().is_static());
  EXPECT_FALSE(m.is_static());
  RigidMotion drift;
  drift.velocity = Eigen::Vector3d::UnitX();
  EXPECT_FALSE(drift.is_static());

  const Eigen::Vector3d p(0.3, -0.4, 1.2);
  for (double t : {0.0, 0.5, 1.7, 2.0, 3.0}) {
    SCOPED_TRACE(::testing::Message() << "t " << t);
    const double s = std::min(t / 2.0, 1.0);
    EXPECT_DOUBLE_EQ(m.ramp(t), s);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(s * 0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    const Eigen::Vector3d expected = r * (p - m.origin) + m.origin + s * m.translation + t * m.velocity;
    EXPECT_LT((m.apply(p, t) - expected).norm(), 1e-14);
    EXPECT_LT((m.rotation(t) - r).norm(), 1e-14);
    EXPECT_LT((m.rotation(t) * p + m.translation_at(t) - expected).norm(), 1e-14);
  }
  EXPECT_LT((m.apply(p, 0.0) - p).norm(), 1e-15); // the ramp starts at the rest pose
  RigidMotion instant = m;
  instant.duration = 0.0; // no ramp: the full motion at once
  EXPECT_DOUBLE_EQ(instant.ramp(0.0), 1.0);
  EXPECT_LT((instant.apply(p, 0.0) - (m.apply(p, 2.0) - 2.0 * m.velocity)).norm(), 1e-14);
}

TEST(Obstacle, MovingObstacleDistanceIsRestDistanceOfInverseMovedPoint) {
  std::vector<std::unique_ptr<Obstacle>> obstacles;
  obstacles.push_back(std::make_unique<PlaneObstacle>(Eigen::Vector3d(0, 0, -0.5), Eigen::Vector3d(0.2, 0.1, 1)));
  obstacles.push_back(std::make_unique<SphereObstacle>(Eigen::Vector3d(0.2, 0.1, 0), 0.4));
  obstacles.push_back(std::make_unique<BoxObstacle>(Eigen::Vector3d(0.2, 0.1, 0), Eigen::Vector3d(0.3, 0.4, 0.5)));
  obstacles.push_back(
      std::make_unique<CapsuleObstacle>(Eigen::Vector3d(0, 0, -0.3), Eigen::Vector3d(0.3, 0.2, 0.4), 0.25));
  for (std::uint32_t seed : seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(seed);
    for (const auto& obstacle : obstacles) {
      SCOPED_TRACE(obstacle_kind_name(obstacle->kind()).data());
      obstacle->set_motion(test_motion());
      const RigidMotion& m = obstacle->motion();
      for (double t : {0.6, 2.5}) {
        const Eigen::Matrix3d r = m.rotation(t);
        // A rest point and its world position: the moving SDF there is the rest SDF, the gradient rotated.
        const Eigen::Vector3d p = random_point(rng, 1.0);
        const Eigen::Vector3d x = m.apply(p, t);
        const SignedDistance rest = obstacle->rest_distance(p);
        const SignedDistance moving = obstacle->distance(x, t);
        EXPECT_NEAR(moving.value, rest.value, 1e-13);
        EXPECT_LT((moving.gradient - r * rest.gradient).norm(), 1e-13);
        EXPECT_LT((moving.hessian - r * rest.hessian * r.transpose()).norm(), 1e-12 * (1.0 + rest.hessian.norm()));
        EXPECT_NEAR(moving.gradient.norm(), 1.0, 1e-13);
        // The moved SDF's derivatives are its own (the chain rule R g, R H Rᵀ); checked on the shapes without
        // kinks near random points.
        if (obstacle->kind() == ObstacleKind::SPHERE || obstacle->kind() == ObstacleKind::PLANE)
          expect_derivatives_match([&](const Eigen::Vector3d& y) { return obstacle->distance(y, t); }, x);

        // Displacement of the obstacle's material point at x over [t, t1].
        const double t1 = t + 0.3;
        EXPECT_LT((obstacle->displacement(x, t, t1) - (m.apply(p, t1) - m.apply(p, t))).norm(), 1e-13);
      }
      // The surface moves with the motion, vertex by vertex.
      const geometry::TriangleMesh rest = obstacle->rest_surface(1.0);
      const geometry::TriangleMesh moved = obstacle->surface(1.1, 1.0);
      ASSERT_EQ(moved.vertex_count(), rest.vertex_count());
      EXPECT_EQ(moved.triangles, rest.triangles);
      for (std::size_t v = 0; v < rest.vertex_count(); ++v)
        EXPECT_LT((moved.vertices[v] - m.apply(rest.vertices[v], 1.1)).norm(), 1e-13);
    }
  }
}

TEST(Obstacle, StaticObstacleHasNoDisplacement) {
  const BoxObstacle box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  const Eigen::Vector3d x(2, 0.5, -0.3);
  EXPECT_TRUE(box.displacement(x, 0.0, 1.0).isZero(0.0));
  EXPECT_EQ(box.distance(x, 5.0).value, box.rest_distance(x).value);
  // A pure velocity translates material points by velocity·Δt whatever the ramp.
  SphereObstacle sphere(Eigen::Vector3d::Zero(), 1.0);
  RigidMotion drift;
  drift.velocity = Eigen::Vector3d(1, -2, 0.5);
  drift.duration = 10.0;
  sphere.set_motion(drift);
  EXPECT_LT((sphere.displacement(x, 0.5, 0.75) - 0.25 * drift.velocity).norm(), 1e-15);
  EXPECT_NEAR(sphere.distance(Eigen::Vector3d(4, -4, 1), 2.0).value, 1.0, 1e-14); // centre at (2, -4, 1)
}

} // namespace
} // namespace framesim::contact
