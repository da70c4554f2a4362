// The bench over LCM against a simulated robot on the same memq:// bus, in lockstep: the results
// must equal the in-process run for the same seed, number for number.

#include "omni/link/lcm_link.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "omni/bench/experiment.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/link/sim_node.hpp"
#include "omni/params_t.hpp"
#include "omni/step_request_t.hpp"
#include "omni/plant/sim_robot.hpp"

#include "../support/same_bits.hpp"

namespace omni::link {
namespace {

// One process, one memq bus: the robot node and the bench's link side by side.
class LoopbackLink final : public RobotLink {
 public:
  LoopbackLink(const plant::RobotConfig& config, bool lockstep)
      : node_(bus_, config, SimNode::Options{"robot", lockstep, "test", {}, {}}) {
    link_ = std::make_unique<LcmLink>(bus_, LcmLink::Options{"robot", lockstep, 0.5, std::nullopt, 0});
  }
  [[nodiscard]] const RobotInfo& info() const override { return link_->info(); }
  LinkStatus send(const Command& c) override { return link_->send(c); }
  LinkStatus next(TickSample& t) override { return link_->next(t); }
  bool set_gains(double kp, double ki) override { return link_->set_gains(kp, ki); }
  bool set_pose(const Pose2& X_WB) override { return link_->set_pose(X_WB); }
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override {
    return link_->send_waypoints(xy);
  }
  bool set_period(double period_s) override { return link_->set_period(period_s); }
  bool set_conditions(const Conditions& c) override { return link_->set_conditions(c); }
  SimNode& node() { return node_; }
  LcmLink& link() { return *link_; }

 private:
  lcm::LCM bus_{"memq://"};
  SimNode node_;
  std::unique_ptr<LcmLink> link_;
};

bench::Scenario triangle() {
  bench::Scenario s;
  s.name = "t";
  s.cycles = 2;
  s.variation.battery_sd_v = 0.2;
  s.variation.rolling_resistance_sd = 0.05;
  s.metrics.cycle_error = true;
  bench::Segment leg;
  leg.command = bench::CommandKind::kWorldTwist;
  leg.values = {0.8, 0.2, 0.0};
  leg.until.kind = bench::EndKind::kDistance;
  leg.until.value = 0.4;
  bench::Segment pause;
  pause.until.value = 0.3;
  s.sequence = {leg, pause};
  return s;
}

TEST(LcmLinkTest, LockstepOverLcmEqualsInProcess) {
  plant::RobotConfig robot;
  robot.tolerances.motor_constant_scale = {1.0, 0.95, 1.05};
  const bench::Scenario s = triangle();
  const bench::ScenarioResult direct = bench::run_scenario(
      s,
      [&robot](const bench::Case&, std::uint64_t seed) {
        plant::RobotConfig c = robot;
        c.sim.seed = seed;
        return std::unique_ptr<RobotLink>(new SimLink(c));
      },
      11);
  const bench::ScenarioResult over_lcm = bench::run_scenario(
      s,
      [&robot](const bench::Case&, std::uint64_t seed) {
        plant::RobotConfig c = robot;
        c.sim.seed = seed;
        return std::unique_ptr<RobotLink>(new LoopbackLink(c, true));
      },
      11);
  ASSERT_TRUE(over_lcm.complete());
  const bench::CaseRun& a = direct.cases[0].run;
  const bench::CaseRun& b = over_lcm.cases[0].run;
  ASSERT_EQ(a.ticks.size(), b.ticks.size());
  for (std::size_t k = 0; k < a.ticks.size(); ++k) {
    const Telemetry& ta = a.ticks[k].telemetry;
    const Telemetry& tb = b.ticks[k].telemetry;
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(ta.counts[i], tb.counts[i]) << "tick " << k;
      ASSERT_EQ(ta.measured_rad_s[i], tb.measured_rad_s[i]) << "tick " << k;
      ASSERT_EQ(ta.pwm[i], tb.pwm[i]) << "tick " << k;
    }
    ASSERT_EQ(ta.battery_v, tb.battery_v) << "tick " << k;  // the conditions went over params_t
    ASSERT_EQ(a.ticks[k].truth->X_WB.x, b.ticks[k].truth->X_WB.x) << "tick " << k;
    ASSERT_EQ(a.ticks[k].odometry.theta, b.ticks[k].odometry.theta) << "tick " << k;
  }
  EXPECT_EQ(direct.cases[0].metrics.get("cycle_error.true.mean_cm"),
            over_lcm.cases[0].metrics.get("cycle_error.true.mean_cm"));
}

// A goto and a path that the robot tracks itself (tracker: robot), on a robot with tolerances.
bench::Scenario onboard_goto_and_path() {
  bench::Scenario s;
  s.name = "onboard";
  s.tracker = bench::Tracker::kRobot;
  bench::Segment go;
  go.name = "goto";
  go.command = bench::CommandKind::kGoto;
  go.motion.x_m = 0.4;
  go.motion.y_m = 0.2;
  go.motion.theta_deg = 30.0;
  go.motion.tolerance.position_m = 0.02;
  go.until.kind = bench::EndKind::kReached;
  go.until.timeout_s = 10.0;
  bench::Segment path;
  path.name = "path";
  path.command = bench::CommandKind::kPath;
  path.motion.waypoints = {{0.6, 0.2}, {0.6, 0.5}, {0.3, 0.5}};
  path.motion.speed_mps = 0.4;
  path.motion.corner_speed_mps = 0.1;
  path.motion.tolerance.position_m = 0.03;
  path.until.kind = bench::EndKind::kReached;
  path.until.timeout_s = 15.0;
  s.sequence = {go, path};
  return s;
}

using omni::testing::same_bits;

TEST(LcmLinkTest, AnOnboardGotoAndPathOverLcmInLockstepEqualInProcessBitForBit) {
  // The pose and the waypoints go over POSE and WAYPOINTS before the step request that must see
  // them: the robot on the bus runs the very ticks the in-process robot runs.
  plant::RobotConfig robot;
  robot.tolerances.motor_constant_scale = {1.0, 0.95, 1.05};
  robot.tolerances.wheel_radius_sd = 0.01;
  const bench::Scenario s = onboard_goto_and_path();
  bench::ScenarioOptions options;
  options.motion = bench::MotionSetup{robot.motion, robot.firmware.pwm_limit};
  const bench::ScenarioResult direct = bench::run_scenario(
      s,
      [&robot](const bench::Case&, std::uint64_t seed) {
        plant::RobotConfig c = robot;
        c.sim.seed = seed;
        return std::unique_ptr<RobotLink>(new SimLink(c));
      },
      13, options);
  plant::RobotConfig started = robot;
  started.sim.seed = 2;  // the reset draws the case's robot
  lcm::LCM bus("memq://");
  SimNode node(bus, started, SimNode::Options{"robot", true, "test", {}, {}});
  const bench::ScenarioResult over_lcm = bench::run_scenario(
      s,
      [&bus](const bench::Case&, std::uint64_t seed) {
        RobotSetup reset;
        reset.seed = seed;
        return std::unique_ptr<RobotLink>(
            new LcmLink(bus, LcmLink::Options{"robot", true, 0.5, reset, 0}));
      },
      13, options);
  ASSERT_TRUE(direct.complete());
  ASSERT_TRUE(over_lcm.complete()) << over_lcm.cases[0].run.incomplete_reason;
  EXPECT_EQ(node.messages_dropped(), 0);
  const bench::Metrics& a = direct.cases[0].metrics;
  const bench::Metrics& b = over_lcm.cases[0].metrics;
  EXPECT_EQ(a.get("segments_timed_out"), 0.0);  // both segments reached: the robot tracked them
  EXPECT_TRUE(std::isfinite(a.get("tracking.final_position_error_m")));
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    EXPECT_EQ(a.values[k].first, b.values[k].first);
    EXPECT_TRUE(same_bits(a.values[k].second, b.values[k].second) ||
                (std::isnan(a.values[k].second) && std::isnan(b.values[k].second)))
        << a.values[k].first << ": " << a.values[k].second << " vs " << b.values[k].second;
  }
  const bench::CaseRun& ra = direct.cases[0].run;
  const bench::CaseRun& rb = over_lcm.cases[0].run;
  ASSERT_EQ(ra.ticks.size(), rb.ticks.size());
  bool followed = false;
  for (std::size_t k = 0; k < ra.ticks.size(); ++k) {
    const Telemetry& ta = ra.ticks[k].telemetry;
    const Telemetry& tb = rb.ticks[k].telemetry;
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(same_bits(ta.pose[i], tb.pose[i])) << "tick " << k;
      ASSERT_TRUE(same_bits(ta.reference[i], tb.reference[i])) << "tick " << k;
      ASSERT_EQ(ta.pwm[i], tb.pwm[i]) << "tick " << k;
    }
    ASSERT_EQ(ta.mode, tb.mode) << "tick " << k;
    ASSERT_EQ(ta.motion_state, tb.motion_state) << "tick " << k;
    ASSERT_EQ(ta.replans, tb.replans) << "tick " << k;
    ASSERT_TRUE(same_bits(ra.ticks[k].truth->X_WB.x, rb.ticks[k].truth->X_WB.x)) << "tick " << k;
    followed = followed || (ta.mode == firmware::Mode::kPath &&
                            ta.motion_state == firmware::MotionState::kFollowing);
  }
  EXPECT_TRUE(followed);  // the path mode ran: the waypoints reached the robot
}

TEST(LcmLinkTest, APoseAndWaypointsReachTheRobotBeforeItsNextTick) {
  plant::RobotConfig robot;
  LoopbackLink dut(robot, true);
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  ASSERT_TRUE(dut.set_pose({1.5, -0.25, 0.5}));
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  // At rest the odometry stays where it was set: the tick after the pose reports it.
  EXPECT_EQ(t.telemetry.pose[0], 1.5);
  EXPECT_EQ(t.telemetry.pose[1], -0.25);
  EXPECT_EQ(t.telemetry.pose[2], 0.5);
  ASSERT_TRUE(dut.send_waypoints({{1.8, -0.25}, {1.8, 0.0}}));
  (void)dut.send(firmware::make_command(firmware::Mode::kPath, 0.3, 0.1, 2.0, 1));
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(t.telemetry.mode, firmware::Mode::kPath);
  EXPECT_EQ(t.telemetry.motion_state, firmware::MotionState::kFollowing);  // all points were there
  EXPECT_EQ(dut.node().messages_dropped(), 0);
}

TEST(LcmLinkTest, WaypointsOfNoPointOrTooManyAreNotSent) {
  plant::RobotConfig robot;
  LoopbackLink dut(robot, true);
  EXPECT_FALSE(dut.send_waypoints({}));
  EXPECT_FALSE(dut.send_waypoints(std::vector<std::array<double, 2>>(
      static_cast<std::size_t>(firmware::kMaxPathPoints) + 1, {0.0, 0.0})));
  EXPECT_TRUE(dut.send_waypoints(std::vector<std::array<double, 2>>(
      static_cast<std::size_t>(firmware::kMaxPathPoints), {0.0, 0.0})));
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(dut.node().messages_dropped(), 0);
}

TEST(LcmLinkTest, ARefusedPoseOrBadWaypointsAreCountedByTheRobot) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  const omni::pose_t nan_pose = encode_pose({std::nan(""), 0.0, 0.0}, 0, 5);
  bus.publish("r/POSE", &nan_pose);
  const omni::waypoints_t too_many = encode_waypoints(
      std::vector<std::array<double, 2>>(static_cast<std::size_t>(firmware::kMaxPathPoints) + 1,
                                         {0.0, 0.0}),
      0, 5);
  bus.publish("r/WAYPOINTS", &too_many);
  const omni::waypoints_t not_finite = encode_waypoints({{0.0, std::nan("")}}, 0, 5);
  bus.publish("r/WAYPOINTS", &not_finite);
  const char junk[] = "not a pose";
  bus.publish("r/POSE", junk, sizeof junk);
  while (bus.handleTimeout(10) > 0) {
  }
  EXPECT_EQ(node.messages_dropped(), 4);
  node.tick();
  EXPECT_EQ(node.current().telemetry.pose[0], 0.0);  // the odometry's pose is as it was
}

TEST(LcmLinkTest, AnotherBenchSettingThePoseOrSendingWaypointsIsToldSo) {
  for (const bool pose : {true, false}) {
    lcm::LCM bus("memq://");
    SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
    LcmLink dut(bus, LcmLink::Options{"r", true, 0.5, std::nullopt, 111});
    TickSample t;
    ASSERT_EQ(dut.next(t), LinkStatus::kOk);
    if (pose) {
      const omni::pose_t other = encode_pose({0.0, 0.0, 0.0}, 0, 222);
      bus.publish("r/POSE", &other);
    } else {
      const omni::waypoints_t other = encode_waypoints({{1.0, 0.0}}, 0, 222);
      bus.publish("r/WAYPOINTS", &other);
    }
    EXPECT_EQ(dut.next(t), LinkStatus::kLost);
    EXPECT_NE(dut.why_lost().find("another bench"), std::string::npos) << dut.why_lost();
    EXPECT_NE(dut.why_lost().find(pose ? "r/POSE" : "r/WAYPOINTS"), std::string::npos) << dut.why_lost();
  }
}

TEST(LcmLinkTest, NoRobotOnTheBusIsAClearError) {
  lcm::LCM bus("memq://");
  try {
    LcmLink dut(bus, LcmLink::Options{"nobody", true, 0.05, std::nullopt, 0});
    ADD_FAILURE() << "connected to nobody";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nobody/STATUS"), std::string::npos) << e.what();
  }
}

TEST(LcmLinkTest, SilentRobotIsReportedLost) {
  // A real-time robot that never ticks: next() gives up after the link timeout, never hangs.
  plant::RobotConfig robot;
  LoopbackLink dut(robot, false);
  TickSample t;
  EXPECT_EQ(dut.next(t), LinkStatus::kLost);
}

TEST(LcmLinkTest, GarbageOnTheCommandChannelIsDroppedAndCounted) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  const char junk[] = "definitely not a command_t";
  bus.publish("r/COMMAND", junk, sizeof junk);
  omni::command_t bad_mode{};
  bad_mode.mode = 9;
  bus.publish("r/COMMAND", &bad_mode);
  while (bus.handleTimeout(10) > 0) {
  }
  EXPECT_EQ(node.messages_dropped(), 2);
  EXPECT_EQ(node.commands_received(), 0);
  node.tick();
  EXPECT_EQ(node.current().telemetry.pwm[0], 0);  // no motion
}

TEST(LcmLinkTest, GainsGoOverParams) {
  plant::RobotConfig robot;
  LoopbackLink dut(robot, true);
  dut.link().set_gains(0.2, 0.4);
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(dut.node().config().firmware.ki, 0.3);  // the config is as built...
  // ...but the firmware runs the new gains: a 10 rad/s step gives u1 = (0.2 + 0.4) 10 = 6.
  (void)dut.send(firmware::make_command(firmware::Mode::kWheelSpeeds, 10.0, 0.0, 0.0, 1));
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(t.telemetry.pwm[0], 6);
}

TEST(LcmLinkTest, ResetRedrawsTheRobotForEachCaseAsInProcess) {
  // One robot on the bus, started with another seed and on the floor; two cases, one lifted with
  // other gains, one at another period: each case's reset must give the in-process robot exactly.
  plant::RobotConfig robot;
  robot.tolerances.wheel_radius_sd = 0.01;  // the instance depends on the seed
  robot.tolerances.motor_constant_sd = 0.05;
  bench::Scenario s;
  s.name = "cases";
  bench::Case lifted;
  lifted.name = "lifted";
  lifted.overrides.lifted = true;
  lifted.overrides.kp = 0.2;
  lifted.overrides.ki = 0.5;
  bench::Case slow;
  slow.name = "slow";
  slow.overrides.period_s = 0.02;
  bench::Segment step;
  step.command = bench::CommandKind::kWheelSpeeds;
  step.values = {5.0, 10.0, -10.0};
  step.until.value = 0.6;
  lifted.sequence = {step};
  slow.sequence = {step};
  s.cases = {lifted, slow};
  const auto configured = [&robot](const bench::Case& c, std::uint64_t seed) {
    plant::RobotConfig config = robot;
    config.sim.seed = seed;
    config.sim.lifted = c.overrides.lifted.value_or(config.sim.lifted);
    config.firmware.period_s = c.overrides.period_s.value_or(config.firmware.period_s);
    config.firmware.kp = c.overrides.kp.value_or(config.firmware.kp);
    config.firmware.ki = c.overrides.ki.value_or(config.firmware.ki);
    return config;
  };
  const bench::ScenarioResult direct = bench::run_scenario(
      s,
      [&](const bench::Case& c, std::uint64_t seed) {
        return std::unique_ptr<RobotLink>(new SimLink(configured(c, seed)));
      },
      23);
  plant::RobotConfig started = robot;
  started.sim.seed = 5;
  lcm::LCM bus("memq://");
  SimNode node(bus, started, SimNode::Options{"robot", true, "test", {}, {}});
  const bench::ScenarioResult over_lcm = bench::run_scenario(
      s,
      [&bus](const bench::Case& c, std::uint64_t seed) {
        RobotSetup reset;
        reset.seed = seed;
        reset.lifted = c.overrides.lifted;
        reset.period_s = c.overrides.period_s;
        reset.kp = c.overrides.kp;
        reset.ki = c.overrides.ki;
        return std::unique_ptr<RobotLink>(
            new LcmLink(bus, LcmLink::Options{"robot", true, 0.5, reset, 0}));
      },
      23);
  ASSERT_TRUE(over_lcm.complete());
  EXPECT_EQ(node.resets(), 2);
  ASSERT_EQ(direct.cases.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const bench::CaseRun& a = direct.cases[c].run;
    const bench::CaseRun& b = over_lcm.cases[c].run;
    ASSERT_EQ(a.ticks.size(), b.ticks.size()) << a.case_name;
    for (std::size_t k = 0; k < a.ticks.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(a.ticks[k].telemetry.counts[i], b.ticks[k].telemetry.counts[i])
            << a.case_name << " tick " << k;
      }
      ASSERT_EQ(a.ticks[k].truth->X_WB.x, b.ticks[k].truth->X_WB.x) << a.case_name << " tick " << k;
    }
  }
  // The cases differ as asked: the lifted robot did not move, the other did.
  EXPECT_EQ(direct.cases[0].run.ticks.back().truth->X_WB.x, 0.0);
  EXPECT_NE(direct.cases[1].run.ticks.back().truth->X_WB.x, 0.0);
}

TEST(LcmLinkTest, AnOutOfRangeResetIsCountedAndTheRobotGoesOn) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  RobotSetup bad;
  bad.period_s = -1.0;
  LcmLink link(bus, LcmLink::Options{"r", true, 0.5, bad, 0});  // still answered with a status
  EXPECT_EQ(node.resets(), 0);
  EXPECT_EQ(node.messages_dropped(), 1);
  EXPECT_DOUBLE_EQ(link.info().period_s, 0.015);
}

TEST(LcmLinkTest, WatchdogStopsTheRobotWhenTheBenchFallsSilent) {
  // The bench sends one command and then nothing, as when it is killed: the firmware on the far
  // side of the bus holds the command for command_timeout_s, then forces the PWM to zero.
  plant::RobotConfig robot;  // command_timeout_s 0.5 s = 34 ticks of 15 ms
  LoopbackLink dut(robot, true);
  (void)dut.send(firmware::make_command(firmware::Mode::kWheelSpeeds, 0.0, 10.0, -10.0, 1));
  TickSample t;
  int last_driven_tick = -1;
  for (int k = 0; k < 60; ++k) {
    ASSERT_EQ(dut.next(t), LinkStatus::kOk);
    if (t.telemetry.pwm[1] != 0 && !t.telemetry.watchdog_tripped) {
      last_driven_tick = k;
    }
  }
  EXPECT_TRUE(t.telemetry.watchdog_tripped);
  EXPECT_EQ(t.telemetry.pwm[1], 0);
  EXPECT_EQ(t.telemetry.pwm[2], 0);
  // Driven until the timeout, not before: 0.5 s / 15 ms = 33.3 ticks.
  EXPECT_GE(last_driven_tick, 30);
  EXPECT_LE(last_driven_tick, 35);
  // The robot then comes to rest.
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  }
  EXPECT_LT(std::abs(t.truth->twist_B.vx) + std::abs(t.truth->twist_B.vy), 1e-3);
}

TEST(LcmLinkTest, TheFaultLayerActsOverLcmAsInProcess) {
  // The same faults, drawn from the same seed, in front of the in-process robot and in front of the
  // robot over LCM in lockstep: the same run, the motor failure sent over params_t.
  bench::Scenario s;
  s.name = "faulty";
  bench::Segment drive;
  drive.command = bench::CommandKind::kWheelSpeeds;
  drive.values = {0.0, 10.0, -10.0};
  drive.until.value = 2.0;
  s.sequence = {drive};
  s.faults.command_loss_pct = 10;
  s.faults.telemetry_loss_pct = 10;
  s.faults.duplicate_pct = 5;
  s.faults.motor_open = {2, 1.0};
  plant::RobotConfig robot;
  const auto direct = bench::run_scenario(
      s,
      [&robot](const bench::Case&, std::uint64_t seed) {
        plant::RobotConfig c = robot;
        c.sim.seed = seed;
        return std::unique_ptr<RobotLink>(new SimLink(c));
      },
      3);
  const auto over_lcm = bench::run_scenario(
      s,
      [&robot](const bench::Case&, std::uint64_t seed) {
        plant::RobotConfig c = robot;
        c.sim.seed = seed;
        return std::unique_ptr<RobotLink>(new LoopbackLink(c, true));
      },
      3);
  ASSERT_TRUE(over_lcm.complete());
  const auto& a = direct.cases[0];
  const auto& b = over_lcm.cases[0];
  ASSERT_EQ(a.run.ticks.size(), b.run.ticks.size());
  EXPECT_EQ(a.run.ticks.back().truth->X_WB.theta, b.run.ticks.back().truth->X_WB.theta);
  EXPECT_EQ(a.metrics.get("faults.commands_lost"), b.metrics.get("faults.commands_lost"));
  EXPECT_GT(b.metrics.get("faults.commands_lost"), 0.0);
  EXPECT_EQ(b.run.ticks.back().truth->current_a[1], 0.0);  // the motor failed over LCM too
}

TEST(LcmLinkTest, AStepRequestBeyondItsLimitIsDroppedAndCounted) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  for (const std::int32_t ticks : {0, -5, 1001, 2000000000}) {
    omni::step_request_t m{};
    m.ticks = ticks;
    bus.publish("r/STEP", &m);
  }
  omni::step_request_t ok{};
  ok.ticks = 1000;
  bus.publish("r/STEP", &ok);
  while (bus.handleTimeout(10) > 0) {
  }
  EXPECT_EQ(node.messages_dropped(), 4);
  EXPECT_EQ(node.ticks(), 1 + 1000);  // the tick at t = 0, published when the node started, and 1000
}

TEST(LcmLinkTest, ThePeriodChangesOverParams) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  omni::params_t m{};
  m.sequence = 5;
  m.set_period = true;
  m.period_s = 0.030;
  bus.publish("r/PARAMS", &m);
  m.sequence = 6;
  m.period_s = 0.0301;  // not a whole number of physics steps: refused and counted
  bus.publish("r/PARAMS", &m);
  while (bus.handleTimeout(10) > 0) {
  }
  EXPECT_EQ(node.messages_dropped(), 1);
  EXPECT_DOUBLE_EQ(node.robot().info().period_s, 0.030);
  const std::uint64_t t0 = node.current().utime_us;
  node.tick();
  EXPECT_EQ(node.current().utime_us - t0, 30000u);
}

// Listens on a channel and keeps the last message's bytes.
class Spy {
 public:
  Spy(lcm::LCM& bus, const std::string& channel) : subscriptions_(bus) {
    subscriptions_.add(channel, &Spy::on_message, this);
  }
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
    const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
    last_.assign(p, p + rbuf->data_size);
    ++count_;
  }
  [[nodiscard]] const std::vector<std::uint8_t>& last() const { return last_; }
  [[nodiscard]] int count() const { return count_; }

 private:
  std::vector<std::uint8_t> last_;
  int count_ = 0;
  Subscriptions subscriptions_;
};

void drain(lcm::LCM& bus) {
  while (bus.handleTimeout(5) > 0) {
  }
}

TEST(LcmLinkTest, ATelemetryFromBeforeAResetArrivingLateIsNotTheNewRunsAndDoesNotLoseIt) {
  // Found from outside: the last telemetry of one case (sequence 68) arriving after the next case's
  // reset made the link drop every new tick up to 68 and report the robot lost.
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  Spy spy(bus, "r/TELEMETRY");
  {
    LcmLink first(bus, LcmLink::Options{"r", true, 0.5, RobotSetup{}, 0});
    TickSample t;
    for (int k = 0; k < 67; ++k) {
      ASSERT_EQ(first.next(t), LinkStatus::kOk);
    }
    EXPECT_EQ(t.telemetry.sequence, 68u);  // 1 at t = 0, then 67 steps
  }
  const std::vector<std::uint8_t> late = spy.last();
  LcmLink dut(bus, LcmLink::Options{"r", true, 0.5, RobotSetup{}, 0});
  bus.publish("r/TELEMETRY", late.data(), static_cast<unsigned>(late.size()));
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(t.telemetry.sequence, 2u);  // the reset robot's first step after its tick at t = 0
  EXPECT_EQ(dut.epoch(), 2);  // two resets so far
  EXPECT_GE(dut.foreign_telemetry(), 1);
}

TEST(LcmLinkTest, AResetRobotNumbersItsTelemetryFromOneInANewEpoch) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  Spy spy(bus, "r/TELEMETRY");
  LcmLink dut(bus, LcmLink::Options{"r", true, 0.5, RobotSetup{}, 0});
  drain(bus);
  omni::telemetry_t m{};
  ASSERT_TRUE(decode_bytes(spy.last().data(), spy.last().size(), m));
  EXPECT_EQ(m.sequence, 1);  // the tick at t = 0 of the reset robot
  EXPECT_EQ(m.epoch, 1);
  EXPECT_EQ(node.epoch(), 1);
}

TEST(LcmLinkTest, ALockstepBenchAgainstARealTimeRobotIsToldWhichFlagToDrop) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", false, "test", {}, {}});
  try {
    LcmLink dut(bus, LcmLink::Options{"r", true, 0.5, std::nullopt, 0});
    FAIL() << "a lockstep link on a real-time robot was accepted";
  } catch (const LinkSetupError& e) {
    EXPECT_NE(std::string(e.what()).find("runs in real time: drop --lockstep"), std::string::npos)
        << e.what();
  }
}

TEST(LcmLinkTest, ARealTimeBenchAgainstALockstepRobotIsToldToPassLockstep) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  try {
    LcmLink dut(bus, LcmLink::Options{"r", false, 0.5, std::nullopt, 0});
    FAIL() << "a real-time link on a lockstep robot was accepted";
  } catch (const LinkSetupError& e) {
    EXPECT_NE(std::string(e.what()).find("runs in lockstep"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pass --lockstep"), std::string::npos) << e.what();
  }
}

TEST(LcmLinkTest, ASecondBenchIsRefusedBeforeItTouchesARobotInUse) {
  // Found by a user: a second bench on the same name reset the robot and wiped out the first's run.
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  // The first bench, driving the robot: a command every 10 ms from its own thread (publishing
  // only; the robot handles them here, in the second bench's waits).
  std::atomic<bool> stop{false};
  std::thread first([&bus, &stop] {
    for (std::uint32_t k = 1; !stop; ++k) {
      const omni::command_t m =
          encode_command(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, k), 0, 111);
      bus.publish("r/COMMAND", &m);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  std::string refused;
  try {
    LcmLink other(bus, LcmLink::Options{"r", true, 0.5, RobotSetup{}, 222});
  } catch (const LinkSetupError& e) {
    refused = e.what();
  }
  stop = true;
  first.join();
  EXPECT_NE(refused.find("is being driven by another bench"), std::string::npos) << refused;
  EXPECT_EQ(node.resets(), 0);  // the robot in use was not reset
}

TEST(LcmLinkTest, ARobotLeftAloneForASecondIsFreeAgain) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  {
    LcmLink first(bus, LcmLink::Options{"r", true, 0.5, RobotSetup{}, 111});
    TickSample t;
    ASSERT_EQ(first.next(t), LinkStatus::kOk);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(LcmLink::kBusyS + 0.1));
  LcmLink second(bus, LcmLink::Options{"r", true, 0.5, RobotSetup{}, 222});  // not refused
  TickSample t;
  EXPECT_EQ(second.next(t), LinkStatus::kOk);
}

TEST(LcmLinkTest, TwoBenchesOnOneRobotAreToldSo) {
  // A client that commands without asking first (or that started within the same instant).
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  LcmLink dut(bus, LcmLink::Options{"r", true, 0.5, std::nullopt, 111});
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  const omni::command_t other =
      encode_command(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, 1), 0, 222);
  bus.publish("r/COMMAND", &other);
  EXPECT_EQ(dut.next(t), LinkStatus::kLost);
  EXPECT_NE(dut.why_lost().find("another bench"), std::string::npos) << dut.why_lost();
  EXPECT_NE(dut.why_lost().find("r/COMMAND"), std::string::npos) << dut.why_lost();
}

TEST(LcmLinkTest, AResetFromAnotherClientDuringARunLosesItWithTheReason) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  LcmLink dut(bus, LcmLink::Options{"r", true, 0.5, RobotSetup{}, 111});
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  omni::params_t reset{};  // another client resets the robot without asking first
  reset.client = 222;
  reset.sequence = 1;
  encode_setup(RobotSetup{}, reset);
  bus.publish("r/PARAMS", &reset);
  EXPECT_EQ(dut.next(t), LinkStatus::kLost);
  EXPECT_NE(dut.why_lost().find("was reset by another client"), std::string::npos) << dut.why_lost();
}

TEST(LcmLinkTest, AWatchingLinkFollowsTheRobotThroughAResetAndMindsNoOtherBench) {
  lcm::LCM bus("memq://");
  SimNode node(bus, plant::RobotConfig{}, SimNode::Options{"r", true, "test", {}, {}});
  LcmLink::Options watching{"r", true, 0.5, RobotSetup{}, 111};
  watching.watch = true;
  LcmLink dut(bus, watching);
  EXPECT_EQ(node.resets(), 0);  // a watcher sends no reset
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  LcmLink bench(bus, LcmLink::Options{"r", true, 0.5, RobotSetup{}, 222});  // resets the robot
  (void)bench.send(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, 1));
  ASSERT_EQ(dut.next(t), LinkStatus::kOk) << dut.why_lost();
  EXPECT_EQ(dut.epoch(), 1);
  EXPECT_EQ(dut.resets_followed(), 1);
  EXPECT_EQ(t.telemetry.sequence, 2u);  // the reset robot's first step after its tick at t = 0
}

TEST(LcmLinkTest, TheStatusSaysWhoTheRobotIs) {
  lcm::LCM bus("memq://");
  plant::RobotConfig robot;
  robot.name = "mine";
  SimNode::Options options{"r7", true, "test", {}, {}};
  options.describe_config = [](const plant::RobotConfig& c) {
    return "name: " + c.name + "\nseed: " + std::to_string(c.sim.seed) + "\n";
  };
  SimNode node(bus, robot, options);
  RobotSetup setup;
  setup.seed = 42;
  LcmLink dut(bus, LcmLink::Options{"r7", true, 0.5, setup, 0});
  EXPECT_EQ(dut.info().name, "mine");
  EXPECT_EQ(dut.info().bus_name, "r7");
  EXPECT_EQ(dut.info().source, "test");
  EXPECT_TRUE(dut.info().lockstep);
  // The configuration that runs: the reset's seed applied.
  EXPECT_EQ(dut.info().config_yaml, "name: mine\nseed: 42\n");
  EXPECT_EQ(dut.info().config_hash, config_hash("name: mine\nseed: 42\n"));
}

}  // namespace
}  // namespace omni::link
