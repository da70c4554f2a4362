// Motion segments as the bench runs them: the reference and its tracker on an ideal plant (it
// reaches every goal), then through run_scenario on the simulated robot (the segment ends when the
// odometry is there, the tracking metrics are numbers, the same bit for bit live and replayed), a
// turn ended by its heading, and a motion sequence without the robot's settings refused.
#include "omni/bench/motion_reference.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "omni/bench/experiment.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/link/sim_link.hpp"

#include "../support/constants.hpp"
#include "../support/sim_factory.hpp"

namespace omni::bench {
namespace {

using omni::testing::kTickS;
using omni::testing::sim_factory;

Segment motion_segment(CommandKind kind) {
  Segment s;
  s.name = to_string(kind);
  s.command = kind;
  s.until.kind = EndKind::kReached;
  s.until.timeout_s = 30.0;
  return s;
}

// Ticks of an ideal plant (the twist held exactly each tick) until reached, or -1.
int ticks_to_reach(MotionReference& dut, Pose2 X_WB, double limit_s) {
  for (int k = 0; k * kTickS < limit_s; ++k) {
    const double t = k * kTickS;
    if (dut.reached(t, X_WB)) {
      return k;
    }
    X_WB = integrate(X_WB, dut.command(t, X_WB), kTickS);
  }
  return -1;
}

TEST(MotionReferenceTest, OnAnIdealPlantEveryCommandReachesItsGoal) {
  MotionSetup setup;
  setup.settings.lead_s = 0.0;  // the ideal plant has no lag to lead
  Segment go = motion_segment(CommandKind::kGoto);
  go.motion.x_m = 1.0;
  go.motion.y_m = -0.5;
  go.motion.theta_deg = 90.0;
  Segment path = motion_segment(CommandKind::kPath);
  path.motion.waypoints = {{1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  path.motion.speed_mps = 0.5;
  path.motion.corner_speed_mps = 0.1;
  Segment circle = motion_segment(CommandKind::kCircle);
  circle.motion.radius_m = 0.5;
  circle.motion.speed_mps = 0.3;
  Segment eight = motion_segment(CommandKind::kFigureEight);
  eight.motion.size_m = 1.6;
  eight.motion.speed_mps = 0.3;
  Segment ball = motion_segment(CommandKind::kIntercept);
  ball.motion.target = {1.0, 0.5, 0.1, -0.2, false, 0, 0, 0, 0};
  for (const Segment& seg : {go, path, circle, eight, ball}) {
    SCOPED_TRACE(seg.name);
    const Pose2 start{0.2, 0.1, 0.3};
    MotionReference dut(seg, start, setup, kTickS);
    ASSERT_TRUE(dut.planned());
    const MotionSample first = dut.sample(0.0);
    EXPECT_NEAR(first.reference.x, start.x, 1e-12);  // the plan starts where the robot is
    EXPECT_NEAR(first.reference.y, start.y, 1e-12);
    EXPECT_GT(first.plan_time_s, 0.0);
    const int k = ticks_to_reach(dut, start, first.plan_time_s + 10.0);
    ASSERT_GE(k, 0);
    EXPECT_EQ(dut.sample(k * kTickS).replans, 0);  // never far from its plan
    if (seg.command != CommandKind::kIntercept) {
      EXPECT_GE(k * kTickS, first.plan_time_s - 1e-9);  // not before the plan has run out
    }
  }
}

TEST(MotionReferenceTest, AGotoFarBehindItsPlanIsPlannedAgainFromTheEstimate) {
  MotionSetup setup;
  Segment go = motion_segment(CommandKind::kGoto);
  go.motion.x_m = 2.0;
  MotionReference dut(go, {}, setup, kTickS);
  (void)dut.command(1.5, Pose2{});  // the plan is 0.6 m ahead by then; the robot has not moved
  EXPECT_EQ(dut.sample(1.5).replans, 1);
  EXPECT_NEAR(dut.sample(1.5).reference.x, 0.0, 1e-12);  // the new plan starts at the estimate
}

// A plant that does 70 % of what it is told arrives late at the meeting point; the ball has gone
// on, and the intercept is planned again to where the ball is going, until it is met.
TEST(MotionReferenceTest, AnInterceptThatArrivesLateIsPlannedAgainUntilItMeetsTheTarget) {
  Segment ball = motion_segment(CommandKind::kIntercept);
  ball.motion.target = {1.5, 0.0, 0.0, 0.25, false, 0, 0, 0, 0};
  MotionSetup setup;
  setup.settings.lead_s = 0.0;
  // The tracker corrects the lag, but only towards the meeting point it planned.
  setup.settings.replan_threshold_m = 100.0;  // nor planned away while the plan runs
  MotionReference dut(ball, {}, setup, kTickS);
  Pose2 X_WB;
  int k = 0;
  for (; k * kTickS < 30.0 && !dut.reached(k * kTickS, X_WB); ++k) {
    const Twist2 twist = dut.command(k * kTickS, X_WB);
    X_WB = integrate(X_WB, {0.7 * twist.vx, 0.7 * twist.vy, 0.7 * twist.omega}, kTickS);
  }
  EXPECT_LT(k * kTickS, 30.0) << "never met";
  EXPECT_GE(dut.sample(k * kTickS).replans, 1);
}

// Found by a new user: a small robot facing 90 deg stopped 2.5 cm short of a ball at rest, its
// wheels held by their friction, and was planned again from where it stood 38 times until its 20 s
// timeout. The reference now holds the ball, and the gap closes as a goto's does.
TEST(MotionRunTest, AnInterceptOfABallAtRestReachesItAsAGotoWould) {
  const plant::RobotConfig small = config::parse_robot_config(
      "name: small\ngeometry: {wheel_radius_m: 0.03, base_radius_m: 0.09}\nchassis: {mass_kg: 1.2}\n"
      "motor: {rated_voltage_v: 6, no_load_speed_rad_s: 30, stall_current_a: 1.2}\n"
      "encoder: {counts_per_rev: 1440}\nfirmware: {period_s: 0.01}\nsim: {battery_v: 6}\n",
      "small.yaml");
  Scenario s;
  s.name = "ball at rest";
  Segment face = motion_segment(CommandKind::kGoto);
  face.motion.x_m = 0.3;
  face.motion.y_m = 0.2;
  face.motion.theta_deg = 90.0;
  Segment ball = motion_segment(CommandKind::kIntercept);
  ball.motion.target.x_m = 0.6;
  ball.motion.target.y_m = 0.4;
  ball.until.timeout_s = 20.0;
  s.sequence = {face, ball};
  ScenarioOptions options;
  options.motion = MotionSetup{small.motion, small.firmware.pwm_limit};
  const LinkFactory make = [&small](const Case&, std::uint64_t) {
    return std::unique_ptr<link::RobotLink>(new link::SimLink(small));
  };
  const ScenarioResult r = run_scenario(s, make, 1, options);
  const Metrics& m = r.cases[0].metrics;
  EXPECT_EQ(m.get("segments_timed_out"), 0.0);
  EXPECT_LT(m.get("tracking.intercept_time_s"), 10.0);
  EXPECT_LE(m.get("tracking.estimate.final_position_error_m"), 0.01);
}

TEST(MotionReferenceTest, ATargetThatOutrunsTheRobotHasNoPlanAndIsNeverReached) {
  Segment ball = motion_segment(CommandKind::kIntercept);
  ball.motion.target = {1.0, 0.0, 3.0, 0.0, false, 0, 0, 0, 0};
  MotionReference dut(ball, {}, MotionSetup{}, kTickS);
  EXPECT_FALSE(dut.planned());
  EXPECT_TRUE(std::isnan(dut.sample(0.0).plan_time_s));
  EXPECT_FALSE(dut.reached(1.0, Pose2{}));
}

Scenario goto_and_turn() {
  Scenario s;
  s.name = "m";
  Segment go = motion_segment(CommandKind::kGoto);
  go.motion.x_m = 0.5;
  go.motion.y_m = 0.5;
  go.motion.tolerance.position_m = 0.02;
  Segment turn;
  turn.command = CommandKind::kBodyTwist;
  turn.values = {0.0, 0.0, 2.0};
  turn.until.kind = EndKind::kTurned;
  turn.until.value = 360.0;
  s.sequence = {go, turn};
  return s;
}

TEST(MotionRunTest, AGotoEndsWhenTheOdometryIsThereAndATurnWhenItHasTurned) {
  ScenarioOptions options;
  options.motion = MotionSetup{};
  const ScenarioResult r = run_scenario(goto_and_turn(), sim_factory(), 1, options);
  ASSERT_EQ(r.cases.size(), 1u);
  const CaseRun& run = r.cases[0].run;
  const Metrics& m = r.cases[0].metrics;
  EXPECT_EQ(m.get("segments_timed_out"), 0.0);
  ASSERT_EQ(run.spans.size(), 2u);
  const TickRecord& end = run.ticks[run.spans[0].last];
  EXPECT_LE(std::hypot(end.odometry.x - 0.5, end.odometry.y - 0.5), 0.02);
  EXPECT_EQ(m.get("tracking.estimate.final_position_error_m"),
            std::hypot(end.odometry.x - 0.5, end.odometry.y - 0.5));
  ASSERT_TRUE(end.motion.has_value());
  EXPECT_DOUBLE_EQ(end.motion->goal.x, 0.5);
  for (const char* name : {"tracking.rms_displacement_m", "tracking.max_displacement_m",
                           "tracking.rms_heading_error_deg", "tracking.final_position_error_m",
                           "tracking.overshoot_m", "tracking.time_s", "tracking.plan_time_s",
                           "tracking.pwm_limit_time_s", "tracking.replans"}) {
    EXPECT_TRUE(std::isfinite(m.get(name))) << name << ": " << m.reason(name);
  }
  EXPECT_GT(m.get("tracking.time_s"), m.get("tracking.plan_time_s"));  // the tolerance cost time
  // The turn: the odometry's heading turned 360 deg at its last tick, not yet at the one before.
  const double theta0 = run.ticks[run.spans[1].first - 1].odometry.theta;
  const double turned = run.ticks[run.spans[1].last].odometry.theta - theta0;
  const double before = run.ticks[run.spans[1].last - 1].odometry.theta - theta0;
  EXPECT_GE(turned, 2.0 * 3.14159265358979323846 - 1e-9);
  EXPECT_LT(before, 2.0 * 3.14159265358979323846);
  EXPECT_FALSE(run.ticks[run.spans[1].last].motion.has_value());  // a twist has no reference
}

TEST(MotionRunTest, TheTrackingMetricsAreTheSameLiveAndReplayedAndRunAgain) {
  ScenarioOptions options;
  options.motion = MotionSetup{};
  const ScenarioResult a = run_scenario(goto_and_turn(), sim_factory(), 3, options);
  const ScenarioResult b = run_scenario(goto_and_turn(), sim_factory(), 3, options);
  const Metrics replayed = compute_metrics(goto_and_turn(), a.cases[0].run);
  for (const auto& [name, value] : a.cases[0].metrics.values) {
    if (name.rfind("tracking.", 0) == 0) {
      EXPECT_EQ(value, b.cases[0].metrics.get(name)) << name;
      EXPECT_EQ(value, replayed.get(name)) << name;
    }
  }
}

// Onboard (the firmware plans and tracks on its own odometry) equals offboard (the bench plans and
// tracks on the same odometry, from the same counts) bit for bit: every metric and every tick's
// wheel setpoints, for a goto started away from the origin, a path and a figure-eight.
TEST(MotionRunTest, OnboardEqualsOffboardOnTheSameOdometry) {
  Scenario s = goto_and_turn();
  Segment path = motion_segment(CommandKind::kPath);
  path.motion.waypoints = {{0.8, 0.5}, {0.8, 0.9}, {0.3, 0.9}};
  path.motion.speed_mps = 0.4;
  path.motion.corner_speed_mps = 0.1;
  path.motion.tolerance.position_m = 0.03;
  Segment eight = motion_segment(CommandKind::kFigureEight);
  eight.motion.size_m = 0.8;
  eight.motion.speed_mps = 0.3;
  eight.motion.laps = 1.0;
  eight.motion.tolerance.position_m = 0.05;
  eight.motion.tolerance.heading_deg = 5.0;
  s.sequence.insert(s.sequence.begin() + 1, {path, eight});
  s.cases = {Case{"bench", {}, {}, {}}, Case{"robot", {}, {}, {}}};
  s.cases[1].overrides.tracker = Tracker::kRobot;
  ScenarioOptions options;
  options.motion = MotionSetup{};
  options.keep_ticks = true;
  const ScenarioResult r = run_scenario(s, sim_factory(), 5, options);
  ASSERT_EQ(r.cases.size(), 2u);
  const CaseRun& bench = r.cases[0].run;
  const CaseRun& robot = r.cases[1].run;
  EXPECT_EQ(r.cases[0].metrics.get("segments_timed_out"), 0.0);
  ASSERT_EQ(bench.ticks.size(), robot.ticks.size());
  for (std::size_t k = 0; k < bench.ticks.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(bench.ticks[k].telemetry.setpoint_rad_s[i], robot.ticks[k].telemetry.setpoint_rad_s[i])
          << "tick " << k;
    }
    if (bench.ticks[k].motion) {
      ASSERT_TRUE(robot.ticks[k].motion.has_value());
      EXPECT_EQ(bench.ticks[k].motion->reference.x, robot.ticks[k].motion->reference.x) << "tick " << k;
      EXPECT_EQ(bench.ticks[k].motion->estimate.theta, robot.ticks[k].motion->estimate.theta) << "tick " << k;
    }
  }
  // The robot was told to go, not how: its commands are the goals, the bench's are twists.
  EXPECT_EQ(robot.ticks[robot.spans[0].first].telemetry.mode, firmware::Mode::kGoto);
  EXPECT_EQ(bench.ticks[bench.spans[0].first].telemetry.mode, firmware::Mode::kBodyTwist);
  for (const auto& [name, value] : r.cases[0].metrics.values) {
    EXPECT_EQ(value, r.cases[1].metrics.get(name)) << name;
  }
}

// The plan ahead that a view draws: the reference from the tick on to its end, the first point the
// tick's reference and the last the goal; asked of the run, every motion tick carries it, bench or
// robot tracking, and it changes no number.
TEST(MotionReferenceTest, ThePlanAheadRunsFromTheTicksReferenceToTheGoal) {
  Segment go = motion_segment(CommandKind::kGoto);
  go.motion.x_m = 0.6;
  go.motion.y_m = -0.3;
  go.motion.theta_deg = 60.0;
  const MotionReference dut(go, Pose2{0.1, 0.2, 0.0}, MotionSetup{}, kTickS);
  const double t = 0.4;
  const auto ahead = dut.ahead(t, 16);
  ASSERT_EQ(ahead.size(), 16u);
  EXPECT_EQ(ahead.front()[0], dut.sample(t).reference.x);
  EXPECT_EQ(ahead.front()[1], dut.sample(t).reference.y);
  EXPECT_DOUBLE_EQ(ahead.back()[0], 0.6);
  EXPECT_DOUBLE_EQ(ahead.back()[1], -0.3);
  const auto ended = dut.ahead(60.0, 16);  // long after the plan's end: its one point, the goal
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_DOUBLE_EQ(ended[0][0], 0.6);
}

TEST(MotionRunTest, EveryMotionTickCarriesThePlanAheadWhenAskedAndNoNumberMoves) {
  Scenario s = goto_and_turn();
  Segment path = motion_segment(CommandKind::kPath);
  path.motion.waypoints = {{0.8, 0.5}, {0.8, 0.9}};
  path.motion.speed_mps = 0.4;
  path.motion.corner_speed_mps = 0.1;
  s.sequence.insert(s.sequence.begin() + 1, path);
  s.cases = {Case{"bench", {}, {}, {}}, Case{"robot", {}, {}, {}}};
  s.cases[1].overrides.tracker = Tracker::kRobot;
  ScenarioOptions plain;
  plain.motion = MotionSetup{};
  ScenarioOptions drawn = plain;
  drawn.plan_ahead_points = 8;
  const ScenarioResult a = run_scenario(s, sim_factory(), 2, plain);
  const ScenarioResult b = run_scenario(s, sim_factory(), 2, drawn);
  for (std::size_t c = 0; c < 2; ++c) {
    std::size_t motion_ticks = 0;
    for (const TickRecord& rec : b.cases[c].run.ticks) {
      if (!rec.motion) {
        continue;
      }
      ++motion_ticks;
      ASSERT_TRUE(rec.motion->ahead) << "case " << c << " tick " << rec.tick;
      ASSERT_GE(rec.motion->ahead->size(), 1u);
      EXPECT_DOUBLE_EQ(rec.motion->ahead->back()[0], rec.motion->goal.x);
      EXPECT_DOUBLE_EQ(rec.motion->ahead->back()[1], rec.motion->goal.y);
    }
    EXPECT_GT(motion_ticks, 100u);
    for (const TickRecord& rec : a.cases[c].run.ticks) {
      EXPECT_FALSE(rec.motion && rec.motion->ahead);  // not asked: not carried
    }
    for (const auto& [name, value] : a.cases[c].metrics.values) {
      EXPECT_TRUE(value == b.cases[c].metrics.get(name) || (std::isnan(value) && std::isnan(b.cases[c].metrics.get(name))))
          << name;
    }
  }
}

TEST(MotionRunTest, ARobotThatTakesNoPoseEndsAnOnboardRunRefused) {
  Scenario s = goto_and_turn();
  s.tracker = Tracker::kRobot;
  ScenarioOptions options;
  options.motion = MotionSetup{};
  const LinkFactory deaf = [](const Case&, std::uint64_t) {
    // An older firmware: everything a SimLink does but the pose.
    struct NoPose : link::RobotLink {
      link::SimLink inner{plant::RobotConfig{}};
      const link::RobotInfo& info() const override { return inner.info(); }
      link::LinkStatus send(const link::Command& c) override { return inner.send(c); }
      link::LinkStatus next(link::TickSample& t) override { return inner.next(t); }
      bool set_gains(double kp, double ki) override { return inner.set_gains(kp, ki); }
      bool set_period(double period_s) override { return inner.set_period(period_s); }
      bool set_conditions(const link::Conditions& c) override { return inner.set_conditions(c); }
    };
    return std::unique_ptr<link::RobotLink>(new NoPose);
  };
  const ScenarioResult r = run_scenario(s, deaf, 1, options);
  EXPECT_FALSE(r.cases[0].run.complete);
  EXPECT_EQ(r.cases[0].run.incomplete_cause, IncompleteCause::kRefused);
}

TEST(MotionRunTest, AMotionSequenceWithoutTheRobotsSettingsIsRefusedBeforeAnythingIsSent) {
  try {
    (void)run_scenario(goto_and_turn(), sim_factory(), 1);
    FAIL() << "a motion sequence ran without motion settings";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs the robot's motion settings"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omni::bench
