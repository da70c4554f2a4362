// The firmware's onboard motion modes (goto, path, circle, figure8) on a plant that turns each wheel
// at its setpoint exactly (encoder counts quantised): the same Follower the bench runs, on the
// firmware's own odometry.
#include <cmath>
#include <cstdint>
#include <numbers>

#include <gtest/gtest.h>

#include "omni/core/kinematics.hpp"
#include "omni/firmware/firmware_core.hpp"

#include "core_fixtures.hpp"

namespace omni::firmware {
namespace {

using IdealHal = testing::AngleHal;  // the wheels turn exactly at the setpoints (tick_ideal())

using testing::AngleCore;

// One period: the wheels turned at the setpoints of the last tick, then the firmware ticks.
void tick_ideal(AngleCore& dut, IdealHal& hal) {
  const double period_s = dut.config().period_s;
  for (int i = 0; i < 3; ++i) {
    hal.angle[i] += dut.telemetry().setpoint_rad_s[i] * period_s;
  }
  hal.now_us += dut.period_us();
  dut.tick();
}

// Ticks, sending `command` again every tick as a bench does, until the reference has ended and the
// pose is within 1 cm and 1 deg of goal (or max_ticks).
int run_until_there(AngleCore& dut, IdealHal& hal, const Command<double>& command, double gx, double gy,
                    double gtheta, int max_ticks) {
  for (int n = 1; n <= max_ticks; ++n) {
    EXPECT_EQ(dut.on_command(command), CommandStatus::kAccepted);
    tick_ideal(dut, hal);
    const Telemetry<double>& t = dut.telemetry();
    if (t.motion_state == MotionState::kEnded && std::hypot(t.pose[0] - gx, t.pose[1] - gy) < 0.01 &&
        std::abs(t.pose[2] - gtheta) < 1.0 * std::numbers::pi / 180.0) {
      return n;
    }
  }
  return -1;
}

TEST(MotionModeTest, IsRefusedByARobotWithoutMotionSettings) {
  IdealHal hal;
  AngleCore dut(testing::paper_config(), hal);
  EXPECT_EQ(dut.on_command(make_command(Mode::kGoto, 1.0, 0.0, 0.0, 1)), CommandStatus::kRejected);
  EXPECT_EQ(dut.telemetry().commands_rejected, 1u);
  tick_ideal(dut, hal);
  EXPECT_EQ(dut.telemetry().mode, Mode::kStop);
  EXPECT_EQ(dut.telemetry().motion_state, MotionState::kIdle);
}

TEST(MotionModeTest, IsRefusedBeforeAPoseGivesTheOdometryItsFrame) {
  IdealHal hal;
  AngleCore dut(testing::paper_motion_config(), hal);
  hal.angle[1] = 3.0;  // the robot moves before anyone gives it a pose: the odometry does not run
  tick_ideal(dut, hal);
  EXPECT_EQ(dut.on_command(make_command(Mode::kGoto, 1.0, 0.0, 0.0, 1)), CommandStatus::kRejected);
  ASSERT_TRUE(dut.set_pose(2.0, 0.0, 0.0));
  tick_ideal(dut, hal);  // no count moved since the pose: the pose stays
  EXPECT_EQ(dut.on_command(make_command(Mode::kGoto, 2.0, 0.0, 0.0, 2)), CommandStatus::kAccepted);
  tick_ideal(dut, hal);
  EXPECT_NEAR(dut.telemetry().pose[0], 2.0, 1e-12);
  EXPECT_EQ(dut.telemetry().motion_state, MotionState::kEnded);
}

TEST(MotionModeTest, AGotoOnAnIdealPlantEndsAtItsGoalInTheFrameAPoseSet) {
  IdealHal hal;
  AngleCore dut(testing::paper_motion_config(), hal);
  ASSERT_TRUE(dut.set_pose(1.0, 1.0, 0.0));
  EXPECT_FALSE(dut.set_pose(NAN, 0.0, 0.0));
  const Command<double> go = make_command(Mode::kGoto, 1.5, 0.7, std::numbers::pi / 2.0, 1);
  const int ticks = run_until_there(dut, hal, go, 1.5, 0.7, std::numbers::pi / 2.0, 2000);
  ASSERT_GT(ticks, 0) << "pose " << dut.telemetry().pose[0] << ", " << dut.telemetry().pose[1];
  // A time-optimal plan under 70 % of Table 3's limits: 0.58 m from rest to rest at 0.608 m/s^2 is
  // 2 sqrt(0.58 / 0.608) = 1.95 s (the turn is stretched to it); the ideal plant follows it to
  // within a few ticks of its end.
  EXPECT_GT(ticks * 0.015, 1.9);
  EXPECT_LT(ticks * 0.015, 2.2);
  EXPECT_EQ(dut.telemetry().replans, 0u);
  // Ended: the reference holds the goal.
  EXPECT_NEAR(dut.telemetry().reference[0], 1.5, 1e-9);
  EXPECT_NEAR(dut.telemetry().reference[1], 0.7, 1e-9);
}

TEST(MotionModeTest, TheSameCommandAgainKeepsThePlanAndANewOnePlansFromThePoseNow) {
  IdealHal hal;
  AngleCore dut(testing::paper_motion_config(), hal);
  ASSERT_TRUE(dut.set_pose(0.0, 0.0, 0.0));
  const Command<double> go = make_command(Mode::kGoto, 1.0, 0.0, 0.0, 1);
  ASSERT_EQ(dut.on_command(go), CommandStatus::kAccepted);
  for (int n = 0; n < 40; ++n) {
    (void)dut.on_command(make_command(Mode::kGoto, 1.0, 0.0, 0.0, static_cast<uint32_t>(n + 2)));
    tick_ideal(dut, hal);
  }
  const double x_ref = dut.telemetry().reference[0];
  EXPECT_GT(x_ref, 0.1);  // 0.6 s into the plan, not started again each tick
  EXPECT_EQ(dut.telemetry().motion_state, MotionState::kFollowing);
  // Another goal: planned from the pose now, so its reference starts where the robot is.
  (void)dut.on_command(make_command(Mode::kGoto, 0.0, 1.0, 0.0, 99));
  tick_ideal(dut, hal);
  EXPECT_NEAR(dut.telemetry().reference[0], dut.telemetry().pose[0], 0.01);
  EXPECT_NEAR(dut.telemetry().reference[0], x_ref, 0.03);
  EXPECT_EQ(dut.telemetry().replans, 0u);
}

TEST(MotionModeTest, APathNeedsAllItsWaypointsAndPassesThemAll) {
  IdealHal hal;
  AngleCore dut(testing::paper_motion_config(), hal);
  ASSERT_TRUE(dut.set_pose(0.0, 0.0, 0.0));
  const double first[2][2] = {{0.5, 0.0}, {0.5, 0.5}};
  const double last[1][2] = {{0.0, 0.5}};
  const Command<double> path = make_command(Mode::kPath, 0.4, 0.1, 3.0, 1);
  EXPECT_EQ(dut.on_command(path), CommandStatus::kRejected);  // no waypoints yet
  ASSERT_TRUE(dut.on_waypoints(0, 3, first, 2));
  EXPECT_EQ(dut.on_command(path), CommandStatus::kRejected);  // one still missing
  EXPECT_FALSE(dut.on_waypoints(2, 4, last, 1));  // not the path being received
  EXPECT_FALSE(dut.on_waypoints(3, 3, last, 1));  // beyond its end
  ASSERT_TRUE(dut.on_waypoints(2, 3, last, 1));
  EXPECT_EQ(dut.on_command(make_command(Mode::kPath, 0.4, 0.1, 2.0, 1)), CommandStatus::kRejected);
  EXPECT_EQ(dut.telemetry().commands_rejected, 3u);
  const int ticks = run_until_there(dut, hal, path, 0.0, 0.5, 0.0, 2000);
  ASSERT_GT(ticks, 0);
}

TEST(MotionModeTest, ACircleComesBackToWhereItStarted) {
  IdealHal hal;
  AngleCore dut(testing::paper_motion_config(), hal);
  ASSERT_TRUE(dut.set_pose(0.2, -0.1, 0.3));
  const int ticks = run_until_there(dut, hal, make_command(Mode::kCircle, 0.5, 0.3, 1.0, 1), 0.2, -0.1,
                                    0.3, 4000);
  ASSERT_GT(ticks, 0);
  // One lap of pi m at 0.3 m/s, from rest to rest: a little over 10.5 s.
  EXPECT_GT(ticks * 0.015, 10.4);
}

TEST(MotionModeTest, TheWatchdogStopsAMotionAndTheNextCommandPlansAgain) {
  IdealHal hal;
  AngleCore dut(testing::paper_motion_config(), hal);
  ASSERT_TRUE(dut.set_pose(0.0, 0.0, 0.0));
  const Command<double> go = make_command(Mode::kGoto, 1.0, 0.0, 0.0, 1);
  ASSERT_EQ(dut.on_command(go), CommandStatus::kAccepted);
  for (int n = 0; n < 60; ++n) {  // 0.9 s without a command: the watchdog (0.5 s) trips
    tick_ideal(dut, hal);
  }
  EXPECT_TRUE(dut.telemetry().watchdog_tripped);
  EXPECT_EQ(dut.telemetry().setpoint_rad_s[1], 0.0);
  const double x_stopped = dut.telemetry().pose[0];
  ASSERT_EQ(dut.on_command(go), CommandStatus::kAccepted);  // the same goal: a fresh plan
  tick_ideal(dut, hal);
  EXPECT_NEAR(dut.telemetry().reference[0], x_stopped, 0.01);
  EXPECT_EQ(dut.telemetry().motion_state, MotionState::kFollowing);
}

}  // namespace
}  // namespace omni::firmware
