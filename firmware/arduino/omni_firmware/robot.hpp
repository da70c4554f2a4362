#pragma once
// The paper robot's numbers for the firmware (robots/paper.yaml), written by `omni-bench
// sketch-config`. The twist map is omni::OmniKinematics::inverse_matrix() for r = 0.051 m,
// R = 0.13 m, wheels at 0, 120, 240 deg: row i = (1/r) (-sin a_i, cos a_i, R). The odometry map is
// its forward_matrix() times 2 pi / 550 (radians a count); the motion settings are the file's
// motion: section at the 15 ms period, each limit 70 % of Table 3's (motion.margin 0.3).
// tests/firmware/arduino_robot_test checks these numbers against the core library, so they cannot
// drift from it.

#include "src/omni/firmware/firmware_core.hpp"

namespace robot {

inline omni::firmware::FirmwareConfig<float> firmware_config() {
  omni::firmware::FirmwareConfig<float> c;
  c.period_s = 0.015f;
  c.kp = 0.1f;
  c.ki = 0.3f;
  c.cut_at_zero_setpoint = true;
  c.pwm_limit = 255;
  c.counts_per_rev = 550.0f;  // 11 pulses per motor turn x 50
  c.command_timeout_s = 0.5f;
  c.max_wheel_speed_rad_s = 30.0f;
  const float m[3][3] = {{-0.0f, 19.607843f, 2.5490196f},
                         {-16.98089f, -9.803922f, 2.5490196f},
                         {16.98089f, -9.803922f, 2.5490196f}};
  const float odo[3][3] = {{1.4346144e-19f, -0.00033637733f, 0.00033637733f},
                           {0.0003884151f, -0.00019420755f, -0.00019420755f},
                           {0.0014939042f, 0.0014939042f, 0.0014939042f}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      c.twist_map.m[i][j] = m[i][j];
      c.odometry_map.m[i][j] = odo[i][j];
    }
  }
  c.motion.limits.v_max = 0.791f;  // m/s
  c.motion.limits.a_max = 0.6083f;  // m/s^2
  c.motion.limits.omega_max = 5.25f;  // rad/s
  c.motion.limits.alpha_max = 4.641f;  // rad/s^2
  c.motion.gains.k_position = 1.0f;  // 1/s
  c.motion.gains.k_heading = 1.0f;  // 1/s
  c.motion.lead_s = 0.6f;
  c.motion.replan_threshold_m = 0.3f;
  c.motion.period_s = 0.015f;
  return c;
}

}  // namespace robot
