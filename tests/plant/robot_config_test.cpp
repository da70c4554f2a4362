#include "omni/plant/robot_config.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omni/core/checks.hpp"
#include "omni/plant/sim_robot.hpp"

namespace omni::plant {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct Rule {
  const char* field;                         // the dotted path the error must name
  std::function<void(RobotConfig&)> spoil;   // breaks exactly that rule
  const char* allowed;                       // what the message must say is allowed
};

std::vector<Rule> rules() {
  return {
      {"geometry.wheel_radius_m", [](RobotConfig& c) { c.geometry.wheel_radius_m = 0.0; }, "(0, 1] m"},
      {"chassis.mass_kg", [](RobotConfig& c) { c.chassis.mass_kg = -3.0; }, "(0, 100] kg"},
      {"chassis.yaw_inertia_kg_m2", [](RobotConfig& c) { c.chassis.yaw_inertia_kg_m2 = kNan; }, "(0, 100]"},
      {"chassis.com_offset_m[0]", [](RobotConfig& c) { c.chassis.com_offset_m[0] = 0.2; }, "[-0.13, 0.13] m"},
      {"chassis.com_offset_m", [](RobotConfig& c) { c.chassis.com_offset_m = {-0.1, 0.0}; }, "inside the triangle"},
      {"chassis.collision_radius_m", [](RobotConfig& c) { c.chassis.collision_radius_m = 3.0; }, "(0, 2] m"},
      {"motor.torque_constant_nm_per_a", [](RobotConfig& c) { c.motor.torque_constant_nm_per_a = 0.0; }, "(0, 100]"},
      {"motor.resistance_ohm", [](RobotConfig& c) { c.motor.resistance_ohm = -8.0; }, "(0, 1000] ohm"},
      {"motor.gear_ratio", [](RobotConfig& c) { c.motor.gear_ratio = 0.5; }, "[1, 1000]"},
      {"motor.efficiency", [](RobotConfig& c) { c.motor.efficiency = 1.5; }, "(0, 1]"},
      {"motor.coulomb_friction_nm", [](RobotConfig& c) { c.motor.coulomb_friction_nm = -0.1; }, "[0, 10] N m"},
      {"motor.viscous_friction_nm_s", [](RobotConfig& c) { c.motor.viscous_friction_nm_s = kNan; }, "[0, 10]"},
      {"motor.wheel_inertia_kg_m2", [](RobotConfig& c) { c.motor.wheel_inertia_kg_m2 = 0.0; }, "(0, 1]"},
      {"motor.current_limit_a", [](RobotConfig& c) { c.motor.current_limit_a = 0.0; }, "(0, 100] A"},
      {"motor.driver_drop_v", [](RobotConfig& c) { c.motor.driver_drop_v = 20.0; }, "[0, 10] V"},
      {"motor.pwm_full_scale", [](RobotConfig& c) { c.motor.pwm_full_scale = 0.0; }, "[1, 65535]"},
      {"traction.mu", [](RobotConfig& c) { c.traction.mu = 0.0; }, "(0, 2]"},
      {"traction.rolling_resistance", [](RobotConfig& c) { c.traction.rolling_resistance = -0.1; }, "[0, 1]"},
      {"traction.roller_resistance", [](RobotConfig& c) { c.traction.roller_resistance = 2.0; }, "[0, 1]"},
      {"encoder.pulses_per_motor_rev", [](RobotConfig& c) { c.encoder.pulses_per_motor_rev = 0; }, "[1, 10000]"},
      {"encoder.missed_edge_probability", [](RobotConfig& c) { c.encoder.missed_edge_probability = 1.5; }, "[0, 1]"},
      {"encoder.spurious_edge_probability", [](RobotConfig& c) { c.encoder.spurious_edge_probability = -1.0; }, "[0, 1]"},
      {"tolerances.wheel_radius_scale[1]", [](RobotConfig& c) { c.tolerances.wheel_radius_scale[1] = 1.3; }, "[0.8, 1.2]"},
      {"tolerances.motor_constant_scale[0]", [](RobotConfig& c) { c.tolerances.motor_constant_scale[0] = 0.0; }, "[0.5, 1.5]"},
      {"tolerances.resistance_scale[2]", [](RobotConfig& c) { c.tolerances.resistance_scale[2] = kNan; }, "[0.5, 1.5]"},
      {"tolerances.mount_offset_rad[0]", [](RobotConfig& c) { c.tolerances.mount_offset_rad[0] = 0.5; }, "[-0.1745, 0.1745] rad"},
      {"tolerances.wheel_radius_sd", [](RobotConfig& c) { c.tolerances.wheel_radius_sd = 0.1; }, "[0, 0.05]"},
      {"tolerances.motor_constant_sd", [](RobotConfig& c) { c.tolerances.motor_constant_sd = -0.1; }, "[0, 0.2]"},
      {"tolerances.resistance_sd", [](RobotConfig& c) { c.tolerances.resistance_sd = 0.3; }, "[0, 0.2]"},
      {"tolerances.mount_offset_sd_rad", [](RobotConfig& c) { c.tolerances.mount_offset_sd_rad = 0.1; }, "[0, 0.05] rad"},
      {"sim.physics_dt_s", [](RobotConfig& c) { c.sim.physics_dt_s = 0.0; }, "[1e-04, 0.01] s"},
      {"sim.physics_dt_s", [](RobotConfig& c) { c.sim.physics_dt_s = 0.0010005; c.firmware.period_s = 0.015; }, "whole number of microseconds"},
      {"sim.battery_v", [](RobotConfig& c) { c.sim.battery_v = 0.0; }, "(0, 50] V"},
      {"sim.start_pose.x", [](RobotConfig& c) { c.sim.start_pose.x = kNan; }, "[-10000, 10000] m"},
      {"sim.start_pose.y", [](RobotConfig& c) { c.sim.start_pose.y = 1e5; }, "[-10000, 10000] m"},
      {"sim.start_pose.theta", [](RobotConfig& c) { c.sim.start_pose.theta = INFINITY; }, "[-1000, 1000] rad"},
      {"arena.boxes[0].half_width_m", [](RobotConfig& c) { c.arena.boxes.push_back({0, 0, 0.0, 1.0, 0}); }, "(0, 100] m"},
      {"arena.boxes[0].x_m", [](RobotConfig& c) { c.arena.boxes.push_back({kNan, 0, 1.0, 1.0, 0}); }, "[-10000, 10000] m"},
      {"arena.circles[0].radius_m", [](RobotConfig& c) { c.arena.circles.push_back({0, 0, -1.0}); }, "(0, 100] m"},
      {"firmware.period_s", [](RobotConfig& c) { c.firmware.period_s = 0.0; }, "[0.0005, 1] s"},
      {"firmware.period_s", [](RobotConfig& c) { c.firmware.period_s = 0.0155; }, "whole multiple of sim.physics_dt_s = 0.001 s"},
      {"firmware.kp", [](RobotConfig& c) { c.firmware.kp = -0.1; }, "[0, 1000]"},
      {"firmware.ki", [](RobotConfig& c) { c.firmware.ki = kNan; }, "[0, 1000]"},
      {"firmware.pwm_limit", [](RobotConfig& c) { c.firmware.pwm_limit = 0; }, "[1, 32767]"},
      {"firmware.pwm_limit", [](RobotConfig& c) { c.firmware.pwm_limit = 40000; }, "[1, 32767]"},
      {"firmware.command_timeout_s", [](RobotConfig& c) { c.firmware.command_timeout_s = 61.0; }, "[0, 60] s"},
      {"firmware.max_wheel_speed_rad_s", [](RobotConfig& c) { c.firmware.max_wheel_speed_rad_s = 0.0; }, "(0, 1000]"},
      {"firmware.command_timeout_s", [](RobotConfig& c) { c.firmware.command_timeout_s = -1.0; }, "must be finite and in [0, 60] s (0 disables the watchdog)"},
      {"firmware.counts_per_rev", [](RobotConfig& c) { c.encoder.pulses_per_motor_rev = 10000; c.motor.gear_ratio = 1000.0; c.encoder.quadrature = true; }, "must be finite and in [1, 1e+07] counts"},
  };
}

TEST(RobotConfigTest, DefaultsAreValid) {
  EXPECT_NO_THROW(validate(RobotConfig{}));
  EXPECT_EQ(RobotConfig{}.counts_per_rev(), 550.0);
  EXPECT_EQ(RobotConfig{}.steps_per_tick(), 15);
}

TEST(RobotConfigTest, EveryRuleRefusesItsBadInputNamingFieldAndRange) {
  for (const Rule& rule : rules()) {
    SCOPED_TRACE(rule.field);
    RobotConfig c;
    rule.spoil(c);
    try {
      validate(c);
      ADD_FAILURE() << "accepted a bad " << rule.field;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), rule.field);
      EXPECT_THAT(e.what(), AllOf(StartsWith(rule.field), HasSubstr(rule.allowed)));
    }
    EXPECT_THROW(SimRobot{c}, ConfigError);
  }
}

TEST(RobotConfigTest, QuadratureCountsFourEdges) {
  RobotConfig c;
  c.encoder.quadrature = true;
  EXPECT_EQ(c.counts_per_rev(), 2200.0);
}

TEST(RobotConfigTest, InstanceAppliesScalesAndSeededVariation) {
  RobotConfig c;
  c.tolerances.wheel_radius_scale = {1.0, 1.003, 0.997};
  c.tolerances.motor_constant_scale = {1.0, 0.95, 1.05};
  const RobotInstance fixed = resolve_instance(c);
  EXPECT_DOUBLE_EQ(fixed.geometry.radius_of(1), 0.051 * 1.003);
  EXPECT_DOUBLE_EQ(fixed.torque_constant[2], 0.54 * 1.05);
  EXPECT_DOUBLE_EQ(fixed.normal_load_n[0], 3.0 * kGravity / 3.0);

  c.tolerances.motor_constant_sd = 0.05;
  const RobotInstance a = resolve_instance(c);
  const RobotInstance again = resolve_instance(c);
  EXPECT_EQ(a.torque_constant, again.torque_constant);
  EXPECT_NE(a.torque_constant[0], 0.54);
  // A second sd does not move the draws of the first (independent draws in a fixed order).
  c.tolerances.resistance_sd = 0.05;
  EXPECT_EQ(resolve_instance(c).torque_constant, a.torque_constant);
  c.sim.seed = 2;
  EXPECT_NE(resolve_instance(c).torque_constant, a.torque_constant);
}

TEST(RobotConfigTest, OffCentreMassLoadsTheNearWheelsMore) {
  RobotConfig c;
  c.chassis.com_offset_m = {0.03, 0.0};  // towards wheel 1
  const RobotInstance inst = resolve_instance(c);
  EXPECT_GT(inst.normal_load_n[0], inst.normal_load_n[1]);
  EXPECT_NEAR(inst.normal_load_n[1], inst.normal_load_n[2], 1e-9);
  EXPECT_NEAR(inst.normal_load_n[0] + inst.normal_load_n[1] + inst.normal_load_n[2],
              3.0 * kGravity, 1e-9);
  // Moments about y: N1 R = m g (c + ...): N1 R - (N2 + N3) R/2 = m g 0.03.
  EXPECT_NEAR(inst.normal_load_n[0] * 0.13 - (inst.normal_load_n[1] + inst.normal_load_n[2]) * 0.065,
              3.0 * kGravity * 0.03, 1e-9);
}

}  // namespace
}  // namespace omni::plant
