// omni-view's display-free parts: the projection and the state it draws.

#include "omni/view/view_model.hpp"

#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

namespace omni::view {
namespace {

TEST(ProjectionTest, FloorAndScreenRoundTripWithYUp) {
  Projection p;
  p.centre_x_m = 1.0;
  p.centre_y_m = -2.0;
  p.pixels_per_m = 100.0;
  p.region_x_px = 10.0;
  p.region_w_px = 800.0;
  p.region_h_px = 600.0;
  const auto c = p.to_screen(1.0, -2.0);
  EXPECT_DOUBLE_EQ(c[0], 410.0);  // the centre is in the middle of the region: 10 + 800 / 2
  EXPECT_DOUBLE_EQ(c[1], 300.0);  // 600 / 2
  const auto up = p.to_screen(1.0, -1.0);
  EXPECT_DOUBLE_EQ(up[1], 200.0);  // +y is up the screen: 300 - 1 m x 100 px/m
  const auto right = p.to_screen(1.5, -2.0);
  EXPECT_DOUBLE_EQ(right[0], 460.0);  // 410 + 0.5 m x 100 px/m
  const auto back = p.to_floor(123.0, 456.0);
  const auto again = p.to_screen(back[0], back[1]);
  EXPECT_NEAR(again[0], 123.0, 1e-9);
  EXPECT_NEAR(again[1], 456.0, 1e-9);
}

TEST(ProjectionTest, ZoomKeepsThePointUnderTheCursor) {
  Projection p;
  const auto before = p.to_floor(600.0, 100.0);
  p.zoom_about(2.0, 600.0, 100.0);
  EXPECT_DOUBLE_EQ(p.pixels_per_m, 400.0);  // 2 x the default 200
  const auto after = p.to_floor(600.0, 100.0);
  EXPECT_NEAR(before[0], after[0], 1e-12);
  EXPECT_NEAR(before[1], after[1], 1e-12);
  p.zoom_about(1e9, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(p.pixels_per_m, 5000.0);  // clamped to [5, 5000] px/m
}

TEST(ViewModelTest, PwmColourGoesRedForwardAndBlueBackward) {
  const Rgb rest = pwm_colour(0.0);
  EXPECT_EQ(rest.r, rest.b);
  const Rgb fwd = pwm_colour(255.0);
  EXPECT_EQ(fwd.r, 255);
  EXPECT_LT(fwd.b, 60);  // full scale mixes 150 to 40
  const Rgb back = pwm_colour(-400.0);  // beyond full scale: clamped
  EXPECT_EQ(back.b, 255);
  EXPECT_LT(back.r, 60);  // full scale mixes 150 to 40
}

std::shared_ptr<const RunInfo> run_number(std::uint32_t number) {
  auto run = std::make_shared<RunInfo>();
  run->number = number;
  return run;
}

TEST(ViewModelTest, AMotionSegmentsReferenceGoalAndTargetAreKeptAndClearedAfterIt) {
  const auto run = run_number(1);
  ViewState dut(run, 10);
  Tick tick{link::Telemetry{}, std::nullopt, run};
  for (int k = 0; k < 5; ++k) {
    tick.telemetry.sequence = static_cast<std::uint32_t>(k);
    bench::MotionSample m;
    m.reference = {0.01 * k, 0.0, 0.0};  // 1 cm apart: every one a point of the path
    m.goal = {1.0, 0.0, 0.0};
    m.target = std::array<double, 2>{0.5, 0.2};
    tick.motion = m;
    dut.on_tick(tick);
  }
  EXPECT_EQ(dut.reference_trace().size(), 5u);
  ASSERT_TRUE(dut.goal().has_value());
  EXPECT_DOUBLE_EQ(dut.goal()->x, 1.0);
  ASSERT_TRUE(dut.target().has_value());
  EXPECT_DOUBLE_EQ((*dut.target())[1], 0.2);
  tick.telemetry.sequence = 5;
  tick.motion.reset();  // a stop after it
  dut.on_tick(tick);
  EXPECT_FALSE(dut.goal().has_value());
  EXPECT_FALSE(dut.target().has_value());
  EXPECT_EQ(dut.reference_trace().size(), 5u);  // the path it followed stays drawn
}

TEST(ViewModelTest, ThePlanAheadIsTheLastTicksAndAStopClearsIt) {
  const auto run = run_number(1);
  ViewState dut(run, 10);
  Tick tick{link::Telemetry{}, std::nullopt, run};
  bench::MotionSample m;
  m.ahead = std::make_shared<const std::vector<std::array<double, 2>>>(
      std::vector<std::array<double, 2>>{{0.0, 0.0}, {0.5, 0.1}, {1.0, 0.0}});
  tick.motion = m;
  dut.on_tick(tick);
  ASSERT_TRUE(dut.plan_ahead());
  EXPECT_EQ(dut.plan_ahead()->size(), 3u);
  tick.telemetry.sequence = 1;
  tick.motion->ahead.reset();  // the robot planned again: no plan on the wire
  dut.on_tick(tick);
  EXPECT_FALSE(dut.plan_ahead());
  tick.telemetry.sequence = 2;
  tick.motion = m;
  dut.on_tick(tick);
  tick.telemetry.sequence = 3;
  tick.motion.reset();
  dut.on_tick(tick);
  EXPECT_FALSE(dut.plan_ahead());
}

// A robot in a motion mode that the view does not run (on the bus) sends its reference: the view
// draws that reference path from the telemetry, with no goal; an idle robot's zeros are not drawn.
TEST(ViewModelTest, ARobotsOwnReferenceFromItsTelemetryIsDrawnWhenTheViewDoesNotRunIt) {
  const auto run = run_number(1);
  ViewState dut(run, 10);
  Tick tick{link::Telemetry{}, std::nullopt, run};
  dut.on_tick(tick);  // idle
  EXPECT_TRUE(dut.reference_trace().empty());
  for (int k = 1; k <= 4; ++k) {
    tick.telemetry.sequence = static_cast<std::uint32_t>(k);
    tick.telemetry.motion_state = firmware::MotionState::kFollowing;
    tick.telemetry.reference[0] = 0.02 * k;
    tick.telemetry.reference[1] = 0.01 * k;
    dut.on_tick(tick);
  }
  ASSERT_EQ(dut.reference_trace().size(), 4u);
  EXPECT_DOUBLE_EQ(dut.reference_trace().back().x, 0.08);
  EXPECT_FALSE(dut.goal().has_value());
}

TEST(ViewModelTest, StateIntegratesOdometryAndKeepsBoundedHistory) {
  const auto run = run_number(1);
  ViewState dut(run, 10);
  Tick tick{link::Telemetry{}, link::TruthSample{}, run};
  tick.truth->X_WB = {0.5, 0.25, 0.0};
  dut.on_tick(tick);  // the first tick puts the odometry where the robot is
  EXPECT_DOUBLE_EQ(dut.odometry_pose().x, 0.5);
  // Wheels 2 and 3 turn equal and opposite: "forward", -x in the body frame.
  tick.truth.reset();
  for (int k = 1; k <= 30; ++k) {
    tick.telemetry.sequence = static_cast<std::uint32_t>(k);  // a tick number, +1 every tick
    tick.telemetry.counts[1] = 10 * k;
    tick.telemetry.counts[2] = -10 * k;
    tick.telemetry.pwm[1] = 100;
    dut.on_tick(tick);
  }
  // 30 ticks x 0.051 x 2 x (10 x 2 pi / 550) / sqrt(3) = 0.202 m along -x.
  EXPECT_LT(dut.odometry_pose().x, 0.5 - 0.1);
  EXPECT_NEAR(dut.odometry_pose().y, 0.25, 1e-9);
  EXPECT_EQ(dut.plots().size(), 10u);  // the newest ten
  EXPECT_FLOAT_EQ(dut.plots().back().pwm[1], 100.0F);
  EXPECT_GT(dut.odometry_trace().size(), 5u);  // 6.7 mm a tick, over the 5 mm spacing: 31 points
  EXPECT_EQ(dut.truth_trace().size(), 1u);
  EXPECT_EQ(dut.ticks(), 31);
  EXPECT_DOUBLE_EQ(dut.robot_pose().x, dut.odometry_pose().x);  // no truth now: the estimate is drawn
}

TEST(ViewModelTest, ATickOfAnotherRunEmptiesTheStateForThatRunsRobot) {
  ViewState dut(run_number(1));
  Tick tick{link::Telemetry{}, link::TruthSample{}, run_number(1)};
  tick.truth->X_WB = {1.0, 0.0, 0.0};
  dut.on_tick(tick);
  tick.truth->X_WB = {1.5, 0.0, 0.0};
  tick.telemetry.sequence = 1;
  dut.on_tick(tick);
  ASSERT_EQ(dut.truth_trace().size(), 2u);
  // A fresh robot at the origin (a scenario's next case): its traces start afresh.
  auto next = std::make_shared<RunInfo>();
  next->number = 2;
  next->info.geometry.base_radius_m = 0.2;
  tick.run = next;
  tick.truth->X_WB = {0.0, 0.0, 0.0};
  dut.on_tick(tick);
  EXPECT_EQ(dut.ticks(), 1);
  EXPECT_EQ(dut.truth_trace().size(), 1u);
  EXPECT_EQ(dut.plots().size(), 1u);
  EXPECT_DOUBLE_EQ(dut.odometry_pose().x, 0.0);  // restarted where the new robot is
  EXPECT_EQ(dut.run().number, 2u);
  EXPECT_DOUBLE_EQ(dut.info().geometry.base_radius_m, 0.2);
}

TEST(ViewModelTest, ADuplicateTickIsShownOnceAndItsCountsNeverTakenTwice) {
  // The view's odometry is the runner's own tracker: a duplicate (a reordered or repeated
  // telemetry over LCM) moved the old view's estimate twice.
  const auto run = run_number(1);
  ViewState dut(run);
  Tick tick{link::Telemetry{}, std::nullopt, run};
  dut.on_tick(tick);
  tick.telemetry.sequence = 1;
  tick.telemetry.counts[1] = 100;
  tick.telemetry.counts[2] = -100;
  dut.on_tick(tick);
  const double once = dut.odometry_pose().x;
  dut.on_tick(tick);  // the same telemetry again
  EXPECT_EQ(dut.odometry_pose().x, once);
  EXPECT_EQ(dut.ticks(), 2);
}

TEST(ViewModelTest, ACopyIntegratesOnItsOwn) {
  // The odometry holds its own copy of the kinematics: a copied state needs nothing of the
  // original's (the viewer assigns a fresh state in place at every new run).
  const auto run = run_number(1);
  ViewState original(run);
  Tick tick{link::Telemetry{}, std::nullopt, run};
  original.on_tick(tick);
  ViewState dut = original;
  tick.telemetry.sequence = 1;
  tick.telemetry.counts[1] = 100;
  tick.telemetry.counts[2] = -100;
  dut.on_tick(tick);
  EXPECT_LT(dut.odometry_pose().x, -0.01);  // 0.051 x 2 x (100 x 2 pi / 550) / sqrt(3) = 0.067 m
  EXPECT_DOUBLE_EQ(original.odometry_pose().x, 0.0);
  EXPECT_EQ(original.ticks(), 1);
}

TEST(ViewModelTest, PlotsKeepTheTrueWheelSpeedsWhereSimulated) {
  const auto run = run_number(1);
  ViewState dut(run);
  Tick tick{link::Telemetry{}, std::nullopt, run};
  tick.telemetry.setpoint_rad_s[0] = 5.0;
  tick.telemetry.measured_rad_s[0] = 4.0;
  dut.on_tick(tick);
  EXPECT_FALSE(dut.plots().back().has_truth);
  tick.truth = link::TruthSample{};
  tick.truth->wheel_speed_rad_s[0] = 4.5;
  tick.telemetry.sequence = 1;
  dut.on_tick(tick);
  EXPECT_TRUE(dut.plots().back().has_truth);
  EXPECT_FLOAT_EQ(dut.plots().back().truth[0], 4.5F);
  EXPECT_FLOAT_EQ(dut.plots().back().setpoint[0], 5.0F);
  EXPECT_FLOAT_EQ(dut.plots().back().measured[0], 4.0F);
}

TEST(AxisScaleTest, StepsAreOneTwoOrFiveTimesAPowerOfTenAndHoldTheValues) {
  constexpr double kTol = 1e-12;
  // Wheel speeds of the paper's forward run: (hi - lo) / 4 = 4.245 -> step 5, out to -10 and 10.
  const AxisScale forward = axis_scale(-8.49, 8.49, 4);
  EXPECT_NEAR(forward.step, 5.0, kTol);
  EXPECT_NEAR(forward.lo, -10.0, kTol);
  EXPECT_NEAR(forward.hi, 10.0, kTol);
  ASSERT_EQ(forward.ticks.size(), 5u);  // -10, -5, 0, 5, 10
  EXPECT_NEAR(forward.ticks[2], 0.0, kTol);
  EXPECT_EQ(forward.decimals, 0);
  // 0.37 / 4 = 0.0925 -> step 0.1, [0, 0.4], one decimal.
  const AxisScale small = axis_scale(0.0, 0.37, 4);
  EXPECT_NEAR(small.step, 0.1, kTol);
  EXPECT_NEAR(small.hi, 0.4, kTol);
  EXPECT_EQ(small.ticks.size(), 5u);
  EXPECT_EQ(small.decimals, 1);
  // 10 / 4 = 2.5 -> step 5: 0, 5, 10 (the values already on whole steps stay the ends).
  const AxisScale whole = axis_scale(0.0, 10.0, 4);
  EXPECT_NEAR(whole.step, 5.0, kTol);
  EXPECT_EQ(whole.ticks.size(), 3u);
}

TEST(AxisScaleTest, AnEmptyRangeIsWidenedByOneEachWay) {
  const AxisScale dut = axis_scale(0.0, 0.0, 4);  // a robot at rest: [-1, 1] in steps of 0.5
  EXPECT_DOUBLE_EQ(dut.lo, -1.0);
  EXPECT_DOUBLE_EQ(dut.hi, 1.0);
  EXPECT_DOUBLE_EQ(dut.step, 0.5);
  EXPECT_EQ(dut.decimals, 1);
}

TEST(ArenaTest, BoxCornersAreTheCentrePlusTheRotatedHalfSizes) {
  constexpr double kTol = 1e-12;
  plant::StaticBox box;
  box.x_m = 1.0;
  box.y_m = 2.0;
  box.half_width_m = 0.5;
  box.half_height_m = 0.1;
  box.angle_rad = std::numbers::pi / 2.0;
  const auto dut = box_corners(box);
  // Rot(90 deg) (u, v) = (-v, u): (-0.5, -0.1) -> (0.1, -0.5), (0.5, 0.1) -> (-0.1, 0.5).
  EXPECT_NEAR(dut[0][0], 1.1, kTol);
  EXPECT_NEAR(dut[0][1], 1.5, kTol);
  EXPECT_NEAR(dut[2][0], 0.9, kTol);
  EXPECT_NEAR(dut[2][1], 2.5, kTol);
}

// A run of member `member` of a world of `members` robots.
std::shared_ptr<const RunInfo> member_run(std::uint32_t number, std::uint32_t world, std::size_t member,
                                          std::size_t members, const std::string& name) {
  auto run = std::make_shared<RunInfo>();
  run->number = number;
  run->world = world;
  run->member = member;
  run->members = members;
  run->member_name = name;
  return run;
}

// A tick of run with ground truth at (x, y), sequence seq.
Tick truth_tick(const std::shared_ptr<const RunInfo>& run, std::uint32_t seq, double x_m, double y_m) {
  Tick t{link::Telemetry{}, link::TruthSample{}, run};
  t.telemetry.sequence = seq;
  t.truth->X_WB = {x_m, y_m, 0.0};
  return t;
}

TEST(TeamViewTest, EachMembersTicksGoToItsOwnStateAndTheBallToItsPath) {
  const auto a = member_run(1, 1, 0, 2, "a");
  const auto b = member_run(2, 1, 1, 2, "b");
  TeamView dut(a);
  ASSERT_EQ(dut.size(), 2u);  // the world's two, before any tick
  for (std::uint32_t k = 0; k < 4; ++k) {
    Tick ta = truth_tick(a, k, 0.01 * k, 0.0);  // a drives along +x, 1 cm a tick
    ta.ball = BallSample{0.5, 0.02 * k, 0.0215};  // the ball rolls along +y, 2 cm a tick
    dut.on_tick(ta);
    dut.on_tick(truth_tick(b, k, 1.0, -0.01 * k));  // b along -y
  }
  EXPECT_EQ(dut.member(0).ticks(), 4);
  EXPECT_EQ(dut.member(1).ticks(), 4);
  EXPECT_DOUBLE_EQ(dut.member(0).robot_pose().x, 0.03);  // its last tick's truth: 3 x 1 cm
  EXPECT_DOUBLE_EQ(dut.member(1).robot_pose().y, -0.03);
  EXPECT_EQ(dut.member(1).truth_trace().size(), 4u);  // 1 cm apart: every one a point
  EXPECT_EQ(dut.name(0), "a");
  EXPECT_EQ(dut.name(1), "b");
  ASSERT_TRUE(dut.ball().has_value());
  EXPECT_DOUBLE_EQ(dut.ball()->y_m, 0.06);  // 3 x 2 cm
  EXPECT_EQ(dut.ball_trace().size(), 4u);
  EXPECT_EQ(dut.selected(), 0u);
  dut.select(1);
  EXPECT_DOUBLE_EQ(dut.shown().robot_pose().x, 1.0);  // b's
}

TEST(TeamViewTest, ATickOfAnotherWorldEmptiesItAndTheSelectionStaysWithinTheMembers) {
  const auto a = member_run(1, 1, 0, 3, "a");
  const auto c = member_run(3, 1, 2, 3, "c");
  TeamView dut(a);
  Tick ball_tick = truth_tick(c, 0, 2.0, 0.0);
  ball_tick.ball = BallSample{0.1, 0.1, 0.02};
  dut.on_tick(ball_tick);
  dut.select(2);
  EXPECT_EQ(dut.selected(), 2u);
  EXPECT_DOUBLE_EQ(dut.shown().robot_pose().x, 2.0);
  // A robot alone (a single robot's scenario: a world of its own) comes next.
  const auto alone = member_run(4, 2, 0, 1, "");
  dut.on_tick(truth_tick(alone, 0, -1.0, 0.0));
  EXPECT_EQ(dut.world(), 2u);
  EXPECT_EQ(dut.size(), 1u);
  EXPECT_EQ(dut.selected(), 0u);  // 2 is past the one member
  EXPECT_DOUBLE_EQ(dut.shown().robot_pose().x, -1.0);
  EXPECT_FALSE(dut.ball().has_value());  // the team's ball went with its world
  EXPECT_TRUE(dut.ball_trace().empty());
}

TEST(TeamViewTest, MemberColoursStartAtTheRobotsOwnAndDiffer) {
  EXPECT_EQ(member_colour(0).r, kRobot.r);
  EXPECT_EQ(member_colour(0).g, kRobot.g);
  EXPECT_EQ(member_colour(0).b, kRobot.b);
  for (std::size_t i = 0; i < 6; ++i) {
    for (std::size_t j = i + 1; j < 6; ++j) {
      const Rgb x = member_colour(i);
      const Rgb y = member_colour(j);
      EXPECT_GT(std::abs(x.r - y.r) + std::abs(x.g - y.g) + std::abs(x.b - y.b), 60) << i << " " << j;
    }
  }
}

}  // namespace
}  // namespace omni::view
