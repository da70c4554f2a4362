#include "omni/plant/robot_config.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>
#include <variant>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omni/core/checks.hpp"
#include "omni/plant/dc_motor.hpp"
#include "omni/plant/robot_config_fields.hpp"
#include "omni/plant/sim_robot.hpp"

namespace omni::plant {
namespace {

using ::testing::AllOf;
using ::testing::AnyOf;
using ::testing::Not;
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
  EXPECT_EQ(RobotConfig{}.counts_per_rev(), 550.0);  // 11 pulses per motor turn x 50
  EXPECT_EQ(RobotConfig{}.steps_per_tick(), 15);     // 0.015 s period / 0.001 s physics step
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

// Walks a struct's table: for each member with bounds, calls probe(name, set) where set(c, v) puts v
// into that member (the first element of a list; a list of boxes gets one default box first).
// reach is type-erased so that the recursion over nested tables instantiates each struct once.
template <typename S, typename Probe>
void each_bounded(const std::string& path, const std::function<S&(RobotConfig&)>& reach,
                  Probe& probe) {
  for (const RobotField<S>& f : fields_of<S>()) {
    const std::string name = path + "." + f.member_name();
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(std::declval<S&>().*member)>;
          const std::function<T&(RobotConfig&)> at = [reach, member](RobotConfig& c) -> T& {
            return reach(c).*member;
          };
          if constexpr (std::is_same_v<T, Pose2>) {
            each_bounded<Pose2>(name, at, probe);
          } else if constexpr (std::is_same_v<T, std::vector<StaticBox>> ||
                               std::is_same_v<T, std::vector<StaticCircle>>) {
            using Item = typename T::value_type;
            const std::function<Item&(RobotConfig&)> item = [at](RobotConfig& c) -> Item& {
              if (at(c).empty()) {
                at(c).emplace_back();
              }
              return at(c)[0];
            };
            each_bounded<Item>(name + "[0]", item, probe);
          } else if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>) {
            if (f.bounds) {
              probe(name, *f.bounds, std::is_same_v<T, int>,
                    [at](RobotConfig& c, double v) { at(c) = static_cast<T>(v); });
            }
          } else if constexpr (std::is_same_v<T, PerWheel> ||
                               std::is_same_v<T, std::array<double, 2>>) {
            if (f.bounds) {
              probe(name + "[0]", *f.bounds, false, [at](RobotConfig& c, double v) { at(c)[0] = v; });
            }
          }
        },
        f.member);
  }
}

// Every range a table states is the range validate() enforces, whoever checks it (the table's own
// loop, core's geometry, the firmware's rules): the next value beyond either bound is refused
// naming the member, and the bound itself is not refused as out of range.
TEST(RobotConfigTest, EveryTableRangeIsTheOneValidateEnforces) {
  int probed = 0;
  auto probe = [&probed](const std::string& name, const Bounds& b, bool whole,
                         const std::function<void(RobotConfig&, double)>& set) {
    SCOPED_TRACE(name);
    ++probed;
    const auto refusal = [&set](double v) -> std::optional<ConfigError> {
      RobotConfig c;
      set(c, v);
      try {
        validate(c);
      } catch (const ConfigError& e) {
        return e;
      }
      return std::nullopt;
    };
    const double below = b.lo_open ? b.lo : (whole ? b.lo - 1.0 : std::nextafter(b.lo, -INFINITY));
    const double beyond = whole ? b.hi + 1.0 : std::nextafter(b.hi, INFINITY);
    for (double bad : {below, beyond}) {
      const auto e = refusal(bad);
      ASSERT_TRUE(e.has_value()) << "accepted " << bad;
      EXPECT_EQ(e->field(), name) << e->what();
    }
    for (double edge : {b.hi, b.lo_open ? std::nextafter(b.lo, INFINITY) : b.lo}) {
      if (const auto e = refusal(edge); e && e->field() == name) {
        EXPECT_THAT(e->what(), Not(AnyOf(HasSubstr(" in ["), HasSubstr(" in (")))) << edge;
      }
    }
  };
  for_each_section([&probe](const auto& section) {
    using S = std::remove_reference_t<decltype(std::declval<RobotConfig&>().*section.member)>;
    const auto member = section.member;
    each_bounded<S>(section.key, std::function<S&(RobotConfig&)>([member](RobotConfig& c) -> S& {
                      return c.*member;
                    }),
                    probe);
  });
  EXPECT_GE(probed, 40);  // regression guard: observed 49 bounded members (2026-12-16), a floor
}

TEST(RobotConfigTest, QuadratureCountsFourEdges) {
  RobotConfig c;
  c.encoder.quadrature = true;
  EXPECT_EQ(c.counts_per_rev(), 2200.0);  // 4 edges x 11 pulses x 50
}

TEST(RobotConfigTest, CountsPerRevGivenDirectlyReplacesPulsesTimesGearRatio) {
  RobotConfig c;
  c.encoder.counts_per_rev = 1440.0;
  EXPECT_EQ(c.counts_per_rev(), 1440.0);
  EXPECT_NO_THROW(validate(c));
  c.encoder.counts_per_rev = 0.0;
  try {
    validate(c);
    ADD_FAILURE() << "accepted 0 counts per rev";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "encoder.counts_per_rev");
  }
}

// The paper's motor as a datasheet would state it: 12 V, 20.4 rad/s no-load at the wheel, 1.5 A
// stall.
MotorDatasheet paper_datasheet() {
  MotorDatasheet d;
  d.rated_voltage_v = 12.0;
  d.no_load_speed_rad_s = 20.4;
  d.stall_current_a = 1.5;
  return d;
}

TEST(RobotConfigTest, MotorConstantsFromTheDatasheet) {
  constexpr double kTol = 1e-12;
  const MotorConstants dut = motor_constants(paper_datasheet(), 0.7);
  EXPECT_NEAR(dut.torque_constant_nm_per_a, 12.0 / 20.4, kTol);  // 0.588235 V s/rad
  EXPECT_NEAR(dut.resistance_ohm, 8.0, kTol);                     // 12 V / 1.5 A
  MotorDatasheet by_torque = paper_datasheet();
  by_torque.stall_current_a.reset();
  by_torque.stall_torque_nm = 0.567;  // eta K I at stall with the shipped K: 0.7 x 0.54 x 1.5
  // R = eta K V / T = 0.7 x (12 / 20.4) x 12 / 0.567 = 8.7146 ohm
  EXPECT_NEAR(motor_constants(by_torque, 0.7).resistance_ohm, 0.7 * (12.0 / 20.4) * 12.0 / 0.567,
              kTol);
}

TEST(RobotConfigTest, DatasheetKIsTheFrictionlessNoLoadSpeedAndFrictionSlowsIt) {
  constexpr double kSpeedTol = 1e-3;  // rad/s
  const MotorConstants k = motor_constants(paper_datasheet(), 0.7);
  const DcMotorParams datasheet_motor{k.torque_constant_nm_per_a, k.resistance_ohm, 0.7, 2.0};
  // Without friction the datasheet's no-load speed comes back: V / K.
  EXPECT_NEAR(free_speed(datasheet_motor, 12.0, 0.0, 0.0), 20.4, kSpeedTol);
  // With the paper robot's gearbox friction (0.02 N m, 0.0013 N m s/rad) it runs slower:
  // w = (eta K V / R - c) / (eta K^2 / R + b) = (0.617647 - 0.02) / (0.030277 + 0.0013) = 18.927.
  EXPECT_NEAR(free_speed(datasheet_motor, 12.0, 0.02, 0.0013), 18.927, kSpeedTol);
  // The shipped K = 0.54 was calibrated so that the motor with that friction reaches 20.4 rad/s.
  const DcMotorParams shipped{0.54, 8.0, 0.7, 2.0};
  EXPECT_NEAR(free_speed(shipped, 12.0, 0.02, 0.0013), 20.399, kSpeedTol);
}

TEST(RobotConfigTest, AnIncompleteOrDoubledDatasheetIsRefusedNamingTheKeys) {
  MotorDatasheet d = paper_datasheet();
  d.no_load_speed_rad_s.reset();
  d.stall_current_a.reset();
  try {
    validate(d);
    ADD_FAILURE() << "accepted an incomplete datasheet";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "motor");
    EXPECT_THAT(e.what(), HasSubstr("missing: no_load_speed_rad_s, stall_current_a or stall_torque_nm"));
  }
  d = paper_datasheet();
  d.stall_torque_nm = 0.5;
  EXPECT_THROW(validate(d), ConfigError);
  d = paper_datasheet();
  d.no_load_speed_rad_s = 0.1;  // K = 120 V s/rad: beyond (0, 100]
  try {
    (void)motor_constants(d, 0.7);
    ADD_FAILURE() << "accepted K = 120";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "motor.torque_constant_nm_per_a");
  }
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
