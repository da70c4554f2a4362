// The values a fit may free, by their robot-file keys: each reaches its member of the
// configuration (per wheel where the key is per wheel), carries the robot file's range, and every
// bad key is refused by name.
#include "omni/plant/free_parameters.hpp"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace omni::plant {
namespace {

using ::testing::HasSubstr;

std::string refusal(const std::vector<std::string>& keys) {
  try {
    (void)free_parameters(keys);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "not refused";
}

TEST(FreeParametersTest, EachKeyReachesItsMemberWithTheRobotFilesRange) {
  const std::vector<std::string> keys{"tolerances.motor_constant_scale", "chassis.yaw_inertia_kg_m2",
                                      "tolerances.wheel_radius_scale[2]", "motor.coulomb_friction_nm"};
  const std::vector<FreeParameter> dut = free_parameters(keys);
  ASSERT_EQ(dut.size(), 6u);
  EXPECT_EQ(dut[0].key, "tolerances.motor_constant_scale[1]");
  EXPECT_EQ(dut[2].key, "tolerances.motor_constant_scale[3]");
  EXPECT_EQ(dut[3].key, "chassis.yaw_inertia_kg_m2");
  EXPECT_EQ(dut[4].key, "tolerances.wheel_radius_scale[2]");
  EXPECT_EQ(dut[3].unit, "kg m^2");
  EXPECT_DOUBLE_EQ(dut[0].bounds.lo, 0.5);
  EXPECT_DOUBLE_EQ(dut[0].bounds.hi, 1.5);
  EXPECT_TRUE(dut[3].bounds.lo_open);  // a yaw inertia must be positive
  RobotConfig c;
  dut[1].set(c, 1.07);
  dut[3].set(c, 0.035);
  dut[4].set(c, 0.99);
  dut[5].set(c, 0.02);
  EXPECT_DOUBLE_EQ(c.tolerances.motor_constant_scale[1], 1.07);
  EXPECT_DOUBLE_EQ(c.tolerances.motor_constant_scale[0], 1.0);  // the others untouched
  EXPECT_DOUBLE_EQ(c.chassis.yaw_inertia_kg_m2, 0.035);
  EXPECT_DOUBLE_EQ(c.tolerances.wheel_radius_scale[1], 0.99);
  EXPECT_DOUBLE_EQ(c.motor.coulomb_friction_nm, 0.02);
  EXPECT_DOUBLE_EQ(dut[1].get(c), 1.07);
  EXPECT_DOUBLE_EQ(dut[3].get(c), 0.035);
}

TEST(FreeParametersTest, EveryFittableKeyIsARobotFileNumber) {
  for (const std::string_view key : kFittableKeys) {
    const std::vector<std::string> one{std::string(key)};
    const std::vector<FreeParameter> dut = free_parameters(one);
    ASSERT_FALSE(dut.empty()) << key;
    const RobotConfig c;
    for (const FreeParameter& p : dut) {  // the default robot's value lies in the range
      EXPECT_LE(p.get(c), p.bounds.hi) << p.key;
      EXPECT_GE(p.get(c), p.bounds.lo) << p.key;
    }
  }
}

TEST(FreeParametersTest, BadKeysAreRefusedByName) {
  EXPECT_THAT(refusal({"motor.flux"}), HasSubstr("--free: 'motor.flux': no such robot-file key; a fit may free "
                                                 "tolerances.motor_constant_scale"));
  EXPECT_THAT(refusal({"mass_kg"}), HasSubstr("'mass_kg': no such robot-file key"));
  EXPECT_THAT(refusal({"firmware.kp"}), HasSubstr("'firmware.kp': a robot-file key a fit does not free"));
  EXPECT_THAT(refusal({"chassis.mass_kg[2]"}),
              HasSubstr("'chassis.mass_kg[2]': chassis.mass_kg is one value for the robot, it has no per-wheel form"));
  EXPECT_THAT(refusal({"tolerances.resistance_scale[4]"}), HasSubstr("a wheel is [1], [2] or [3]"));
  EXPECT_THAT(refusal({"tolerances.resistance_scale[1"}), HasSubstr("a wheel is [1], [2] or [3]"));
  EXPECT_THAT(refusal({"tolerances.resistance_scale", "tolerances.resistance_scale[3]"}),
              HasSubstr("tolerances.resistance_scale[3] is freed twice"));
  EXPECT_THAT(refusal({"tolerances.resistance_scale[2~3]", "tolerances.resistance_scale[3]"}),
              HasSubstr("'tolerances.resistance_scale[3]': tolerances.resistance_scale[3] is freed twice"));
  EXPECT_THAT(refusal({"tolerances.resistance_scale[2~2]"}), HasSubstr("a mirrored pair is of two wheels"));
  EXPECT_THAT(refusal({"tolerances.resistance_scale[2~4]"}), HasSubstr("a mirrored pair of tolerances [a~b]"));
  EXPECT_THAT(refusal({"motor.coulomb_friction_nm[1~2]"}),
              HasSubstr("a mirrored pair [a~b] is of a tolerance (a scale about 1), not of motor.coulomb_friction_nm"));
}

TEST(FreeParametersTest, AMirroredPairMovesTwoWheelsOppositeAboutOne) {
  const std::vector<std::string> keys = {"tolerances.wheel_radius_scale[2~3]"};
  const std::vector<FreeParameter> dut = free_parameters(keys);
  ASSERT_EQ(dut.size(), 1u);
  EXPECT_EQ(dut[0].key, "tolerances.wheel_radius_scale[2~3]");
  // [0.8, 1.2] for each wheel: v and 2 - v within it.
  EXPECT_DOUBLE_EQ(dut[0].bounds.lo, 0.8);
  EXPECT_DOUBLE_EQ(dut[0].bounds.hi, 1.2);
  RobotConfig c;
  dut[0].set(c, 1.011);
  EXPECT_DOUBLE_EQ(c.tolerances.wheel_radius_scale[0], 1.0);
  EXPECT_DOUBLE_EQ(c.tolerances.wheel_radius_scale[1], 1.011);
  EXPECT_DOUBLE_EQ(c.tolerances.wheel_radius_scale[2], 2.0 - 1.011);
  EXPECT_DOUBLE_EQ(dut[0].get(c), 1.011);
}

}  // namespace
}  // namespace omni::plant
