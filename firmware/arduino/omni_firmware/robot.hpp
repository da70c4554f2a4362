#pragma once
// The paper robot's numbers for the firmware (robots/paper.yaml). The 3x3 matrix is
// omni::OmniKinematics::inverse_matrix() for r = 0.051 m, R = 0.13 m, wheels at 0, 120, 240 deg:
// row i = (1/r) (-sin a_i, cos a_i, R). tests/firmware/arduino_robot_test checks these numbers
// against the core library, so they cannot drift from it.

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
                         {-16.980890f, -9.8039216f, 2.5490196f},
                         {16.980890f, -9.8039216f, 2.5490196f}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      c.twist_map.m[i][j] = m[i][j];
    }
  }
  return c;
}

}  // namespace robot
