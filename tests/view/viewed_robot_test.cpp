// The robots omni-view drives: the simulator, a robot on the bus (memq://) and a recording, with
// the controls bound to each and the configuration the view knows it by.

#include "omni/view/viewed_robot.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/lcm_log.hpp"

#include "omni/config/robot_file.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/link/sim_node.hpp"
#include "omni/link/world_node.hpp"
#include "omni/rig/loaded.hpp"
#include "omni/rig/team.hpp"
#include "omni/world_step_t.hpp"

namespace omni::view {
namespace {

constexpr double kTimeoutS = 0.5;

plant::RobotConfig robot_with_gains(double kp, double ki) {
  plant::RobotConfig c;
  c.firmware.kp = kp;
  c.firmware.ki = ki;
  return c;
}

link::SimNode::Options node_options(bool lockstep) {
  link::SimNode::Options o{"r", lockstep, "test", {}, {}};
  o.describe_config = [](const plant::RobotConfig& c) { return config::to_yaml(c); };
  return o;
}

TEST(ViewedRobotTest, TheConfigurationTheRobotSendsIsTheOneKnown) {
  link::RobotInfo info;
  info.config_yaml = config::to_yaml(robot_with_gains(0.25, 0.75));
  info.config_source = "omni-sim --robot-config mine.yaml";
  const KnownConfig dut = config_of(info, robot_with_gains(0.1, 0.3), "robots/paper.yaml");
  EXPECT_TRUE(dut.known);
  EXPECT_DOUBLE_EQ(dut.config.firmware.kp, 0.25);
  EXPECT_DOUBLE_EQ(dut.config.firmware.ki, 0.75);
  EXPECT_EQ(dut.source, "omni-sim --robot-config mine.yaml");
}

TEST(ViewedRobotTest, ARobotThatSendsNoConfigurationHasGainsUnknownAndTheRobotFilesGains) {
  const KnownConfig dut = config_of(link::RobotInfo{}, robot_with_gains(0.1, 0.3), "robots/paper.yaml");
  EXPECT_FALSE(dut.known);
  EXPECT_DOUBLE_EQ(dut.config.firmware.kp, 0.1);
  EXPECT_DOUBLE_EQ(dut.config.firmware.ki, 0.3);
  EXPECT_EQ(dut.source.rfind("gains unknown", 0), 0u) << dut.source;
  EXPECT_NE(dut.source.find("sends no configuration"), std::string::npos) << dut.source;
  EXPECT_NE(dut.source.find("robots/paper.yaml"), std::string::npos) << dut.source;
}

TEST(ViewedRobotTest, AConfigurationThatDoesNotReadIsUnknownAndSaysWhy) {
  link::RobotInfo info;
  info.config_yaml = "firmware:\n  kp: -4\n";
  const KnownConfig dut = config_of(info, robot_with_gains(0.1, 0.3), "robots/paper.yaml");
  EXPECT_FALSE(dut.known);
  EXPECT_DOUBLE_EQ(dut.config.firmware.kp, 0.1);
  EXPECT_NE(dut.source.find("firmware.kp"), std::string::npos) << dut.source;
}

TEST(ViewedRobotTest, TheSimulatorTakesGainsAndPeriodsInRangeAndRefusesOthers) {
  ViewedRobot dut = sim_robot(plant::RobotConfig{});
  EXPECT_TRUE(dut.config.known);
  EXPECT_FALSE(dut.self_paced);
  EXPECT_TRUE(dut.command_from_start);
  EXPECT_TRUE(dut.controls.set_gains(0.2, 0.4));
  EXPECT_FALSE(dut.controls.set_gains(2000.0, 0.4));  // beyond [0, 1000]
  EXPECT_TRUE(dut.controls.set_period(0.03));
  EXPECT_FALSE(dut.controls.set_period(0.0155));  // 15.5 physics steps of 1 ms
  link::TickSample t;
  ASSERT_EQ(dut.link->next(t), link::LinkStatus::kOk);
  EXPECT_DOUBLE_EQ(dut.link->info().period_s, 0.03);
}

TEST(ViewedRobotTest, EachCaseOfAScenarioRunsOnItsRobotWithTheCasesSettings) {
  const ViewedRobotFactory dut = sim_case_factory(robot_with_gains(0.1, 0.3));
  bench::Case gentle;
  gentle.name = "gentle";
  gentle.overrides.ki = 0.05;  // one gain given: the other from the robot, as omni-bench runs it
  const ViewedRobot robot = dut(gentle, 7);
  EXPECT_TRUE(robot.config.known);
  EXPECT_DOUBLE_EQ(robot.config.config.firmware.kp, 0.1);
  EXPECT_DOUBLE_EQ(robot.config.config.firmware.ki, 0.05);
  EXPECT_EQ(robot.config.config.sim.seed, 7u);
}

TEST(ViewedRobotTest, ALockstepRobotOnTheBusIsSteppedByTheViewAndTakesItsPeriod) {
  auto bus = std::make_shared<lcm::LCM>("memq://");
  link::SimNode node(*bus, robot_with_gains(0.2, 0.6), node_options(true));
  ViewedRobot dut = lcm_robot(bus, "r", kTimeoutS, robot_with_gains(0.1, 0.3), "robots/paper.yaml");
  EXPECT_FALSE(dut.self_paced);  // the view paces its steps
  EXPECT_FALSE(dut.command_from_start);
  EXPECT_TRUE(dut.link->info().lockstep);
  EXPECT_EQ(dut.origin, "on the bus as 'r' (test, lockstep)");
  EXPECT_EQ(node.resets(), 0);  // a watcher sends no reset
  EXPECT_TRUE(dut.config.known);
  EXPECT_DOUBLE_EQ(dut.config.config.firmware.kp, 0.2);  // the robot's own gains, not the file's
  EXPECT_DOUBLE_EQ(dut.config.config.firmware.ki, 0.6);
  const std::int64_t before = node.ticks();
  link::TickSample t;
  ASSERT_EQ(dut.link->next(t), link::LinkStatus::kOk);
  EXPECT_EQ(node.ticks(), before + 1);
  EXPECT_TRUE(dut.controls.set_period(0.03));
  ASSERT_EQ(dut.link->next(t), link::LinkStatus::kOk);  // the update arrives before the step
  EXPECT_DOUBLE_EQ(node.period_s(), 0.03);
  EXPECT_EQ(dut.controls.resets_followed(), 0);
}

// A member of a team's world on the bus (omni-sim --world serving ball-push) brings the world's
// ball, as its world_t says after each step: where the scenario put it, with its radius. A robot
// alone brings none.
TEST(ViewedRobotTest, AMemberOfATeamsWorldOnTheBusBringsTheWorldsBall) {
  const rig::Loaded l = rig::load(std::string(OMNI_SOURCE_DIR) + "/scenarios/ball-push.yaml", "");
  const rig::TeamSetup t = rig::team_setup(l);
  ASSERT_TRUE(t.ball.has_value());
  auto bus = std::make_shared<lcm::LCM>("memq://");
  std::vector<link::WorldNode::Member> members;
  for (std::size_t i = 0; i < t.robots.size(); ++i) {
    members.push_back({l.scenario.team[i].name, t.robots[i]});
  }
  link::WorldNode::Options options;
  options.name = "field";
  options.lockstep = true;
  options.ball = link::WorldNode::Ball{t.ball->ball, t.ball->x_m, t.ball->y_m};
  link::WorldNode world(*bus, members, options);
  ViewedRobot dut = lcm_robot(bus, "field/" + l.scenario.team[0].name, kTimeoutS, plant::RobotConfig{}, "x");
  ASSERT_TRUE(dut.ball);
  EXPECT_EQ(dut.link->info().world, "field");
  EXPECT_FALSE(dut.ball().has_value());  // the world has not said yet
  omni::world_step_t step{};
  step.client = 9;
  step.sequence = 1;
  step.max_steps = 100;
  bus->publish("field/WORLD_STEP", &step);
  link::TickSample tick;
  ASSERT_EQ(dut.link->next(tick), link::LinkStatus::kOk);  // the watcher waits for the world's step
  (void)bus->handleTimeout(50);  // the world's answer, after the tick's telemetry
  const std::optional<BallSample> ball = dut.ball();
  ASSERT_TRUE(ball.has_value());
  EXPECT_NEAR(ball->x_m, t.ball->x_m, 1e-6);  // at rest where it was put, one period on
  EXPECT_NEAR(ball->y_m, t.ball->y_m, 1e-6);
  EXPECT_EQ(ball->radius_m, t.ball->ball.radius_m);

  link::SimNode alone(*bus, plant::RobotConfig{}, node_options(true));
  EXPECT_FALSE(lcm_robot(bus, "r", kTimeoutS, plant::RobotConfig{}, "x").ball);
}

TEST(ViewedRobotTest, ARealTimeRobotOnTheBusKeepsItsOwnTime) {
  auto bus = std::make_shared<lcm::LCM>("memq://");
  link::SimNode node(*bus, plant::RobotConfig{}, node_options(false));
  const ViewedRobot dut = lcm_robot(bus, "r", kTimeoutS, plant::RobotConfig{}, "robots/paper.yaml");
  EXPECT_TRUE(dut.self_paced);
  EXPECT_FALSE(dut.link->info().lockstep);
  EXPECT_EQ(dut.origin, "on the bus as 'r' (test, real time)");
}

TEST(ViewedRobotTest, NoRobotOnTheBusIsARuntimeErrorAfterTheTimeout) {
  auto bus = std::make_shared<lcm::LCM>("memq://");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW((void)lcm_robot(bus, "nobody", 0.1, plant::RobotConfig{}, "robots/paper.yaml"),
               std::runtime_error);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

using omni::testing::write;

// A recording of robot "r" whose status carries config_yaml: its first command and ticks 1..n.
std::string record(int ticks, const std::string& config_yaml) {
  const std::string path = ::testing::TempDir() + "omni_view_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".lcmlog";
  lcm::LogFile log(path, "w");
  omni::status_t status{};
  link::RobotInfo info;
  info.name = "r";
  info.simulated = true;
  info.config_yaml = config_yaml;
  link::encode_info(info, status);
  write(log, "r/STATUS", status, 1);
  write(log, "r/COMMAND",
        link::encode_command(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, 1), 2), 2);
  for (int s = 1; s <= ticks; ++s) {
    link::Telemetry t;
    t.sequence = static_cast<std::uint32_t>(s);
    t.command_sequence = 1;
    write(log, "r/TELEMETRY", link::encode_telemetry(t, s * 15000LL, 0), 3 + s);
  }
  return path;
}

TEST(ViewedRobotTest, ARecordingEndsWithItsLastTickAndKnowsTheRobotsConfiguration) {
  const std::string path = record(5, config::to_yaml(robot_with_gains(0.3, 0.9)));
  ViewedRobot dut = log_robot(path, "r", robot_with_gains(0.1, 0.3), "robots/paper.yaml");
  EXPECT_TRUE(dut.end_when_lost);
  EXPECT_FALSE(dut.controls.set_gains);  // a recording obeys no one
  EXPECT_TRUE(dut.config.known);
  EXPECT_DOUBLE_EQ(dut.config.config.firmware.kp, 0.3);
  link::TickSample t;
  int taken = 0;
  while (dut.link->next(t) == link::LinkStatus::kOk) {
    ++taken;
  }
  EXPECT_EQ(taken, 5);
}

}  // namespace
}  // namespace omni::view
