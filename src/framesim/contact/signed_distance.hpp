#pragma once
/// The signed distance of a point to an obstacle's surface with its first two derivatives, and the rigid prescribed
/// motion of a kinematic obstacle: the plain values the contact stage hands between obstacles and barrier terms.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/core/error.hpp"

namespace framesim::contact {

/// Signed distance of one point to an obstacle's surface, with its gradient and Hessian with respect to the point.
struct SignedDistance {
  double value = 0.0;                                 ///< metres: > 0 outside the obstacle (where bodies live)
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero(); ///< ∂value/∂x, unit length where the SDF is exact
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();  ///< ∂²value/∂x², 1/m, symmetric
};

/// Rigid prescribed motion of an obstacle. At time t (seconds) with the ramp factor s = clamp(t / duration, 0, 1)
/// (s = 1 when duration <= 0), a point at rest position p is at
///   x(p, t) = R(s·angle, axis) (p − origin) + origin + s·translation + velocity·t,
/// a rotation about the axis through `origin` and a translation, both ramped in linearly over `duration`, plus a
/// constant velocity that is not ramped. Times before 0 are treated as 0.
struct RigidMotion {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero(); ///< metres at full ramp
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       ///< rotation axis (any length > 0 when angle != 0)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      ///< a point on the rotation axis, metres
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    ///< m/s, for all t >= 0, independent of the ramp
  double angle = 0.0;                                    ///< radians at full ramp (right-handed about axis)
  double duration = 0.0;                                 ///< ramp seconds; <= 0: the full motion at once

  /// True when the motion moves nothing at any time (zero translation, angle and velocity).
  [[nodiscard]] bool is_static() const { return translation.isZero(0.0) && angle == 0.0 && velocity.isZero(0.0); }

  /// Ramp factor s(t) in [0, 1] (dimensionless) at time `time` (seconds).
  [[nodiscard]] double ramp(double time) const {
    if (duration <= 0.0)
      return 1.0;
    return std::clamp(time / duration, 0.0, 1.0);
  }

  /// Rotation R(t) (3 by 3, orthonormal, det 1) at time `time` (seconds).
  /// Precondition (FRAMESIM_CHECK): axis != 0 when angle != 0 (validate() reports it as bad input).
  [[nodiscard]] Eigen::Matrix3d rotation(double time) const {
    if (angle == 0.0)
      return Eigen::Matrix3d::Identity();
    const double length = axis.norm();
    FRAMESIM_CHECK(length > 0.0, "rigid motion: rotation axis is zero with angle {}", angle);
    return Eigen::AngleAxisd(ramp(time) * angle, axis / length).toRotationMatrix();
  }

  /// Translation c(t) (metres) such that x(p, t) = rotation(t)·p + c(t).
  [[nodiscard]] Eigen::Vector3d translation_at(double time) const {
    const Eigen::Matrix3d r = rotation(time);
    return origin - r * origin + ramp(time) * translation + std::max(time, 0.0) * velocity;
  }

  /// Position (metres) at time `time` (seconds) of the material point at rest position `p` (metres).
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& p, double time) const {
    return rotation(time) * p + translation_at(time);
  }

  /// Throws framesim::InputError when a value is not finite or the axis is zero while the angle is not.
  void validate() const {
    const bool finite = translation.allFinite() && axis.allFinite() && origin.allFinite() && velocity.allFinite() &&
                        std::isfinite(angle) && std::isfinite(duration);
    if (!finite)
      throw InputError(fmt::format("obstacle motion: translation ({}, {}, {}), axis ({}, {}, {}), origin ({}, {}, {}), "
                                   "velocity ({}, {}, {}), angle {}, duration {}: all must be finite",
                                   translation.x(), translation.y(), translation.z(), axis.x(), axis.y(), axis.z(),
                                   origin.x(), origin.y(), origin.z(), velocity.x(), velocity.y(), velocity.z(), angle,
                                   duration));
    if (angle != 0.0 && !(axis.norm() > 0.0))
      throw InputError(
          fmt::format("obstacle motion: rotation axis (0, 0, 0) with angle {}: the axis must be non-zero", angle));
  }
};

} // namespace framesim::contact
