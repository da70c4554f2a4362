// The Arduino sketch's robot numbers (firmware/arduino/omni_firmware/robot.hpp) against the core
// library: the twist map is the paper robot's inverse kinematics, the odometry map its forward
// kinematics per encoder count, the rest robots/paper.yaml's (its motion: section at the period).

#include "robot.hpp"

#include <gtest/gtest.h>

#include <numbers>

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

TEST(ArduinoRobotTest, OdometryMapIsTheCoreForwardKinematicsPerCount) {
  const omni::OmniKinematics kin;
  const omni::plant::RobotConfig paper;
  const auto c = robot::firmware_config();
  // As make_firmware_config scales it: metres (radians) of body motion per count.
  const double radians_per_count = 2.0 * std::numbers::pi / paper.counts_per_rev();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double expected = kin.forward_matrix()(i, j) * radians_per_count;
      // Entries up to r / 3R = 0.131 (omega per wheel rad/s) x 2 pi / 550 = 1.5e-3; a float keeps
      // 6e-8 of that (9e-11), within 1e-9.
      EXPECT_NEAR(c.odometry_map.m[i][j], expected, 1e-9) << i << "," << j;
    }
  }
}

TEST(ArduinoRobotTest, MotionSettingsAreThePaperRobotsAtThePeriod) {
  const omni::plant::RobotConfig paper;
  const auto c = robot::firmware_config();
  const auto expected = paper.motion.follower<float>(paper.firmware.period_s);
  // 0.7 x Table 3: 0.791 m/s, 0.6083 m/s^2, 5.25 rad/s, 4.641 rad/s^2.
  EXPECT_FLOAT_EQ(c.motion.limits.v_max, expected.limits.v_max);
  EXPECT_FLOAT_EQ(c.motion.limits.a_max, expected.limits.a_max);
  EXPECT_FLOAT_EQ(c.motion.limits.omega_max, expected.limits.omega_max);
  EXPECT_FLOAT_EQ(c.motion.limits.alpha_max, expected.limits.alpha_max);
  EXPECT_FLOAT_EQ(c.motion.gains.k_position, expected.gains.k_position);
  EXPECT_FLOAT_EQ(c.motion.gains.k_heading, expected.gains.k_heading);
  EXPECT_FLOAT_EQ(c.motion.lead_s, expected.lead_s);
  EXPECT_FLOAT_EQ(c.motion.replan_threshold_m, expected.replan_threshold_m);
  EXPECT_FLOAT_EQ(c.motion.period_s, static_cast<float>(paper.firmware.period_s));
  EXPECT_FALSE(omni::firmware::motion_off(c.motion));  // the motion modes are on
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
  EXPECT_EQ(c.cut_at_zero_setpoint, paper.firmware.cut_at_zero_setpoint);
  EXPECT_FLOAT_EQ(c.max_wheel_speed_rad_s, static_cast<float>(paper.firmware.max_wheel_speed_rad_s));
  using Core = omni::firmware::FirmwareCore<float, int>;  // check() needs no HAL
  EXPECT_EQ(Core::check(c), omni::firmware::FirmwareConfigError::kNone);
}

}  // namespace
