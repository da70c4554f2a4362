// The rig over memq://: the robot on the bus is checked against the scenario's robot before the
// first command, and the run folder records the robot that ran.

#include "omni/rig/rig.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/core/checks.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/link/sim_node.hpp"

namespace omni::rig {
namespace {

bench::Scenario short_drive() {
  bench::Scenario s;
  s.name = "drive";
  bench::Segment drive;
  drive.command = bench::CommandKind::kWheelSpeeds;
  drive.values = {0.0, 5.0, -5.0};
  drive.until.value = 0.3;
  s.sequence = {drive};
  return s;
}

// A simulated robot holding `robot` on a memq bus, as omni-sim would serve it, and a rig for the
// scenario's robot `mine` on the same bus.
struct BusPair {
  explicit BusPair(const plant::RobotConfig& robot) : bus(std::make_shared<lcm::LCM>("memq://")) {
    link::SimNode::Options options{"r", true, "omni-sim", {}, {}};
    options.describe_config = [](const plant::RobotConfig& c) { return config::to_yaml(c); };
    node = std::make_unique<link::SimNode>(*bus, robot, options);
  }
  std::shared_ptr<lcm::LCM> bus;
  std::unique_ptr<link::SimNode> node;
};

LinkSpec lcm_spec() {
  LinkSpec spec;
  spec.kind = LinkSpec::Kind::kLcm;
  spec.name = "r";
  spec.lockstep = true;
  return spec;
}

TEST(RigTest, ARobotOfAnotherPeriodAndRadiusIsRefusedNamingBothValues) {
  // Found by a user: a run against an omni-sim holding another robot (15 ms ticks, r 0.051) exited 0.
  plant::RobotConfig theirs;  // 15 ms, r 0.051 m
  plant::RobotConfig mine;
  mine.firmware.period_s = 0.01;
  mine.geometry.wheel_radius_m = 0.03;
  BusPair pair(theirs);
  const Rig dut(lcm_spec(), mine, "robots/mine.yaml", pair.bus);
  try {
    (void)bench::run_scenario(short_drive(), dut.factory(), 1);
    FAIL() << "another robot was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("firmware.period_s 0.015 s (the scenario's robot: 0.01 s)"), std::string::npos) << text;
    EXPECT_NE(text.find("geometry.wheel_radius_m 0.051 m (the scenario's robot: 0.03 m)"), std::string::npos) << text;
    EXPECT_NE(text.find("robots/mine.yaml"), std::string::npos) << text;
  }
  EXPECT_EQ(pair.node->commands_received(), 0);  // refused before the first command
}

TEST(RigTest, AnotherConfigurationRunsWithAWarningNamingTheKeysAndIsRecordedAsItRan) {
  plant::RobotConfig theirs;
  theirs.sim.battery_v = 6.0;  // a 6 V robot: the same geometry, period and encoder
  plant::RobotConfig mine;
  BusPair pair(theirs);
  const Rig dut(lcm_spec(), mine, "robots/mine.yaml", pair.bus);
  const bench::ScenarioResult result = bench::run_scenario(short_drive(), dut.factory(), 4);
  ASSERT_TRUE(result.complete());
  const std::vector<std::string> warnings = dut.warnings(result);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("runs another configuration"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("sim.battery_v"), std::string::npos) << warnings[0];
  EXPECT_EQ(warnings[0].find("motor."), std::string::npos) << warnings[0];  // only what differs
  const RobotRecord record = dut.record(result);
  const plant::RobotConfig recorded = config::parse_robot_config(record.yaml, "robot.yaml");
  EXPECT_EQ(recorded.sim.battery_v, 6.0);  // the robot that ran, not the scenario's
  EXPECT_EQ(recorded.sim.seed, 4u);
  EXPECT_NE(record.source.find("omni-sim"), std::string::npos) << record.source;
}

TEST(RigTest, TheSameRobotRunsWithoutAWarningAndIsRecordedAsTheScenariosWithTheSeed) {
  plant::RobotConfig robot;
  robot.tolerances.wheel_radius_sd = 0.01;  // the instance depends on the seed: the reset applies it
  BusPair pair(robot);
  const Rig dut(lcm_spec(), robot, "robots/same.yaml", pair.bus);
  const bench::ScenarioResult result = bench::run_scenario(short_drive(), dut.factory(), 9);
  ASSERT_TRUE(result.complete());
  EXPECT_TRUE(dut.warnings(result).empty());
  plant::RobotConfig with_seed = robot;
  with_seed.sim.seed = 9;
  EXPECT_EQ(dut.record(result).yaml, config::to_yaml(with_seed));
}

TEST(RigTest, OverLcmTheRunEqualsTheInProcessRun) {
  plant::RobotConfig robot;
  robot.tolerances.motor_constant_scale = {1.0, 0.97, 1.03};
  BusPair pair(robot);
  bench::Scenario s = short_drive();
  bench::Case only_kp;  // one gain given: the other comes from the robot, in process and over LCM
  only_kp.name = "kp";
  only_kp.overrides.kp = 0.2;
  s.cases = {only_kp};
  const Rig in_process(LinkSpec{}, robot, "robots/x.yaml");
  const Rig over_lcm(lcm_spec(), robot, "robots/x.yaml", pair.bus);
  const bench::ScenarioResult a = bench::run_scenario(s, in_process.factory(), 5);
  const bench::ScenarioResult b = bench::run_scenario(s, over_lcm.factory(), 5);
  ASSERT_TRUE(b.complete());
  ASSERT_EQ(a.cases[0].run.ticks.size(), b.cases[0].run.ticks.size());
  EXPECT_EQ(a.cases[0].run.ticks.back().truth->X_WB.x, b.cases[0].run.ticks.back().truth->X_WB.x);
  EXPECT_EQ(pair.node->config().firmware.kp, 0.2);
  EXPECT_EQ(pair.node->config().firmware.ki, robot.firmware.ki);
}

TEST(RigTest, ACasesSettingsReachItsRobotThroughOnePathAndAreChecked) {
  bench::Case c;
  c.overrides.ki = 0.5;
  c.overrides.lifted = true;
  const plant::RobotConfig base;
  const plant::RobotConfig r = link::configured(base, setup_for_case(c, 42, base));
  EXPECT_EQ(r.firmware.ki, 0.5);
  EXPECT_EQ(r.firmware.kp, base.firmware.kp);
  EXPECT_TRUE(r.sim.lifted);
  EXPECT_EQ(r.sim.seed, 42u);
  c.overrides.period_s = 0.0155;  // not a whole number of 1 ms steps
  EXPECT_THROW((void)link::configured(base, setup_for_case(c, 42, base)), omni::ConfigError);
}

TEST(RigTest, ACaseGivingOneGainTakesTheOtherFromTheRobot) {
  plant::RobotConfig base;
  base.firmware.kp = 0.15;
  base.firmware.ki = 0.35;
  bench::Case c;
  c.overrides.ki = 0.5;
  const link::RobotSetup setup = setup_for_case(c, 3, base);
  EXPECT_EQ(setup.seed, 3u);
  EXPECT_EQ(setup.kp, 0.15);
  EXPECT_EQ(setup.ki, 0.5);
  EXPECT_FALSE(setup_for_case(bench::Case{}, 3, base).kp.has_value());
}

// Found from outside: a run that got no ticks crashed the bench (SIGSEGV in the drift metrics).
// A robot on the bus that answers its status and never sends telemetry (a real-time node nobody
// ticks): every shipped scenario ends incomplete, each missing number with its reason.
TEST(RigTest, EveryShippedScenarioAgainstARobotThatNeverTicksEndsIncompleteWithReasons) {
  BusPair pair(plant::RobotConfig{});
  link::SimNode::Options options{"quiet", false, "omni-sim", {}, {}};
  link::SimNode quiet(*pair.bus, plant::RobotConfig{}, options);  // real time, never run
  LinkSpec spec = lcm_spec();
  spec.name = "quiet";
  spec.lockstep = false;
  spec.timeout_s = 0.05;
  for (const std::string& name : config::shipped_scenarios()) {
    const bench::Scenario s = config::load_scenario(config::resolve_scenario_path(name));
    const Rig dut(spec, plant::RobotConfig{}, "robots/x.yaml", pair.bus);
    bench::ScenarioOptions run_options;
    run_options.motion = motion_setup(plant::RobotConfig{});
    if (!s.team.empty()) {  // a team's robots run in one world, never alone: refused
      EXPECT_THROW((void)bench::run_scenario(s, dut.factory(), s.seed, run_options), std::invalid_argument) << name;
      continue;
    }
    const bench::ScenarioResult r = bench::run_scenario(s, dut.factory(), s.seed, run_options);
    if (s.kinematics_check) {
      continue;  // needs no telemetry
    }
    EXPECT_FALSE(r.complete()) << name;
    EXPECT_EQ(r.incomplete_cause(), bench::IncompleteCause::kNoTelemetry) << name;
    ASSERT_FALSE(r.cases.empty()) << name;
    for (const auto& [metric, value] : r.cases[0].metrics.values) {
      if (std::isnan(value)) {
        EXPECT_FALSE(r.cases[0].metrics.reason(metric).empty()) << name << ": " << metric;
      }
    }
  }
}

}  // namespace
}  // namespace omni::rig
