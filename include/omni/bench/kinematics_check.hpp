#pragma once
// The paper's section 4.2 verification: wheel speeds from the inverse kinematics for a chosen twist,
// and the twist recovered from them by the forward kinematics, beside the paper's printed equations.

#include "omni/core/kinematics.hpp"
#include "omni/core/se2.hpp"

namespace omni::bench {

/// What the check computes for one world twist at one heading.
struct KinematicsCheck {
  Twist2 twist_W;                     ///< the twist asked for, world frame
  double theta_rad = 0.0;             ///< heading of the robot
  WheelVector wheel_speeds_rad_s;     ///< eq. 1 with the rotation corrected
  Twist2 twist_recovered_W;           ///< forward kinematics of wheel_speeds_rad_s, back in W
  WheelVector printed_wheel_speeds_rad_s;  ///< eq. 1 as printed (diag(cos, cos, 1))
  Twist2 printed_twist_recovered;     ///< eqs. 3-5 as printed, applied to printed_wheel_speeds_rad_s
  double round_trip_error = 0.0;      ///< max |twist_recovered_W - twist_W| over the three components
};

/// Runs the section 4.2 check. With the defaults it is the paper's case:
/// (0.5 m/s, 0, 0) at heading 0 -> wheel speeds (0, -8.49, 8.49) rad/s -> (0.5, 0, 0).
[[nodiscard]] KinematicsCheck check_kinematics(const OmniKinematics& kinematics,
                                               const Twist2& twist_W, double theta_rad);

}  // namespace omni::bench
