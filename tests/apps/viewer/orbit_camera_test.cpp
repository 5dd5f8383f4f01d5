// OrbitCamera: the view/projection pair against its own rays, fitting a box on screen, and the interaction moves.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/orbit_camera.hpp"
#include "framesim/core/error.hpp"

namespace framesim::viewer {
namespace {

const Eigen::AlignedBox3d BOX(Eigen::Vector3d(-0.3, 1.0, 2.0), Eigen::Vector3d(0.9, 1.4, 5.0));

OrbitCamera fitted_camera() {
  OrbitCamera camera;
  camera.fit(BOX);
  return camera;
}

std::array<Eigen::Vector3d, 8> corners(const Eigen::AlignedBox3d& box) {
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i)
    c[static_cast<std::size_t>(i)] = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
  return c;
}

/// A camera moved away from its home view in every way, for checks that must hold in any pose.
OrbitCamera moved_camera() {
  OrbitCamera camera = fitted_camera();
  camera.orbit(1.1, -0.5);
  camera.pan(0.2, -0.1);
  camera.zoom(0.7);
  return camera;
}

TEST(ViewerOrbitCamera, BasisIsOrthonormalRightHandedWithHorizontalRight) {
  for (const OrbitCamera& camera : {fitted_camera(), moved_camera()}) {
    const Eigen::Vector3d f = camera.forward(), r = camera.right(), u = camera.up();
    EXPECT_NEAR(f.norm(), 1.0, 1e-14);
    EXPECT_NEAR(r.norm(), 1.0, 1e-14);
    EXPECT_NEAR(u.norm(), 1.0, 1e-14);
    EXPECT_NEAR(f.dot(r), 0.0, 1e-14);
    EXPECT_NEAR(f.dot(u), 0.0, 1e-14);
    EXPECT_NEAR(r.dot(u), 0.0, 1e-14);
    EXPECT_TRUE(r.isApprox(f.cross(Eigen::Vector3d::UnitZ()).normalized(), 1e-14));
    EXPECT_TRUE(u.isApprox(r.cross(f), 1e-14));
    EXPECT_GT(u.z(), 0.0); // world up stays up on screen
    EXPECT_TRUE(camera.eye().isApprox(camera.target() - camera.distance() * f, 1e-14));
  }
}

TEST(ViewerOrbitCamera, HomeViewLooksAlongPlusYAndDown) {
  const OrbitCamera camera = fitted_camera();
  EXPECT_TRUE(camera.target().isApprox(BOX.center(), 1e-14));
  EXPECT_DOUBLE_EQ(camera.yaw(), -std::numbers::pi / 2 + 0.6);
  EXPECT_DOUBLE_EQ(camera.pitch(), 0.35);
  EXPECT_GT(camera.forward().y(), 0.5);
  EXPECT_LT(camera.forward().z(), 0.0);
  EXPECT_DOUBLE_EQ(camera.fov_y(), 0.8);
  // The bounding sphere touches the field of view's cone with a 10% margin: sin(fov/2) = 1.1 r / d.
  const double radius = 0.5 * BOX.diagonal().norm();
  EXPECT_NEAR(camera.distance() * std::sin(0.4), 1.1 * radius, 1e-12);
}

TEST(ViewerOrbitCamera, ViewMapsEyeToOriginAndTargetDownMinusZ) {
  for (const OrbitCamera& camera : {fitted_camera(), moved_camera()}) {
    const Eigen::Matrix4d view = camera.view().cast<double>();
    // Float matrices: round-off relative to the coordinates (~5) times float epsilon.
    const Eigen::Vector4d eye = view * camera.eye().homogeneous();
    EXPECT_LT(eye.head<3>().norm(), 1e-5);
    const Eigen::Vector4d target = view * camera.target().homogeneous();
    EXPECT_NEAR(target.x(), 0.0, 1e-5);
    EXPECT_NEAR(target.y(), 0.0, 1e-5);
    EXPECT_NEAR(target.z(), -camera.distance(), 1e-5);
  }
}

TEST(ViewerOrbitCamera, TargetProjectsToScreenCentre) {
  for (const OrbitCamera& camera : {fitted_camera(), moved_camera()}) {
    const Eigen::Vector4d clip =
        (camera.projection(1.5) * camera.view()).cast<double>() * camera.target().homogeneous();
    EXPECT_NEAR(clip.x() / clip.w(), 0.0, 1e-5);
    EXPECT_NEAR(clip.y() / clip.w(), 0.0, 1e-5);
    const Eigen::Vector3d ndc = camera.project(camera.target(), 1.5);
    EXPECT_NEAR(ndc.x(), 0.0, 1e-12);
    EXPECT_NEAR(ndc.y(), 0.0, 1e-12);
  }
}

TEST(ViewerOrbitCamera, ProjectInvertsRay) {
  for (const OrbitCamera& camera : {fitted_camera(), moved_camera()})
    for (const double aspect : {1.0, 16.0 / 9.0, 0.5})
      for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, -0.7),
                                        Eigen::Vector2d(-1.0, 1.0), Eigen::Vector2d(0.95, 0.2)})
        for (const double t : {0.5, 3.0, 20.0}) {
          const OrbitCamera::Ray ray = camera.ray(xy.x(), xy.y(), aspect);
          EXPECT_NEAR(ray.direction.norm(), 1.0, 1e-14);
          EXPECT_TRUE(ray.origin.isApprox(camera.eye(), 1e-14));
          const Eigen::Vector3d ndc = camera.project(ray.origin + t * ray.direction, aspect);
          EXPECT_NEAR(ndc.x(), xy.x(), 1e-12) << "aspect " << aspect << " t " << t;
          EXPECT_NEAR(ndc.y(), xy.y(), 1e-12) << "aspect " << aspect << " t " << t;
        }
}

TEST(ViewerOrbitCamera, FitShowsEveryCornerInsideTheClipVolume) {
  for (const double aspect : {1.0, 16.0 / 9.0}) {
    const OrbitCamera camera = fitted_camera();
    for (const Eigen::Vector3d& c : corners(BOX)) {
      const Eigen::Vector3d ndc = camera.project(c, aspect);
      EXPECT_LT(std::abs(ndc.x()), 1.0) << "aspect " << aspect << " corner " << c.transpose();
      EXPECT_LT(std::abs(ndc.y()), 1.0) << "aspect " << aspect << " corner " << c.transpose();
      EXPECT_GT(ndc.z(), -1.0);
      EXPECT_LT(ndc.z(), 1.0);
    }
  }
}

TEST(ViewerOrbitCamera, SceneStaysBetweenNearAndFarAfterZoomPanAndOrbit) {
  OrbitCamera camera = fitted_camera();
  const double radius = camera.scene_radius();
  for (const double factor : {0.6, 0.8, 1.0, 5.0, 100.0, 1e3}) {
    camera.reset();
    camera.pan(0.3, 0.2);
    camera.orbit(2.0, 0.4);
    camera.zoom(factor);
    // Only while the eye is outside the bounding sphere can the whole scene be in front of it.
    if ((camera.eye() - BOX.center()).norm() <= radius)
      continue;
    for (const Eigen::Vector3d& c : corners(BOX)) {
      const Eigen::Vector3d ndc = camera.project(c, 1.0);
      EXPECT_GT(ndc.z(), -1.0) << "zoom " << factor;
      EXPECT_LT(ndc.z(), 1.0) << "zoom " << factor;
    }
  }
}

TEST(ViewerOrbitCamera, ViewPlanePointOfAnchorIsAnchorAndLiesInPlane) {
  const OrbitCamera camera = moved_camera();
  const Eigen::Vector3d anchor(0.5, 1.2, 3.1);
  const Eigen::Vector3d ndc = camera.project(anchor, 16.0 / 9.0);
  EXPECT_TRUE(camera.view_plane_point(anchor, ndc.x(), ndc.y(), 16.0 / 9.0).isApprox(anchor, 1e-12));
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-0.8, 0.4)}) {
    const Eigen::Vector3d p = camera.view_plane_point(anchor, xy.x(), xy.y(), 16.0 / 9.0);
    EXPECT_NEAR((p - anchor).dot(camera.forward()), 0.0, 1e-12);
    const Eigen::Vector3d p_ndc = camera.project(p, 16.0 / 9.0);
    EXPECT_NEAR(p_ndc.x(), xy.x(), 1e-12);
    EXPECT_NEAR(p_ndc.y(), xy.y(), 1e-12);
  }
}

TEST(ViewerOrbitCamera, OrbitKeepsTargetAndDistanceAndClampsPitch) {
  OrbitCamera camera = fitted_camera();
  const Eigen::Vector3d target = camera.target();
  const double distance = camera.distance();
  camera.orbit(0.7, 0.3);
  EXPECT_TRUE(camera.target().isApprox(target, 1e-14));
  EXPECT_NEAR((camera.eye() - target).norm(), distance, 1e-12);
  EXPECT_NEAR(camera.yaw(), -std::numbers::pi / 2 + 1.3, 1e-14);
  EXPECT_NEAR(camera.pitch(), 0.65, 1e-14);

  camera.orbit(0.0, 10.0);
  EXPECT_DOUBLE_EQ(camera.pitch(), std::numbers::pi / 2 - 0.01);
  camera.orbit(0.0, -20.0);
  EXPECT_DOUBLE_EQ(camera.pitch(), -(std::numbers::pi / 2 - 0.01));
  EXPECT_NEAR((camera.eye() - target).norm(), distance, 1e-12);

  // Yaw stays wrapped however far one spins.
  camera.orbit(100.0, 0.0);
  EXPECT_LE(std::abs(camera.yaw()), std::numbers::pi);

  const Eigen::Vector3d eye = camera.eye();
  camera.orbit(std::nan(""), 0.1);
  EXPECT_TRUE(camera.eye().isApprox(eye, 1e-14));
}

TEST(ViewerOrbitCamera, PanMovesTargetPerpendicularToForwardByVisibleHeight) {
  OrbitCamera camera = moved_camera();
  const Eigen::Vector3d target = camera.target(), forward = camera.forward(), right = camera.right();
  const double height = 2.0 * camera.distance() * std::tan(0.5 * camera.fov_y());
  camera.pan(0.25, -0.5);
  const Eigen::Vector3d moved = camera.target() - target;
  EXPECT_NEAR(moved.dot(forward), 0.0, 1e-12);
  EXPECT_NEAR(moved.dot(right), 0.25 * height, 1e-12);
  EXPECT_NEAR(moved.norm(), std::hypot(0.25, 0.5) * height, 1e-12);
  EXPECT_TRUE(camera.forward().isApprox(forward, 1e-14)); // panning does not turn the camera
  // The old target moved left and up on screen by the panned fraction of the viewport.
  const Eigen::Vector3d ndc = camera.project(target, 1.0);
  EXPECT_NEAR(ndc.x(), -0.5, 1e-12);
  EXPECT_NEAR(ndc.y(), 1.0, 1e-12);
}

TEST(ViewerOrbitCamera, ZoomScalesDistanceWithinClampAndIgnoresBadFactors) {
  OrbitCamera camera = fitted_camera();
  const double home = camera.distance();
  camera.zoom(0.5);
  EXPECT_NEAR(camera.distance(), 0.5 * home, 1e-12 * home);
  camera.zoom(1e-9);
  EXPECT_NEAR(camera.distance(), 1e-3 * home, 1e-12 * home);
  EXPECT_TRUE(camera.projection(1.0).allFinite()); // the eye is inside the scene sphere: near stays positive
  EXPECT_GT(camera.project(camera.target(), 1.0).z(), -1.0);
  camera.zoom(1e12);
  EXPECT_NEAR(camera.distance(), 1e3 * home, 1e-12 * home);
  for (const double bad : {0.0, -2.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    camera.zoom(bad);
    EXPECT_NEAR(camera.distance(), 1e3 * home, 1e-12 * home) << bad;
  }
  EXPECT_TRUE(camera.target().isApprox(BOX.center(), 1e-14));
}

TEST(ViewerOrbitCamera, ResetRestoresHomeView) {
  OrbitCamera camera = fitted_camera();
  const Eigen::Vector3d eye = camera.eye(), target = camera.target();
  camera.orbit(0.4, -0.9);
  camera.pan(1.0, 2.0);
  camera.zoom(3.0);
  camera.reset();
  EXPECT_TRUE(camera.eye().isApprox(eye, 1e-14));
  EXPECT_TRUE(camera.target().isApprox(target, 1e-14));
  EXPECT_DOUBLE_EQ(camera.yaw(), -std::numbers::pi / 2 + 0.6);
  EXPECT_DOUBLE_EQ(camera.pitch(), 0.35);
}

TEST(ViewerOrbitCamera, EmptyOrPointBoxGivesTheUnitBoxView) {
  OrbitCamera unit;
  unit.fit(Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.5)));
  OrbitCamera empty;
  empty.fit(Eigen::AlignedBox3d());
  EXPECT_TRUE(empty.eye().isApprox(unit.eye(), 1e-14));
  EXPECT_NEAR(empty.distance(), unit.distance(), 1e-14);

  OrbitCamera infinite;
  infinite.fit(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(HUGE_VAL)));
  EXPECT_TRUE(infinite.eye().isApprox(unit.eye(), 1e-14));

  OrbitCamera point;
  point.fit(Eigen::AlignedBox3d(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(point.target().isApprox(Eigen::Vector3d(1, 2, 3), 1e-14));
  EXPECT_NEAR(point.distance(), unit.distance(), 1e-14);
}

TEST(ViewerOrbitCamera, FieldOfViewIsValidated) {
  OrbitCamera camera;
  camera.set_fov_y(1.2);
  EXPECT_DOUBLE_EQ(camera.fov_y(), 1.2);
  // A wider field of view shows a point off-centre nearer the centre.
  const Eigen::Vector3d p = camera.target() + 0.3 * camera.up();
  const double y_wide = camera.project(p, 1.0).y();
  camera.set_fov_y(0.8);
  EXPECT_LT(y_wide, camera.project(p, 1.0).y());
  EXPECT_THROW(camera.set_fov_y(0.0), InputError);
  EXPECT_THROW(camera.set_fov_y(std::numbers::pi), InputError);
  EXPECT_THROW(camera.set_fov_y(std::nan("")), InputError);
  EXPECT_DOUBLE_EQ(camera.fov_y(), 0.8);
}

} // namespace
} // namespace framesim::viewer
