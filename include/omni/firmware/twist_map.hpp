#pragma once
// Body twist to wheel speed setpoints on the robot, through the 3x3 inverse-kinematics matrix that
// omni::OmniKinematics::inverse_matrix() computes on the host from the geometry. The firmware holds
// only these nine numbers: it needs no trigonometry and no linear-algebra library.

#include "portable.hpp"

namespace omni {
namespace firmware {

/// wheel_i = sum_j m[i][j] twist_j, twist = (vx m/s, vy m/s, omega rad/s) in the body frame,
/// wheel speeds in rad/s (paper eq. 2).
template <typename Scalar>
struct TwistMap {
  Scalar m[3][3];

  /// Writes the three wheel speeds for a body twist.
  void apply(Scalar vx, Scalar vy, Scalar omega, Scalar wheel_rad_s[3]) const noexcept {
    for (int i = 0; i < 3; ++i) {
      wheel_rad_s[i] = m[i][0] * vx + m[i][1] * vy + m[i][2] * omega;
    }
  }
};

}  // namespace firmware
}  // namespace omni
