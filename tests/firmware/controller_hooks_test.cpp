// The firmware core's extension points (wheel_controller.hpp, motion/body_controller.hpp): a
// controller of one's own is called at the tick with what the built-in one would see, its output
// clamped as the PI's is, reset where the PI is reset; a copy of the PI given as one's own gives the
// built-in numbers exactly; a body controller replaces the tracker in the motion modes.
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "omni/core/kinematics.hpp"
#include "omni/firmware/firmware_core.hpp"

#include "core_fixtures.hpp"

namespace omni::firmware {
namespace {

// The wheels turn at the last PWM times a gain (a crude motor, tick_crude_motor()), counters quantised.
using LoopHal = testing::AngleHal;

using testing::AngleCore;

// One period of the crude motor, then a tick.
void tick_crude_motor(AngleCore& dut, LoopHal& hal) {
  for (int i = 0; i < 3; ++i) {
    hal.angle[i] += 0.08 * hal.pwm[i] * dut.config().period_s;
  }
  hal.now_us += dut.period_us();
  dut.tick();
}

// Records what it is given and answers a fixed output.
struct Recorder final : WheelController<double> {
  std::vector<WheelControlInput<double>> inputs;
  double output[3] = {0.0, 0.0, 0.0};
  int resets = 0;
  void step(const WheelControlInput<double>& in, double pwm_out[kWheels]) override {
    inputs.push_back(in);
    for (int i = 0; i < kWheels; ++i) {
      pwm_out[i] = output[i];
    }
  }
  void reset() override { ++resets; }
};

// The built-in PI, as a user would write it against the interface.
struct PiCopy final : WheelController<double> {
  VelocityPi<double> pi[3] = {VelocityPi<double>(config()), VelocityPi<double>(config()),
                              VelocityPi<double>(config())};
  static VelocityPiConfig<double> config() { return VelocityPiConfig<double>{}; }
  void step(const WheelControlInput<double>& in, double pwm_out[kWheels]) override {
    for (int i = 0; i < kWheels; ++i) {
      pi[i].set_gains(in.kp, in.ki);
      pwm_out[i] = pi[i].step(in.setpoint_rad_s[i], in.measured_rad_s[i]);
    }
  }
  void reset() override {
    for (VelocityPi<double>& p : pi) {
      p.reset();
    }
  }
};

TEST(ControllerHooksTest, AWheelControllerIsCalledWithTheSetpointsMeasuredSpeedsAndSettings) {
  LoopHal hal;
  Recorder mine;
  AngleCore dut(testing::paper_motion_config(), hal, &mine);
  ASSERT_EQ(dut.on_command(make_command(Mode::kWheelSpeeds, 5.0, -5.0, 2.0, 1)), CommandStatus::kAccepted);
  mine.output[0] = 40.0;
  mine.output[1] = -40.0;
  mine.output[2] = 10.4;
  tick_crude_motor(dut, hal);
  ASSERT_EQ(mine.inputs.size(), 1u);
  const WheelControlInput<double>& in = mine.inputs.back();
  EXPECT_EQ(in.setpoint_rad_s[0], 5.0);
  EXPECT_EQ(in.setpoint_rad_s[1], -5.0);
  EXPECT_EQ(in.setpoint_rad_s[2], 2.0);
  EXPECT_EQ(in.period_s, 0.015);
  EXPECT_EQ(in.pwm_limit, 255.0);
  EXPECT_EQ(in.kp, 0.1);
  EXPECT_EQ(in.ki, 0.3);
  EXPECT_TRUE(in.cut_at_zero_setpoint);
  EXPECT_EQ(hal.pwm[0], 40);
  EXPECT_EQ(hal.pwm[1], -40);
  EXPECT_EQ(hal.pwm[2], 10);
  // The wheels turned at the PWM: the next tick measures it.
  tick_crude_motor(dut, hal);
  EXPECT_GT(mine.inputs.back().measured_rad_s[0], 2.0);
  EXPECT_LT(mine.inputs.back().measured_rad_s[1], -2.0);
  EXPECT_EQ(mine.inputs.back().measured_rad_s[0], dut.telemetry().measured_rad_s[0]);
  // New gains reach it.
  ASSERT_TRUE(dut.set_gains(0.5, 0.7));
  tick_crude_motor(dut, hal);
  EXPECT_EQ(mine.inputs.back().kp, 0.5);
  EXPECT_EQ(mine.inputs.back().ki, 0.7);
}

TEST(ControllerHooksTest, ItsOutputIsClampedToThePwmLimitAndANanStopsItsWheel) {
  LoopHal hal;
  Recorder mine;
  AngleCore dut(testing::paper_motion_config(), hal, &mine);
  ASSERT_EQ(dut.on_command(make_command(Mode::kWheelSpeeds, 5.0, 5.0, 5.0, 1)), CommandStatus::kAccepted);
  mine.output[0] = 1e9;
  mine.output[1] = -300.0;
  mine.output[2] = std::numeric_limits<double>::quiet_NaN();
  tick_crude_motor(dut, hal);
  EXPECT_EQ(hal.pwm[0], 255);
  EXPECT_EQ(hal.pwm[1], -255);
  EXPECT_EQ(hal.pwm[2], 0);
}

TEST(ControllerHooksTest, ItIsResetWhereThePiIsAndNotCalledOutsideTheClosedLoopModes) {
  LoopHal hal;
  Recorder mine;
  AngleCore dut(testing::paper_motion_config(), hal, &mine);
  const int at_start = mine.resets;
  tick_crude_motor(dut, hal);  // stopped: a stop resets, the controller is not stepped
  EXPECT_TRUE(mine.inputs.empty());
  EXPECT_GT(mine.resets, at_start);
  ASSERT_EQ(dut.on_command(make_command(Mode::kWheelSpeeds, 1.0, 1.0, 1.0, 1)), CommandStatus::kAccepted);
  tick_crude_motor(dut, hal);
  const int before = mine.resets;
  ASSERT_EQ(dut.on_command(make_command(Mode::kBodyTwist, 0.1, 0.0, 0.0, 2)), CommandStatus::kAccepted);
  EXPECT_EQ(mine.resets, before + 1);  // another mode family
  ASSERT_EQ(dut.on_command(make_command(Mode::kBodyTwist, 0.2, 0.0, 0.0, 3)), CommandStatus::kAccepted);
  EXPECT_EQ(mine.resets, before + 1);  // the same family: bumpless
  ASSERT_TRUE(dut.set_period(0.01));
  EXPECT_EQ(mine.resets, before + 2);
  const std::size_t steps = mine.inputs.size();
  ASSERT_EQ(dut.on_command(make_command(Mode::kRawPwm, 30.0, 30.0, 30.0, 4)), CommandStatus::kAccepted);
  tick_crude_motor(dut, hal);
  EXPECT_EQ(mine.inputs.size(), steps);  // raw PWM is open loop
  EXPECT_EQ(hal.pwm[0], 30);
}

TEST(ControllerHooksTest, ThePiWrittenAsOnesOwnGivesTheBuiltInNumbersExactly) {
  LoopHal hal_a;
  LoopHal hal_b;
  PiCopy mine;
  AngleCore builtin(testing::paper_motion_config(), hal_a);
  AngleCore own(testing::paper_motion_config(), hal_b, &mine);
  const Command<double> commands[] = {make_command(Mode::kWheelSpeeds, 6.0, -3.0, 1.0, 1),
                                      make_command(Mode::kBodyTwist, 0.2, 0.1, 0.5, 2),
                                      make_command(Mode::kStop, 0.0, 0.0, 0.0, 3),
                                      make_command(Mode::kBodyTwist, -0.3, 0.0, 0.0, 4)};
  for (const Command<double>& c : commands) {
    for (int n = 0; n < 80; ++n) {
      ASSERT_EQ(builtin.on_command(c), CommandStatus::kAccepted);  // sent every tick, as a bench does
      ASSERT_EQ(own.on_command(c), CommandStatus::kAccepted);
      tick_crude_motor(builtin, hal_a);
      tick_crude_motor(own, hal_b);
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(hal_a.pwm[i], hal_b.pwm[i]) << "command " << c.sequence << " tick " << n;
      }
    }
  }
  EXPECT_NE(std::abs(hal_a.pwm[1]) + std::abs(hal_a.pwm[2]), 0);  // it drove the wheels
}

// Answers a fixed twist and counts its resets.
struct FixedTwist final : motion::BodyController<double> {
  int calls = 0;
  int resets = 0;
  motion::BodyControlInput<double> last{};
  motion::State2<double> twist(const motion::BodyControlInput<double>& in) override {
    ++calls;
    last = in;
    return {0.05, 0.0, 0.0};
  }
  void reset() override { ++resets; }
};

TEST(ControllerHooksTest, ABodyControllerReplacesTheTrackerInTheMotionModes) {
  LoopHal hal;
  FixedTwist mine;
  AngleCore dut(testing::paper_motion_config(), hal, nullptr, &mine);
  ASSERT_TRUE(dut.set_pose(0.0, 0.0, 0.0));
  ASSERT_EQ(dut.on_command(make_command(Mode::kGoto, 0.0, 1.0, 0.0, 1)), CommandStatus::kAccepted);
  EXPECT_GE(mine.resets, 1);  // the goal's segment began
  for (int n = 0; n < 20; ++n) {
    tick_crude_motor(dut, hal);
  }
  EXPECT_GE(mine.calls, 20);
  // The wheels follow the twist it chose (0.05 m/s along x), not the goal's (along y).
  const OmniKinematics kin;
  const Eigen::Vector3d wheels = kin.inverse_matrix() * Eigen::Vector3d(0.05, 0.0, 0.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dut.telemetry().setpoint_rad_s[i], wheels(i), 1e-12);
  }
  EXPECT_EQ(mine.last.hold_s, 0.015);
  EXPECT_GT(mine.last.reference_pose.y, 0.0);  // the plan it is given heads for the goal
  EXPECT_EQ(mine.last.gains.k_position, testing::paper_motion_config().motion.gains.k_position);
}

}  // namespace
}  // namespace omni::firmware
