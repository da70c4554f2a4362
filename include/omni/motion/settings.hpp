#pragma once
// What a robot's motion control keeps to and how hard it corrects: the robot file's `motion:`
// section (docs/robot-config.md), read by the bench for the tracker it runs. Plain numbers with the
// paper robot's values as defaults (Table 3's first method, and gains chosen on the simulated
// robot: docs/motion.md).

#include "follower.hpp"

namespace omni {
namespace motion {

struct Settings {
  double top_speed_mps = 1.13;                  ///< Table 3, maximum linear velocity; (0, 100] m/s
  double top_acceleration_mps2 = 0.869;         ///< Table 3, maximum linear acceleration; (0, 100]
  double top_turn_rate_rad_s = 7.5;             ///< Table 3, maximum angular velocity; (0, 1000]
  double top_angular_acceleration_rad_s2 = 6.63;  ///< Table 3, maximum angular acceleration
  double margin = 0.3;          ///< plans keep (1 - margin) of each top value; [0, 0.95]
  double k_position_per_s = 1.0;  ///< tracker gain on the position error; [0, 50] 1/s
  double k_heading_per_s = 1.0;   ///< tracker gain on the heading error; [0, 50] 1/s
  double lead_s = 0.6;   ///< the feedforward velocity is the reference's this far ahead: the lag of
                         ///< the wheels' velocity loop (Table 1's PI rises in 1 s); [0, 5] s
  double replan_threshold_m = 0.3;  ///< a goal or intercept is planned again from the estimate
                                    ///< when the reference is this far from it; (0, 100] m

  /// The limits plans keep: (1 - margin) x each top value.
  Limits<double> limits() const {
    const double keep = 1.0 - margin;
    const Limits<double> out = {keep * top_speed_mps, keep * top_acceleration_mps2,
                                keep * top_turn_rate_rad_s, keep * top_angular_acceleration_rad_s2};
    return out;
  }
  TrackerGains<double> gains() const {
    const TrackerGains<double> out = {k_position_per_s, k_heading_per_s};
    return out;
  }
  /// What a Follower runs with, for twists held period_s: the bench's tracker and the firmware's.
  template <typename Scalar>
  FollowerConfig<Scalar> follower(double period_s) const {
    const Limits<double> l = limits();
    FollowerConfig<Scalar> out;
    out.limits.v_max = static_cast<Scalar>(l.v_max);
    out.limits.a_max = static_cast<Scalar>(l.a_max);
    out.limits.omega_max = static_cast<Scalar>(l.omega_max);
    out.limits.alpha_max = static_cast<Scalar>(l.alpha_max);
    out.gains.k_position = static_cast<Scalar>(k_position_per_s);
    out.gains.k_heading = static_cast<Scalar>(k_heading_per_s);
    out.lead_s = static_cast<Scalar>(lead_s);
    out.replan_threshold_m = static_cast<Scalar>(replan_threshold_m);
    out.period_s = static_cast<Scalar>(period_s);
    return out;
  }
};

}  // namespace motion
}  // namespace omni
