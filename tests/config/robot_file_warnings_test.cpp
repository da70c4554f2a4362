// What the built-in defaults put into a robot of another size or motor is named, and a datasheet
// motor the model cannot spin up to its datasheet's no-load speed.

#include "omni/config/robot_file_warnings.hpp"

#include <algorithm>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace omni::config {
namespace {

using ::testing::HasSubstr;

// The new user's robot: 1.2 kg, wheels of 3 cm at 9 cm, a 6 V motor by its datasheet.
const char* const kSmallRobot =
    "name: mybot\n"
    "geometry: {wheel_radius_m: 0.03, base_radius_m: 0.09}\n"
    "chassis: {mass_kg: 1.2}\n"
    "motor: {rated_voltage_v: 6, no_load_speed_rad_s: 30, stall_current_a: 1.2}\n"
    "sim: {battery_v: 6}\n";

std::string text_of(const std::vector<plant::ConfigWarning>& warnings, const std::string& field) {
  const auto it = std::find_if(warnings.begin(), warnings.end(),
                               [&field](const plant::ConfigWarning& w) { return w.field == field; });
  return it == warnings.end() ? std::string() : it->text;
}

TEST(RobotFileWarningsTest, TheShippedRobotHasNone) {
  const std::string path = std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml";
  EXPECT_TRUE(robot_file_warnings(load_robot_file(path)).empty());
}

TEST(RobotFileWarningsTest, ThePaperRobotsSizeAndMotorInASmallRobotAreNamed) {
  // Found by the new-user trial: a 1.2 kg robot ran with the 3 kg robot's yaw inertia, collision
  // circle and gear motor friction, named only in a long line of defaults.
  const auto dut = robot_file_warnings(parse_robot_file(kSmallRobot, "mybot.yaml"));
  // m R^2 / 2 = 1.2 x 0.09^2 / 2 = 0.00486 kg m^2, against the default 0.028.
  EXPECT_THAT(text_of(dut, "chassis.yaw_inertia_kg_m2"), HasSubstr("m R^2 / 2 = 0.00486"));
  EXPECT_THAT(text_of(dut, "chassis.collision_radius_m"), HasSubstr("wheels sit at 0.09 m"));
  for (const char* key : {"motor.wheel_inertia_kg_m2", "motor.coulomb_friction_nm",
                          "motor.viscous_friction_nm_s"}) {
    EXPECT_THAT(text_of(dut, key), HasSubstr("the paper's 12 V gear motor's")) << key;
  }
}

TEST(RobotFileWarningsTest, ADatasheetMotorThatTheFrictionHoldsBackIsNamed) {
  // K = 6 / 30 = 0.2, R = 6 / 1.2 = 5, eta K / R = 0.028; with the default friction
  // w0 = (0.028 x 6 - 0.02) / (0.028 x 0.2 + 0.0013) = 0.148 / 0.0069 = 21.45 rad/s, 28.5 % short.
  const auto dut = robot_file_warnings(parse_robot_file(kSmallRobot, "mybot.yaml"));
  EXPECT_THAT(text_of(dut, "motor.no_load_speed_rad_s"), HasSubstr("21.45 rad/s"));
  EXPECT_THAT(text_of(dut, "motor.no_load_speed_rad_s"), HasSubstr("28.5 % under"));
  // With this motor's own small friction it reaches its datasheet's speed within 10 %: no warning,
  // and the friction is no longer a default. w0 = (0.168 - 0.002) / (0.0056 + 0.0001) = 29.1.
  const RobotFile file = parse_robot_file(
      "name: mybot\ngeometry: {wheel_radius_m: 0.03, base_radius_m: 0.09}\nchassis: {mass_kg: 1.2, "
      "yaw_inertia_kg_m2: 0.005, collision_radius_m: 0.11}\nmotor: {rated_voltage_v: 6, "
      "no_load_speed_rad_s: 30, stall_current_a: 1.2, coulomb_friction_nm: 0.002, "
      "viscous_friction_nm_s: 0.0001, wheel_inertia_kg_m2: 0.0002}\nsim: {battery_v: 6}\n"
      "motion: {top_speed_mps: 0.7, top_acceleration_mps2: 0.45, top_turn_rate_rad_s: 7, "
      "top_angular_acceleration_rad_s2: 6}\n",
      "mybot.yaml");
  EXPECT_TRUE(robot_file_warnings(file).empty())
      << text_of(robot_file_warnings(file), "motor.no_load_speed_rad_s");
}

TEST(RobotFileWarningsTest, ThePaperRobotsMotionLimitsOnAnotherRobotAreNamed) {
  // Found by the new-user trial: a small robot's plans ran at the paper robot's 0.79 m/s and
  // 0.61 m/s^2 (Table 3 with the margin), which `paper` measured this robot not to reach.
  const auto dut = robot_file_warnings(parse_robot_file(kSmallRobot, "mybot.yaml"));
  EXPECT_THAT(text_of(dut, "motion"), HasSubstr("the paper robot's Table 3 (1.13 m/s, 0.869 m/s^2"));
  EXPECT_THAT(text_of(dut, "motion"), HasSubstr("omni-bench paper --robot-config"));
  // One limit of its own says the user has been there: no warning.
  const std::string own = std::string(kSmallRobot) + "motion: {top_speed_mps: 0.7}\n";
  EXPECT_EQ(text_of(robot_file_warnings(parse_robot_file(own, "mybot.yaml")), "motion"), "");
}

}  // namespace
}  // namespace omni::config
