// The SysId start on synthetic records: runs on a stand of a robot with hidden values, taken by the
// bench's runner. The gains are the plant's own where the encoder is fine; on the default 550-count
// encoder the values come back within the tolerances measured below; what the motor model cannot
// give stays at start with its reason.
#include "omni/fit/sysid.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/excitation.hpp"
#include "../support/fit_record.hpp"

#include "omni/bench/experiment.hpp"
#include "omni/link/sim_link.hpp"

namespace omni::fit {
namespace {

using ::testing::HasSubstr;

using omni::testing::excitation;
const auto segment = omni::testing::timed_segment;

// The record of scenario s run on robot, on a stand or on the floor.
Record recorded(const plant::RobotConfig& robot, const bench::Scenario& s, bool lifted = true) {
  bench::Case c{lifted ? "lifted" : "floor", {}, {}, {}};
  c.overrides.lifted = lifted;
  return omni::testing::simulated_record(robot, s, c, robot.sim.seed, lifted ? "stand" : "floor");
}

// fit_test's hidden robot: motor constants 1.07 / 0.95 / 1.0, Coulomb friction 1.5x (0.03 N m).
plant::RobotConfig hidden() {
  plant::RobotConfig robot;
  robot.tolerances.motor_constant_scale = {1.07, 0.95, 1.0};
  robot.motor.coulomb_friction_nm *= 1.5;
  robot.chassis.yaw_inertia_kg_m2 = 0.035;
  return robot;
}

std::vector<plant::FreeParameter> freed(const std::vector<std::string>& keys) { return plant::free_parameters(keys); }

const LinearValue& named(const LinearStart& r, const std::string& key) {
  for (const LinearValue& v : r.values) {
    if (v.key == key) {
      return v;
    }
  }
  throw std::out_of_range(key);
}

bool noted(const LinearStart& r, const std::string& text) {
  for (const std::string& n : r.notes) {
    if (n.find(text) != std::string::npos) {
      return true;
    }
  }
  return false;
}

// The gains the header derives from the plant's equations, wheel w of robot:
// kS = R c / (eta K), kV = K + R b / (eta K), kA = R J / (eta K).
struct Expected {
  double ks, kv, ka;
};
Expected expected(const plant::RobotConfig& robot, std::size_t w) {
  const plant::RobotInstance in = plant::resolve_instance(robot);
  const double k = in.torque_constant[w];
  const double r = in.resistance_ohm[w];
  const double eta = robot.motor.efficiency;
  return {r * robot.motor.coulomb_friction_nm / (eta * k), k + r * robot.motor.viscous_friction_nm_s / (eta * k),
          r * robot.motor.wheel_inertia_kg_m2 / (eta * k)};
}

TEST(LinearStartTest, OnAFineEncoderTheGainsAreThePlantsOwn) {
  // 1e6 counts a turn: no quantisation to speak of, so what is left is the model. Measured: kS, kV
  // and kA within 0.01 % of the plant's (with e^(-T/tau) in place of the plant's implicit steps, kA
  // was 0.5 % high).
  constexpr double kModelTol = 1e-3;
  plant::RobotConfig truth = hidden();
  truth.encoder.counts_per_rev = 1e6;
  truth.motor.viscous_friction_nm_s = 0.002;
  truth.tolerances.resistance_scale = {1.1, 1.0, 0.9};
  plant::RobotConfig start;
  start.encoder.counts_per_rev = 1e6;
  const LinearStart dut = linear_start({recorded(truth, excitation())}, start, {});
  for (std::size_t w = 0; w < 3; ++w) {
    const Expected e = expected(truth, w);
    ASSERT_TRUE(dut.wheels[w].estimated) << dut.wheels[w].why_not;
    EXPECT_NEAR(dut.wheels[w].ks_v, e.ks, kModelTol * e.ks) << "wheel " << w + 1;
    EXPECT_NEAR(dut.wheels[w].kv_v_s_per_rad, e.kv, kModelTol * e.kv) << "wheel " << w + 1;
    EXPECT_NEAR(dut.wheels[w].ka_v_s2_per_rad, e.ka, kModelTol * e.ka) << "wheel " << w + 1;
    EXPECT_LT(dut.wheels[w].rms_residual_rad_s, 1e-3);
    EXPECT_GT(dut.wheels[w].ticks_used, 200U);
  }
}

TEST(LinearStartTest, ARecordOnAStandGivesTheMotorConstantsTheCoulombFrictionAndTheWheelInertia) {
  // Measured on this record (seed 1): motor constants +0.60 / +0.13 / -1.11 %, Coulomb friction
  // +1.13 %, wheel inertia +2.51 %; over seeds 1 to 10 (the encoders' phases) the worst were 1.30 %,
  // 1.42 % and 3.40 %. Least squares alone (no instrument passes): +10 to +14 %, -51 % and -15 %.
  constexpr double kMotorConstantTol = 0.02;
  constexpr double kCoulombTol = 0.03;
  constexpr double kInertiaTol = 0.05;
  const plant::RobotConfig truth = hidden();
  const LinearStart dut = linear_start(
      {recorded(truth, excitation())}, plant::RobotConfig{},
      freed({"tolerances.motor_constant_scale", "motor.coulomb_friction_nm", "motor.wheel_inertia_kg_m2"}));
  const char* scales[] = {"tolerances.motor_constant_scale[1]", "tolerances.motor_constant_scale[2]",
                          "tolerances.motor_constant_scale[3]"};
  for (std::size_t w = 0; w < 3; ++w) {
    const LinearValue& v = named(dut, scales[w]);
    EXPECT_TRUE(v.given) << v.why;
    EXPECT_NEAR(v.value, truth.tolerances.motor_constant_scale[w], kMotorConstantTol * truth.tolerances.motor_constant_scale[w]);
    EXPECT_EQ(dut.robot.tolerances.motor_constant_scale[w], v.value);
  }
  const LinearValue& c = named(dut, "motor.coulomb_friction_nm");
  EXPECT_TRUE(c.given);
  EXPECT_NEAR(c.value, 0.03, kCoulombTol * 0.03);  // 1.5 x 0.02
  EXPECT_EQ(dut.robot.motor.coulomb_friction_nm, c.value);
  const LinearValue& j = named(dut, "motor.wheel_inertia_kg_m2");
  EXPECT_TRUE(j.given);
  EXPECT_NEAR(j.value, truth.motor.wheel_inertia_kg_m2, kInertiaTol * truth.motor.wheel_inertia_kg_m2);
  EXPECT_THAT(j.why, HasSubstr("on a stand"));
  EXPECT_EQ(dut.robot.motor.wheel_inertia_kg_m2, j.value);
  EXPECT_EQ(dut.robot.chassis.yaw_inertia_kg_m2, plant::RobotConfig{}.chassis.yaw_inertia_kg_m2);  // not free
}

TEST(LinearStartTest, WhatTheMotorModelCannotGiveStaysAtStartWithItsReason) {
  const plant::RobotConfig start;
  const LinearStart dut = linear_start(
      {recorded(hidden(), excitation())}, start,
      freed({"chassis.yaw_inertia_kg_m2", "chassis.mass_kg", "traction.mu", "traction.rolling_resistance", "sim.battery_v",
             "tolerances.resistance_scale[1]", "tolerances.wheel_radius_scale[2]"}));
  ASSERT_EQ(dut.values.size(), 7U);
  for (const LinearValue& v : dut.values) {
    EXPECT_FALSE(v.given) << v.key;
    EXPECT_EQ(v.value, v.start) << v.key;
    EXPECT_FALSE(v.why.empty()) << v.key;
    EXPECT_TRUE(noted(dut, v.key + ": left at its start")) << v.key;
  }
  EXPECT_THAT(named(dut, "chassis.yaw_inertia_kg_m2").why, HasSubstr("not in a wheel's motor model"));
  EXPECT_THAT(named(dut, "tolerances.resistance_scale[1]").why, HasSubstr("without the current"));
  EXPECT_THAT(named(dut, "sim.battery_v").why, HasSubstr("record's battery_v"));
  EXPECT_EQ(dut.robot.chassis.yaw_inertia_kg_m2, start.chassis.yaw_inertia_kg_m2);
  EXPECT_EQ(dut.robot.sim.battery_v, start.sim.battery_v);
  // The wheels' gains are there all the same.
  for (const WheelGains& g : dut.wheels) {
    EXPECT_TRUE(g.estimated);
  }
}

TEST(LinearStartTest, ARecordOnTheFloorIsNotUsedAndSaysWhy) {
  const plant::RobotConfig start;
  const LinearStart dut = linear_start({recorded(hidden(), excitation(), false)}, start,
                                       freed({"tolerances.motor_constant_scale[1]", "motor.coulomb_friction_nm"}));
  EXPECT_TRUE(noted(dut, "floor: not used: on the floor each wheel's torque also moves the chassis"));
  for (const WheelGains& g : dut.wheels) {
    EXPECT_FALSE(g.estimated);
    EXPECT_EQ(g.ticks_used, 0U);
  }
  EXPECT_FALSE(named(dut, "tolerances.motor_constant_scale[1]").given);
  EXPECT_EQ(dut.robot.tolerances.motor_constant_scale[0], 1.0);
  EXPECT_EQ(dut.robot.motor.coulomb_friction_nm, start.motor.coulomb_friction_nm);
  EXPECT_TRUE(noted(dut, "motor.coulomb_friction_nm: left at its start 0.02"));
}

TEST(LinearStartTest, AWheelThatNeverTurnsHasNoGainsAndTheOthersGiveTheFriction) {
  bench::Scenario s;
  s.name = "one wheel";
  s.sequence = {segment(bench::CommandKind::kWheelSpeeds, {12, 0, 0}, 1.0),
                segment(bench::CommandKind::kWheelSpeeds, {4, 0, 0}, 1.0),
                segment(bench::CommandKind::kStop, {0, 0, 0}, 0.5)};
  const LinearStart dut = linear_start(
      {recorded(hidden(), s)}, plant::RobotConfig{},
      freed({"tolerances.motor_constant_scale[1]", "tolerances.motor_constant_scale[3]", "motor.coulomb_friction_nm"}));
  EXPECT_TRUE(dut.wheels[0].estimated) << dut.wheels[0].why_not;
  EXPECT_FALSE(dut.wheels[2].estimated);
  EXPECT_EQ(dut.wheels[2].ticks_used, 0U);
  EXPECT_TRUE(noted(dut, "wheel 3: no gains: turned under a known voltage in 0 pairs of ticks on a stand, 40 needed"));
  EXPECT_FALSE(named(dut, "tolerances.motor_constant_scale[3]").given);
  EXPECT_EQ(dut.robot.tolerances.motor_constant_scale[2], 1.0);
  EXPECT_TRUE(named(dut, "tolerances.motor_constant_scale[1]").given);
  EXPECT_NEAR(named(dut, "tolerances.motor_constant_scale[1]").value, 1.07, 0.03 * 1.07);  // measured +0.63 %
  EXPECT_TRUE(named(dut, "motor.coulomb_friction_nm").given);  // from wheel 1 alone
}

TEST(LinearStartTest, TheViscousFrictionComesFromKvWhereTheMotorConstantsAreKnown) {
  // kV = K + R b / (eta K): with K known, kV tells b. Here R b / (eta K) is 8 x 0.0026 / (0.7 x 0.54)
  // = 0.055 V s/rad of kV's 0.60, so kV's error is 11 times larger in b. Measured: +1.4 % (seed 1),
  // -6.1 to +3.4 % over seeds 1 to 10.
  constexpr double kViscousTol = 0.10;
  plant::RobotConfig truth = hidden();
  truth.motor.viscous_friction_nm_s = 0.0026;
  plant::RobotConfig start;
  start.tolerances.motor_constant_scale = truth.tolerances.motor_constant_scale;  // known
  const LinearStart known = linear_start({recorded(truth, excitation())}, start, freed({"motor.viscous_friction_nm_s"}));
  EXPECT_TRUE(named(known, "motor.viscous_friction_nm_s").given);
  EXPECT_NEAR(known.robot.motor.viscous_friction_nm_s, 0.0026, kViscousTol * 0.0026);
  // With the motor constants free as well, kV cannot part them: b stays, and the K take it.
  const LinearStart both = linear_start({recorded(truth, excitation())}, start,
                                        freed({"motor.viscous_friction_nm_s", "tolerances.motor_constant_scale"}));
  const LinearValue& b = named(both, "motor.viscous_friction_nm_s");
  EXPECT_FALSE(b.given);
  EXPECT_EQ(both.robot.motor.viscous_friction_nm_s, start.motor.viscous_friction_nm_s);
  EXPECT_THAT(b.why, HasSubstr("kV = K + R b / (eta K) is all the records give of K and b"));
  EXPECT_TRUE(named(both, "tolerances.motor_constant_scale[1]").given);
}

TEST(LinearStartTest, AValueBeyondItsBoundsIsClampedAndSaysSo) {
  // The start believes K = 0.3 N m/A; the robot's is 0.54 x 1.07: a scale of 1.93, beyond 1.5.
  plant::RobotConfig start;
  start.motor.torque_constant_nm_per_a = 0.3;
  const LinearStart dut =
      linear_start({recorded(hidden(), excitation())}, start, freed({"tolerances.motor_constant_scale[1]"}));
  const LinearValue& v = named(dut, "tolerances.motor_constant_scale[1]");
  EXPECT_TRUE(v.given);
  EXPECT_EQ(v.value, 1.5);
  EXPECT_EQ(dut.robot.tolerances.motor_constant_scale[0], 1.5);
  EXPECT_THAT(v.why, HasSubstr("clamped to its bound 1.5 from 1.9"));
}

TEST(LinearStartTest, NoRecordsOrARecordOfAnotherRobotAreRefused) {
  EXPECT_THROW((void)linear_start({}, plant::RobotConfig{}, {}), std::invalid_argument);
  plant::RobotConfig faster;
  faster.firmware.period_s = 0.01;
  try {
    (void)linear_start({recorded(plant::RobotConfig{}, excitation())}, faster, {});
    FAIL() << "a record of a 15 ms robot was taken for a 10 ms one";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("stand: its robot has firmware.period_s 0.015"));
  }
}

}  // namespace
}  // namespace omni::fit
