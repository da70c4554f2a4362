// The Arduino sketch's robot numbers (firmware/arduino/omni_firmware/robot.hpp) against the core
// library: the matrix is the paper robot's inverse kinematics, the rest robots/paper.yaml's.

#include "robot.hpp"

#include <gtest/gtest.h>

#include "omni/core/kinematics.hpp"
#include "omni/plant/robot_config.hpp"

namespace {

TEST(ArduinoRobotTest, MatrixIsTheCoreInverseKinematics) {
  const omni::OmniKinematics kin;
  const auto c = robot::firmware_config();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      // The sketch prints 8 significant digits as floats: ulp(19.6f) = 1.9e-6, within 1e-5.
      EXPECT_NEAR(c.twist_map.m[i][j], kin.inverse_matrix()(i, j), 1e-5) << i << "," << j;
    }
  }
}

TEST(ArduinoRobotTest, SettingsAreThePaperRobots) {
  const omni::plant::RobotConfig paper;
  const auto c = robot::firmware_config();
  EXPECT_FLOAT_EQ(c.period_s, static_cast<float>(paper.firmware.period_s));
  EXPECT_FLOAT_EQ(c.kp, static_cast<float>(paper.firmware.kp));
  EXPECT_FLOAT_EQ(c.ki, static_cast<float>(paper.firmware.ki));
  EXPECT_FLOAT_EQ(c.counts_per_rev, static_cast<float>(paper.counts_per_rev()));
  EXPECT_FLOAT_EQ(c.command_timeout_s, static_cast<float>(paper.firmware.command_timeout_s));
  EXPECT_EQ(c.pwm_limit, paper.firmware.pwm_limit);
  using Core = omni::firmware::FirmwareCore<float, int>;  // check() needs no HAL
  EXPECT_EQ(Core::check(c), omni::firmware::FirmwareConfigError::kNone);
}

}  // namespace
