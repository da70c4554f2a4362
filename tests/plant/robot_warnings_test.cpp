#include "omni/plant/robot_warnings.hpp"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace omni::plant {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

// The fields of the warnings dut gives for c (validated first: warnings are for legal robots).
std::vector<std::string> fields_warned(const RobotConfig& c) {
  validate(c);
  std::vector<std::string> out;
  for (const ConfigWarning& w : plausibility_warnings(c)) {
    out.push_back(w.field);
  }
  return out;
}

std::string text_of(const RobotConfig& c, const std::string& field) {
  for (const ConfigWarning& w : plausibility_warnings(c)) {
    if (w.field == field) {
      return w.text;
    }
  }
  return {};
}

TEST(RobotWarningsTest, APlausibleRobotGivesNone) {
  EXPECT_THAT(fields_warned(RobotConfig{}), IsEmpty());
  RobotConfig lifted;
  lifted.sim.lifted = true;
  EXPECT_THAT(fields_warned(lifted), IsEmpty());
}

TEST(RobotWarningsTest, WheelsLargerThanTheRobotAndAFloorOfIce) {
  // Found by a new-user trial: a 0.3 m wheel (30 mm typed as 0.3) on a 0.09 m base, and mu 0.01,
  // ran without a word.
  RobotConfig c;
  c.geometry.wheel_radius_m = 0.3;
  c.geometry.base_radius_m = 0.09;
  c.chassis.collision_radius_m = 0.35;
  EXPECT_THAT(fields_warned(c), ::testing::Contains("geometry.wheel_radius_m"));
  EXPECT_THAT(text_of(c, "geometry.wheel_radius_m"), HasSubstr("a unit slip?"));
  RobotConfig ice;
  ice.traction.mu = 0.01;
  EXPECT_THAT(fields_warned(ice), ::testing::ElementsAre("traction.mu"));
  ice.sim.lifted = true;  // on a stand the floor does not count
  EXPECT_THAT(fields_warned(ice), IsEmpty());
  ice.sim.lifted = false;
  ice.traction.mu = 0.1;
  EXPECT_THAT(fields_warned(ice), IsEmpty());
}

TEST(RobotWarningsTest, WheelsOutsideTheCollisionCircle) {
  RobotConfig c;
  c.chassis.collision_radius_m = 0.1;  // R = 0.13 m
  EXPECT_THAT(fields_warned(c), ::testing::ElementsAre("geometry.base_radius_m"));
  EXPECT_THAT(text_of(c, "geometry.base_radius_m"), HasSubstr("0.13 m from the centre"));
}

TEST(RobotWarningsTest, AMotorThatCannotStartItsWheels) {
  RobotConfig c;
  c.sim.battery_v = 0.3;  // stall eta K V / R = 0.7 x 0.54 x 0.3 / 8 = 0.0142 N m < 0.02 N m dry
  EXPECT_THAT(fields_warned(c), ::testing::Contains("motor"));
  EXPECT_THAT(text_of(c, "motor"), HasSubstr("stall torque 0.01418 N m"));
  // On the floor the rolling resistance counts too: 0.06 x (3 x 9.80665 / 3) x 0.051 = 0.0300 N m
  // besides the 0.02 N m dry friction; 1.5 V gives 0.7 x 0.54 x 1.5 / 8 = 0.0709 N m, enough...
  c.sim.battery_v = 1.5;
  EXPECT_THAT(fields_warned(c), Not(::testing::Contains("motor")));
  c.traction.rolling_resistance = 0.15;  // ... 0.02 + 0.075 = 0.095 N m is not
  EXPECT_THAT(fields_warned(c), ::testing::Contains("motor"));
  c.sim.lifted = true;  // on a stand there is no rolling resistance
  EXPECT_THAT(fields_warned(c), Not(::testing::Contains("motor")));
}

TEST(RobotWarningsTest, AnEncoderTooCoarseForThePi) {
  RobotConfig c;
  c.encoder.counts_per_rev = 11.0;  // the motor's pulses without the gear ratio
  // 20.4 rad/s x 0.015 s x 11 / (2 pi) = 0.54 counts per period
  EXPECT_THAT(fields_warned(c), ::testing::ElementsAre("encoder"));
  EXPECT_THAT(text_of(c, "encoder"), HasSubstr("gives 0.5357 counts per firmware period"));
  c.encoder.counts_per_rev = 62.0;  // 3.02 counts per period: coarse but workable
  EXPECT_THAT(fields_warned(c), IsEmpty());
}

TEST(RobotWarningsTest, APwmLimitBeyondFullScale) {
  RobotConfig c;
  c.motor.pwm_full_scale = 100.0;  // a driver that takes percent; the limit is still 255
  EXPECT_THAT(fields_warned(c), ::testing::ElementsAre("firmware.pwm_limit"));
}

TEST(RobotWarningsTest, AWatchdogShorterThanAPeriod) {
  RobotConfig c;
  c.firmware.command_timeout_s = 0.01;  // the period is 0.015 s
  EXPECT_THAT(fields_warned(c), ::testing::ElementsAre("firmware.command_timeout_s"));
  c.firmware.command_timeout_s = 0.0;  // off
  EXPECT_THAT(fields_warned(c), IsEmpty());
}

TEST(RobotWarningsTest, TrackerGainsTooHighForTheWheelsLag) {
  RobotConfig c;
  c.motion.k_position_per_s = 2.5;  // x lead 0.6 s = 1.5: the edge, not beyond it
  EXPECT_THAT(fields_warned(c), IsEmpty());
  c.motion.k_position_per_s = 3.0;  // 1.8: gotos timed out on the paper's robot
  c.motion.k_heading_per_s = 40.0;
  EXPECT_THAT(fields_warned(c), ::testing::ElementsAre("motion.k_position_per_s", "motion.k_heading_per_s"));
  c.motion.lead_s = 0.0;  // no lag stated: only the per-tick rule of validate() applies
  EXPECT_THAT(fields_warned(c), IsEmpty());
}

}  // namespace
}  // namespace omni::plant
