#include "omni/config/scenario_warnings.hpp"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/plant/robot_warnings.hpp"

namespace omni::config {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::vector<std::string> fields_of(const std::vector<plant::ConfigWarning>& warnings) {
  std::vector<std::string> out;
  for (const plant::ConfigWarning& w : warnings) {
    out.push_back(w.field);
  }
  return out;
}

TEST(ScenarioWarningsTest, TheShippedScenariosAskNothingTheirRobotsCannotDo) {
  for (const std::string& name : shipped_scenarios()) {
    SCOPED_TRACE(name);
    const std::string path = resolve_scenario_path(name);
    const bench::Scenario s = load_scenario(path);
    const plant::RobotConfig robot = load_robot_config(resolve_robot_path(s.robot, path));
    EXPECT_THAT(fields_of(scenario_warnings(s, robot)), IsEmpty());
    EXPECT_THAT(fields_of(plant::plausibility_warnings(robot)), IsEmpty());
  }
}

// The paper's robot on a 24 V battery: its motor turns beyond the firmware's 30 rad/s, so that only
// the firmware's limit is judged.
plant::RobotConfig strong_motor() {
  plant::RobotConfig robot;
  robot.sim.battery_v = 24.0;
  return robot;
}

TEST(ScenarioWarningsTest, SegmentsBeyondTheFirmwaresWheelSpeedLimit) {
  const bench::Scenario s = parse_scenario(R"(
name: fast
sequence:
  - {command: body_twist, values: [1, 0, 0], until: {duration_s: 1}}
  - {command: body_twist, values: [2, 0, 0], until: {duration_s: 1}}
  - {command: wheel_speeds, values: [0, -31, 5], until: {duration_s: 1}}
  - {command: world_twist, values: [1.5, 0, 0], until: {duration_s: 1}}
  - {command: raw_pwm, values: [255, 255, 255], until: {duration_s: 1}}
cases:
  - name: own
    sequence: [{command: body_twist, values: [0, 0, 12], until: {duration_s: 1}}]
)",
                                           "fast.yaml");
  const auto dut = scenario_warnings(s, strong_motor());  // r 0.051 m, R 0.13 m, 30 rad/s
  // [0]: wheel 2 at 1 m/s: sin(120 deg) / 0.051 = 16.98 rad/s, within 30.
  // [1]: 33.96 rad/s. [2]: 31 rad/s. [3]: at the worst heading 1.5 / 0.051 = 29.41, within.
  // The case's spin: R omega / r = 0.13 x 12 / 0.051 = 30.59 rad/s on every wheel.
  EXPECT_THAT(fields_of(dut), ElementsAre("sequence[1].values", "sequence[2].values",
                                          "cases[0].sequence[0].values"));
  EXPECT_THAT(dut[0].text, HasSubstr("body_twist (2, 0, 0) asks wheel 2 for 33.96 rad/s"));
  EXPECT_THAT(dut[0].text, HasSubstr("scales all three back by 0.8833"));
}

TEST(ScenarioWarningsTest, MotionSpeedsBeyondThePlansLimits) {
  const bench::Scenario s = parse_scenario(R"(
name: fast
sequence:
  - {path: {waypoints: [[1, 0], [1, 1]], speed_mps: 1.5, corner_speed_mps: 1.0}}
  - {circle: {radius_m: 0.5, speed_mps: 0.7}}
  - {figure8: {size_m: 1, speed_mps: 0.8}}
)",
                                           "fast.yaml");
  // The plans keep to (1 - 0.3) x 1.13 = 0.791 m/s: the path's speed and corner speed and the
  // figure-eight's 0.8 are beyond it, the circle's 0.7 within.
  const auto dut = scenario_warnings(s, plant::RobotConfig{});
  EXPECT_THAT(fields_of(dut), ElementsAre("sequence[0].path.speed_mps", "sequence[0].path.corner_speed_mps",
                                          "sequence[2].figure8.speed_mps"));
  EXPECT_THAT(dut[0].text, HasSubstr("1.5 m/s is above what the robot's plans keep to"));
  EXPECT_THAT(dut[0].text, HasSubstr("the reference runs at 0.791 m/s"));
}

TEST(ScenarioWarningsTest, ABodyControllerOfOnesOwnIsNamedWhereTheBenchTracks) {
  const bench::Scenario s = parse_scenario(R"(
name: goals
sequence:
  - {goto: {x_m: 1, y_m: 0, theta_deg: 0}}
)",
                                           "goals.yaml");
  plant::RobotConfig robot;
  EXPECT_THAT(fields_of(scenario_warnings(s, robot)), IsEmpty());  // the built-in tracker
  robot.firmware.body_controller = "mine";
  const auto dut = scenario_warnings(s, robot);
  EXPECT_THAT(fields_of(dut), ElementsAre("tracker"));
  EXPECT_THAT(dut[0].text, HasSubstr("firmware.body_controller 'mine'"));
  EXPECT_THAT(dut[0].text, HasSubstr("give tracker: robot"));
  const bench::Scenario onboard = parse_scenario(R"(
name: goals
tracker: robot
sequence:
  - {goto: {x_m: 1, y_m: 0, theta_deg: 0}}
)",
                                                 "onboard.yaml");
  EXPECT_THAT(fields_of(scenario_warnings(onboard, robot)), IsEmpty());
  const bench::Scenario twists = parse_scenario(R"(
name: twists
sequence:
  - {command: body_twist, values: [0.2, 0, 0], until: {duration_s: 1}}
)",
                                                "twists.yaml");
  EXPECT_THAT(fields_of(scenario_warnings(twists, robot)), IsEmpty());  // nothing to track
}

TEST(ScenarioWarningsTest, AGoalHeadingWrittenInRadiansIsNamed) {
  // Found by the new-user trial: theta_deg: 1.5708 turned the robot 1.6 deg without a word.
  const bench::Scenario s = parse_scenario(R"(
name: rad
sequence:
  - {goto: {x_m: 1, theta_deg: 1.5708}}
  - {goto: {x_m: 0, theta_deg: 90}}
  - {goto: {x_m: 1, theta_deg: 1.2}}
  - {goto: {x_m: 0, theta_deg: -3.1416}}
)",
                                           "rad.yaml");
  const auto dut = scenario_warnings(s, plant::RobotConfig{});
  EXPECT_THAT(fields_of(dut), ElementsAre("sequence[0].goto.theta_deg", "sequence[3].goto.theta_deg"));
  EXPECT_THAT(dut[0].text, HasSubstr("1.5708 deg is 90 deg written in radians?"));
  EXPECT_THAT(dut[1].text, HasSubstr("is -180 deg written in radians?"));
}

TEST(ScenarioWarningsTest, ATurnInRadiansAndATimeoutBeforeItsDurationAreNamed) {
  // Found by a new-user trial: until: {theta_deg: 6.2832} turned 6 deg; a duration_s of 120 s
  // with a timeout_s of 60 s ended every run at 60 s, timed out.
  const bench::Scenario s = parse_scenario(R"(
name: until
sequence:
  - {command: body_twist, values: [0, 0, 1], until: {theta_deg: 6.2832}}
  - {command: body_twist, values: [0, 0, 1], until: {theta_deg: 360}}
  - {command: stop, until: {duration_s: 120, timeout_s: 60}}
  - {command: stop, until: {duration_s: 120}}
  - {command: stop, until: {duration_s: 10, timeout_s: 10}}
)",
                                           "until.yaml");
  const auto dut = scenario_warnings(s, plant::RobotConfig{});
  EXPECT_THAT(fields_of(dut), ElementsAre("sequence[0].until.theta_deg", "sequence[2].until.timeout_s"));
  EXPECT_THAT(dut[0].text, HasSubstr("6.2832 deg is 360 deg written in radians?"));
  EXPECT_THAT(dut[1].text, HasSubstr("60 s is shorter than its duration_s 120 s"));
}

TEST(ScenarioWarningsTest, ATeamMembersStartHeadingInRadiansAndItsSequenceAreJudged) {
  // Found by the new-user trial: start_pose.theta_deg: 1.5708 started the robot at 1.6 deg unsaid.
  const bench::Scenario s = parse_scenario(R"(
name: rad
team:
  - {name: a, start_pose: {theta_deg: 1.5708}}
  - {name: b, start_pose: {x_m: 1, theta_deg: 90}, sequence: [{goto: {x_m: 2, theta_deg: 3.1416}}]}
sequence: [{command: stop, until: {duration_s: 1}}]
)",
                                           "rad.yaml");
  const auto dut = scenario_warnings(s, plant::RobotConfig{});
  EXPECT_THAT(fields_of(dut), ElementsAre("team[0].start_pose.theta_deg", "team[1].sequence[0].goto.theta_deg"));
  EXPECT_THAT(dut[0].text, HasSubstr("1.5708 deg is 90 deg written in radians? The key is in degrees: as written "
                                     "the start heading is 1.5708 deg"));
}

TEST(ScenarioWarningsTest, AWorldTwistIsJudgedAtItsWorstHeading) {
  bench::Scenario s;
  s.name = "w";
  bench::Segment seg;
  seg.command = bench::CommandKind::kWorldTwist;
  seg.values = {1.6, 0.0, 0.0};  // 1.6 / 0.051 = 31.37 rad/s for the wheel driving along x
  s.sequence = {seg};
  EXPECT_THAT(fields_of(scenario_warnings(s, strong_motor())), ElementsAre("sequence[0].values"));
  seg.command = bench::CommandKind::kBodyTwist;  // at heading 0 the largest is sin 120 deg of that
  s.sequence = {seg};
  EXPECT_THAT(fields_of(scenario_warnings(s, strong_motor())), IsEmpty());
}

TEST(ScenarioWarningsTest, AWheelSpeedBeyondWhatTheMotorTurnsIsNamed) {
  // Found by a new-user trial: Fig. 10's 1 m/s on a 6 V robot whose wheels top out at 13.5 rad/s,
  // under the firmware's 30 rad/s, ran in a circle without a word.
  const plant::RobotConfig robot;
  const double top = plant::top_wheel_speed(robot);  // the paper robot's motor at 12 V: about 20 rad/s
  ASSERT_GT(top, 19.0);
  ASSERT_LT(top, 21.0);
  bench::Scenario s;
  s.name = "m";
  bench::Segment seg;
  seg.command = bench::CommandKind::kWheelSpeeds;
  seg.values = {1.05 * top, 0.0, 0.0};  // within 10 %: the paper's Table 3 asks the no-load speed
  s.sequence = {seg};
  EXPECT_THAT(fields_of(scenario_warnings(s, robot)), IsEmpty());
  s.sequence[0].values = {0.0, 1.2 * top, 0.0};
  const auto dut = scenario_warnings(s, robot);
  ASSERT_THAT(fields_of(dut), ElementsAre("sequence[0].values"));
  EXPECT_THAT(dut[0].text, HasSubstr("asks wheel 2 for"));
  EXPECT_THAT(dut[0].text, HasSubstr("beyond what its motor turns at full PWM"));
  plant::RobotConfig six_volts = robot;
  six_volts.sim.battery_v = 6.0;
  s.sequence[0].values = {0.0, 0.0, 0.8 * top};  // within 12 V's top, beyond 6 V's
  EXPECT_THAT(fields_of(scenario_warnings(s, robot)), IsEmpty());
  EXPECT_THAT(fields_of(scenario_warnings(s, six_volts)), ElementsAre("sequence[0].values"));
}

}  // namespace
}  // namespace omni::config
