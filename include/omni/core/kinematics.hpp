#pragma once
// Inverse and forward kinematics of a three-omni-wheel robot (paper sections 3.1, 3.2, 4.2).
//
// Convention (docs/kinematics.md): body frame B with x_B forward of wheel 1's axis line, y_B to the
// left, z up; wheel i sits at angle alpha_i counter-clockwise from x_B, at distance R from the centre,
// and drives along d_i = (-sin alpha_i, cos alpha_i) rotated by its mounting offset delta_i.
// A positive wheel speed pushes the chassis along d_i (and turns it counter-clockwise).
//
// Inverse kinematics (paper eq. 2 at heading 0), one row per wheel:
//   phi_dot_i = (1/r_i) (-sin(alpha_i + delta_i) vx + cos(alpha_i + delta_i) vy + R cos(delta_i) omega)
// Forward kinematics (paper eqs. 3-5) is the exact matrix inverse of that map.

#include <array>
#include <cstddef>
#include <numbers>
#include <optional>

#include <Eigen/Core>

#include "omni/core/se2.hpp"

namespace omni {

/// Number of wheels of the platform. The map between wheel speeds and body twist is square.
inline constexpr int kNumWheels = 3;

/// One value per wheel, in wheel order 1, 2, 3 (rad/s for speeds, rad for angles).
using WheelVector = Eigen::Vector3d;

/// Geometry of a three-omni-wheel base. Defaults: the paper's robot (r = 0.051 m, R = 0.13 m,
/// wheels at 0, 120 and 240 deg).
struct OmniGeometry {
  double wheel_radius_m = 0.051;  ///< nominal wheel radius r, m; allowed (0, 1]
  double base_radius_m = 0.13;    ///< centre to wheel contact, R (the paper's l), m; allowed (0, 10]
  /// Wheel positions alpha_i, rad, counter-clockwise from x_B; finite, at least 1 deg apart.
  std::array<double, kNumWheels> wheel_angles_rad{deg_to_rad(0.0), deg_to_rad(120.0),
                                                  deg_to_rad(240.0)};
  /// Optional per-wheel radii r_i, m, replacing wheel_radius_m wheel by wheel; each in (0, 1].
  std::optional<std::array<double, kNumWheels>> wheel_radii_m;
  /// Mounting error delta_i of each drive direction from the tangent, rad; each in [-0.1745, 0.1745]
  /// (10 deg).
  std::array<double, kNumWheels> mount_offsets_rad{0.0, 0.0, 0.0};

  /// The radius of wheel i (0-based): wheel_radii_m[i] when given, else wheel_radius_m.
  [[nodiscard]] double radius_of(int i) const noexcept {
    return wheel_radii_m ? (*wheel_radii_m)[static_cast<std::size_t>(i)] : wheel_radius_m;
  }
};

/// Largest allowed condition number of the unit-free wheel matrix (rows d_i, cos(delta_i)).
inline constexpr double kMaxGeometryConditionNumber = 100.0;
/// Largest wheel radius (nominal and per wheel) and base radius validate() allows, m: (0, max].
inline constexpr double kMaxWheelRadiusM = 1.0;
inline constexpr double kMaxBaseRadiusM = 10.0;
/// Wheel angles are in [-max, max] rad: one turn either way (beyond it an angle is a typo).
inline constexpr double kMaxWheelAngleRad = 2.0 * std::numbers::pi;

/// Checks every rule of OmniGeometry.
/// @throws std::invalid_argument naming the field, its value and the allowed range.
void validate(const OmniGeometry& geometry);

/// The kinematic maps of one validated geometry, computed once. Immutable, cheap to copy.
class OmniKinematics {
 public:
  /// @throws std::invalid_argument if the geometry breaks a rule of validate().
  explicit OmniKinematics(const OmniGeometry& geometry = {});

  [[nodiscard]] const OmniGeometry& geometry() const noexcept { return geometry_; }

  /// Wheel speeds (rad/s) for a body twist: phi_dot = M twist_B (paper eq. 2 at heading 0).
  [[nodiscard]] WheelVector wheel_speeds(const Twist2& twist_B) const noexcept;

  /// Wheel speeds (rad/s) for a world twist at heading theta_rad: phi_dot = M Rot(theta)^T twist_W
  /// (paper eq. 1 with the rotation in place of its diag(cos, cos, 1), see docs/kinematics.md).
  [[nodiscard]] WheelVector wheel_speeds_from_world(const Twist2& twist_W,
                                                    double theta_rad) const noexcept;

  /// Body twist from wheel speeds (rad/s): twist_B = M^-1 phi_dot (paper eqs. 3-5, sign of eq. 5
  /// corrected). The exact inverse of wheel_speeds(). Also maps wheel angle increments (rad) to the
  /// body displacement (m, m, rad) of the same interval.
  [[nodiscard]] Twist2 body_twist(const WheelVector& wheel_speeds) const noexcept;

  /// M: wheel speeds = M * (vx, vy, omega)_B. Row i = (1/r_i) (-sin(a_i + d_i), cos(a_i + d_i),
  /// R cos(d_i)). This is the matrix the firmware receives as plain numbers.
  [[nodiscard]] const Eigen::Matrix3d& inverse_matrix() const noexcept { return inverse_; }

  /// M^-1: (vx, vy, omega)_B = M^-1 * wheel speeds.
  [[nodiscard]] const Eigen::Matrix3d& forward_matrix() const noexcept { return forward_; }

 private:
  OmniGeometry geometry_;
  Eigen::Matrix3d inverse_;
  Eigen::Matrix3d forward_;
};

/// The paper's equations exactly as printed, kept so that a user can see where they differ from the
/// correct forms above. Only the nominal radius wheel_radius_m and base_radius_m are used; the
/// forward equations (3)-(5) are those of the 0/120/240 deg layout.
namespace paper_printed {

/// Paper eq. (1)/(2) as printed: phi_dot = (1/r) A(theta) diag(cos theta, cos theta, 1) (vx, vy, omega),
/// rows of A(theta) = (-sin(theta + alpha_i), cos(theta + alpha_i), R). Equal to the correct world form
/// at theta = 0; at theta = 90 deg it predicts no wheel motion for any translation.
[[nodiscard]] WheelVector wheel_speeds(const OmniGeometry& geometry, const Twist2& twist,
                                       double theta_rad) noexcept;

/// Paper eqs. (3)-(5) as printed, with eq. (5)'s sign: omega = r/(3R) (-phi1 - phi2 - phi3), which
/// inverts the +R omega of eq. (2) with the wrong sign.
[[nodiscard]] Twist2 body_twist(const OmniGeometry& geometry, const WheelVector& wheel_speeds) noexcept;

}  // namespace paper_printed

}  // namespace omni
