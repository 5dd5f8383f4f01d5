#pragma once
/// The viewer's orbit camera: a target point, a distance and two angles, with world up = +z.
///
/// Conventions (OpenGL): the camera looks down −z in eye space; normalised device coordinates (NDC) are x right,
/// y up, both in [−1, 1] across the viewport, and depth in [−1, 1] from the near to the far plane. Angles are in
/// radians, lengths in the scene's unit (metres).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace framesim::viewer {

class OrbitCamera {
public:
  /// A half-line from `origin` along the unit vector `direction`.
  struct Ray {
    Eigen::Vector3d origin;
    Eigen::Vector3d direction;
  };

  /// A camera fitted to the unit box centred at the origin (as fit() of an empty box).
  OrbitCamera();

  /// Frames `box`: target = box centre, distance such that the box's bounding sphere fills the vertical field of
  /// view with a 10% margin, yaw = −π/2 + 0.6 (looking roughly along +y, a little from the side), pitch = 0.35 (looking
  /// down a little). Remembers this as the home view of reset() and the scene sphere for projection()'s clip planes.
  /// An empty or non-finite box is treated as the unit box centred at the origin; a box of zero extent
  /// gets the unit box's radius.
  void fit(const Eigen::AlignedBox3d& box);

  /// Returns to the home view of the last fit().
  void reset();

  /// Rotates the eye about the target by `dyaw` (about +z) and `dpitch` (radians; positive looks further down).
  /// The pitch is clamped to ±(π/2 − 0.01) so the view never flips over the pole. Non-finite input is ignored.
  void orbit(double dyaw, double dpitch);

  /// Moves the target (and the eye with it) in the view plane: by `dx` along right() and `dy` along up(), both in
  /// units of the visible height at the target distance (2·distance·tan(fov_y/2)). Non-finite input is ignored.
  void pan(double dx, double dy);

  /// Multiplies the distance by `factor` (> 1 moves away), clamped to [1e-3, 1e3] × the home distance.
  /// A factor ≤ 0 or non-finite is ignored.
  void zoom(double factor);

  /// Sets the vertical field of view in radians. Throws InputError unless 0 < `fov_y` < π.
  void set_fov_y(double fov_y);

  /// Eye position: target − distance · forward().
  Eigen::Vector3d eye() const;
  /// Unit viewing direction, eye → target.
  Eigen::Vector3d forward() const;
  /// Unit screen-right direction: forward() × z, normalised (horizontal).
  Eigen::Vector3d right() const;
  /// Unit screen-up direction: right() × forward(); (right, up, −forward) is right-handed and orthonormal.
  Eigen::Vector3d up() const;

  const Eigen::Vector3d& target() const { return m_target; }
  double distance() const { return m_distance; }
  /// Azimuth of the eye about the target, radians from +x towards +y, wrapped to [−π, π].
  double yaw() const { return m_yaw; }
  /// Elevation of the eye above the target, radians; positive looks down.
  double pitch() const { return m_pitch; }
  /// Vertical field of view, radians (0.8 unless set_fov_y() changed it).
  double fov_y() const { return m_fov_y; }
  /// Radius of the bounding sphere fitted by the last fit().
  double scene_radius() const { return m_scene_radius; }

  /// World → eye transform (4 by 4, OpenGL convention: the eye at the origin looking down −z, y up).
  Eigen::Matrix4f view() const;

  /// OpenGL perspective projection (4 by 4, depth to [−1, 1]) for the viewport aspect ratio `aspect` (width /
  /// height, > 0). Near and far planes enclose the fitted scene sphere whenever the eye is outside it: far =
  /// max(depth, 0) + 2·radius and near = max((depth − radius)/2, 1e-4·far), where depth is the distance of the
  /// sphere's centre along forward(); so panning, orbiting and zooming never clip the scene.
  Eigen::Matrix4f projection(double aspect) const;

  /// The ray from the eye through the NDC point (`x_ndc`, `y_ndc`) of a viewport with aspect ratio `aspect`.
  Ray ray(double x_ndc, double y_ndc, double aspect) const;

  /// NDC (x, y, depth) of the world point `p` under projection(aspect) · view(), computed in double precision.
  /// Points behind the eye come out mirrored; callers that care check (p − eye()) · forward() > 0 first.
  Eigen::Vector3d project(const Eigen::Vector3d& p, double aspect) const;

  /// Where the ray through the NDC point meets the plane through `anchor` perpendicular to forward(): the point a
  /// grabbed `anchor` is dragged to when the mouse is at (`x_ndc`, `y_ndc`).
  Eigen::Vector3d view_plane_point(const Eigen::Vector3d& anchor, double x_ndc, double y_ndc, double aspect) const;

private:
  Eigen::Matrix4d view_matrix() const;
  Eigen::Matrix4d projection_matrix(double aspect) const;

  Eigen::Vector3d m_target = Eigen::Vector3d::Zero();
  double m_distance = 1.0;
  double m_yaw = 0.0;
  double m_pitch = 0.0;
  double m_fov_y = 0.8;

  Eigen::Vector3d m_home_target = Eigen::Vector3d::Zero();
  double m_home_distance = 1.0;
  Eigen::Vector3d m_scene_centre = Eigen::Vector3d::Zero();
  double m_scene_radius = 1.0;
};

} // namespace framesim::viewer
