#include "omni/bench/kinematics_check.hpp"

#include <algorithm>
#include <cmath>

namespace omni::bench {

KinematicsCheck check_kinematics(const OmniKinematics& kinematics, const Twist2& twist_W,
                                 double theta_rad) {
  KinematicsCheck out;
  out.twist_W = twist_W;
  out.theta_rad = theta_rad;
  out.wheel_speeds_rad_s = kinematics.wheel_speeds_from_world(twist_W, theta_rad);
  out.twist_recovered_W =
      body_to_world(kinematics.body_twist(out.wheel_speeds_rad_s), theta_rad);
  out.printed_wheel_speeds_rad_s =
      paper_printed::wheel_speeds(kinematics.geometry(), twist_W, theta_rad);
  out.printed_twist_recovered =
      paper_printed::body_twist(kinematics.geometry(), out.printed_wheel_speeds_rad_s);
  out.round_trip_error = (out.twist_recovered_W.vector() - twist_W.vector()).cwiseAbs().maxCoeff();
  return out;
}

}  // namespace omni::bench
