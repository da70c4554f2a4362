#include "omni/plant/dc_motor.hpp"

#include <gtest/gtest.h>

#include "../support/constants.hpp"

namespace omni::plant {
namespace {

using omni::testing::kExactTol;

TEST(DcMotorTest, StallCurrentAndTorqueFollowOhmsLaw) {
  const DcMotorParams p;  // K 0.54, R 8, eta 0.7, I_max 2 A
  // At rest, I = V / R = 12 / 8 = 1.5 A; tau = eta K I = 0.7 * 0.54 * 1.5 = 0.567 N m (0.547 after the
  // 0.02 N m of Coulomb friction: the paper robot's 0.55 N m stall torque).
  EXPECT_NEAR(motor_current(p, 12.0, 0.0), 1.5, kExactTol);
  EXPECT_NEAR(motor_torque(p, 1.5), 0.567, kExactTol);
}

TEST(DcMotorTest, BackEmfReducesTheCurrent) {
  const DcMotorParams p;
  // At 10 rad/s: I = (12 - 0.54 * 10) / 8 = 0.825 A.
  EXPECT_NEAR(motor_current(p, 12.0, 10.0), 0.825, kExactTol);
}

TEST(DcMotorTest, CurrentIsLimited) {
  const DcMotorParams p;
  // Reversing at full speed: (-12 - 0.54 * 20) / 8 = -2.85 A, limited to -2 A.
  EXPECT_EQ(motor_current(p, -12.0, 20.0), -2.0);
}

TEST(DcMotorTest, FreeSpeedBalancesTorqueAndFriction) {
  const DcMotorParams p;
  // eta K (V - K w) / R = c + b w: 0.04725 (12 - 0.54 w) = 0.02 + 0.0013 w -> w = 0.547 / 0.026815
  // = 20.399 rad/s: the paper robot's no-load speed.
  const double w = free_speed(p, 12.0, 0.02, 0.0013);
  EXPECT_NEAR(w, 0.547 / 0.026815, 1e-9);
  EXPECT_NEAR(w, 20.4, 0.01);
  EXPECT_NEAR(free_speed(p, -12.0, 0.02, 0.0013), -w, kExactTol);
  // Below the breakaway voltage the motor does not turn: 0.04725 V <= 0.02 -> V <= 0.423 V.
  EXPECT_EQ(free_speed(p, 0.4, 0.02, 0.0013), 0.0);
}

TEST(DcMotorTest, TerminalVoltageFollowsDutyLessTheDrop) {
  EXPECT_NEAR(terminal_voltage(0.5, 12.0, 0.0), 6.0, kExactTol);      // 0.5 x 12 V
  EXPECT_NEAR(terminal_voltage(-1.0, 12.0, 1.4), -10.6, kExactTol);   // -(12 - 1.4) V
  EXPECT_EQ(terminal_voltage(0.1, 12.0, 1.4), 0.0);  // below the drop: nothing reaches the motor
}

}  // namespace
}  // namespace omni::plant
