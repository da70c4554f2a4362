#pragma once
// SE(2) pose and twist for a planar robot, and exact integration of a constant twist.
//
// Frames follow a light monogram notation: X_WB is the pose of body frame B in world frame W;
// twist_B is a twist expressed in B, twist_W the same motion expressed in W. Both frames are
// right-handed, z up, angles counter-clockwise positive (docs/kinematics.md).

#include <Eigen/Core>

namespace omni {

/// Planar velocity: linear (vx, vy) in m/s and angular omega in rad/s, in the frame its name says.
struct Twist2 {
  double vx = 0.0;     ///< m/s
  double vy = 0.0;     ///< m/s
  double omega = 0.0;  ///< rad/s

  /// The twist as the column (vx, vy, omega).
  [[nodiscard]] Eigen::Vector3d vector() const noexcept { return {vx, vy, omega}; }
  /// The twist from the column (vx, vy, omega).
  [[nodiscard]] static Twist2 from_vector(const Eigen::Vector3d& v) noexcept {
    return {v.x(), v.y(), v.z()};
  }
};

/// Planar pose: position (x, y) in m and heading theta in rad of one frame in another.
struct Pose2 {
  double x = 0.0;      ///< m
  double y = 0.0;      ///< m
  double theta = 0.0;  ///< rad, not wrapped (a pose may record whole turns)
};

/// Degrees to radians, deg * (pi / 180): the one conversion used everywhere (files, defaults, CLI), so
/// that 120 deg is the same double wherever it comes from.
[[nodiscard]] constexpr double deg_to_rad(double deg) noexcept { return deg * (3.14159265358979323846 / 180.0); }
/// Radians to degrees, rad * (180 / pi).
[[nodiscard]] constexpr double rad_to_deg(double rad) noexcept { return rad * (180.0 / 3.14159265358979323846); }

/// Wraps an angle into (-pi, pi].
[[nodiscard]] double wrap_angle(double angle_rad) noexcept;

/// The rotation by angle_rad: Rot(a) = [[cos a, -sin a], [sin a, cos a]].
[[nodiscard]] Eigen::Matrix2d rotation(double angle_rad) noexcept;

/// Body twist to world twist at heading theta_rad (paper eqs. 6-7):
/// vx_W = vx_B cos(theta) - vy_B sin(theta), vy_W = vx_B sin(theta) + vy_B cos(theta), omega equal.
[[nodiscard]] Twist2 body_to_world(const Twist2& twist_B, double theta_rad) noexcept;

/// World twist to body twist at heading theta_rad: the inverse of body_to_world, Rot(theta)^T.
[[nodiscard]] Twist2 world_to_body(const Twist2& twist_W, double theta_rad) noexcept;

/// Pose composition X_AC = X_AB * X_BC.
[[nodiscard]] Pose2 compose(const Pose2& X_AB, const Pose2& X_BC) noexcept;

/// Pose inverse X_BA of X_AB.
[[nodiscard]] Pose2 inverse(const Pose2& X_AB) noexcept;

/// Displacement in frame B of a constant body twist held for h_s seconds (the SE(2) exponential):
/// with phi = omega h, returns (dx, dy, phi) where [dx, dy] = V(phi) [vx, vy] h and
/// V(phi) = (1/phi) [[sin phi, -(1 - cos phi)], [1 - cos phi, sin phi]], V -> I as phi -> 0
/// (a series is used for |phi| < 1e-4, exact to double precision).
[[nodiscard]] Pose2 exp_twist(const Twist2& twist_B, double h_s) noexcept;

/// Pose after holding the body twist twist_B constant for h_s seconds from X_WB: X_WB * exp(twist h).
/// Exact for any h (it replaces the paper's eqs. 8-10, which hold only without rotation).
[[nodiscard]] Pose2 integrate(const Pose2& X_WB, const Twist2& twist_B, double h_s) noexcept;

}  // namespace omni
