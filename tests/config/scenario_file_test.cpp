#include "omni/config/scenario_file.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include "omni/core/checks.hpp"
#include <gtest/gtest.h>
#include <vector>

#include "value_lines.hpp"

namespace omni::config {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string refusal(const std::string& yaml) {
  try {
    (void)parse_scenario(yaml, "s.yaml");
  } catch (const FileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return {};
}

TEST(ScenarioFileTest, EveryShippedScenarioLoads) {
  const auto names = shipped_scenarios();
  EXPECT_EQ(names.size(), 6u);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const bench::Scenario s = load_scenario(resolve_scenario_path(name));
    EXPECT_EQ(s.name, name);
    EXPECT_NO_THROW((void)resolve_robot_path(s.robot, resolve_scenario_path(name)));
  }
}

TEST(ScenarioFileTest, ReadsSegmentsCasesAndMetrics) {
  const bench::Scenario s = parse_scenario(R"(
name: mine
cycles: 3
variation: {battery_sd_v: 0.1}
cases:
  - {name: a, kp: 0.2, lifted: true}
sequence:
  - {command: world_twist, speed_mps: 2, direction_deg: 90, until: {distance_m: 1.5, timeout_s: 9}}
  - {command: stop, until: {duration_s: 0.5}}
  - {command: wheel_speeds, values: [1, 2, 3], until: {settled: {settle_band_pct: 2, hold_s: 1}}}
metrics: {step_response: {wheel: 2}, cycle_error: true}
)",
                                            "mine.yaml");
  EXPECT_EQ(s.cycles, 3);
  ASSERT_EQ(s.sequence.size(), 3u);
  EXPECT_EQ(s.sequence[0].command, bench::CommandKind::kWorldTwist);
  EXPECT_NEAR(s.sequence[0].values[0], 0.0, 1e-12);
  EXPECT_NEAR(s.sequence[0].values[1], 2.0, 1e-12);
  EXPECT_EQ(s.sequence[0].until.kind, bench::EndKind::kDistance);
  EXPECT_EQ(s.sequence[0].until.timeout_s, 9.0);
  EXPECT_EQ(s.sequence[2].until.kind, bench::EndKind::kSettled);
  EXPECT_EQ(s.sequence[2].until.settle_band_pct, 2.0);
  ASSERT_EQ(s.cases.size(), 1u);
  EXPECT_EQ(*s.cases[0].overrides.kp, 0.2);
  EXPECT_TRUE(*s.cases[0].overrides.lifted);
  EXPECT_FALSE(s.cases[0].overrides.ki.has_value());
  EXPECT_EQ(s.metrics.step_response->wheel, 2);
  EXPECT_TRUE(s.metrics.cycle_error);
}

TEST(ScenarioFileTest, RefusesBadFilesWithLineAndKey) {
  EXPECT_THAT(refusal("name: x\nsequence:\n  - {command: fly, until: {duration_s: 1}}\n"),
              AllOf(StartsWith("s.yaml:3:15: sequence[0].command"), HasSubstr("'fly' is not a command")));
  EXPECT_THAT(refusal("name: x\nsequence:\n  - {command: stop, until: {duration_s: 1, x_m: 2}}\n"),
              HasSubstr("give exactly one of duration_s, distance_m, x_m, y_m, settled"));
  EXPECT_THAT(refusal("name: x\nsequence:\n  - {command: stop, until: {duration_s: -1}}\n"),
              AllOf(StartsWith("s.yaml:3:41: sequence[0].until.duration_s"), HasSubstr("[0, 86400] s")));
  EXPECT_THAT(refusal("name: x\nsequence:\n  - {command: raw_pwm, until: {duration_s: 1}}\n"),
              HasSubstr("sequence[0].values: missing"));
  EXPECT_THAT(refusal("name: x\ncycles: 0\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              AllOf(StartsWith("s.yaml:2:9: cycles"), HasSubstr("[1, 10000]")));
  EXPECT_THAT(refusal("name: x\nsequence: []\n"), HasSubstr("sequence: must hold at least one segment"));
  EXPECT_THAT(refusal("name: x\nsequense: []\n"), HasSubstr("sequense: unknown key"));
  EXPECT_THAT(refusal("sequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("name: must not be empty"));
  EXPECT_THAT(refusal("name: x\nvariation: {battery_sd_v: .nan}\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("variation.battery_sd_v = nan"));
  EXPECT_THAT(refusal("name: x\ncases: [{name: a}, {name: a}]\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("'a' names two cases"));
  EXPECT_THAT(refusal("name: x\nmetrics: {step_response: {wheel: 4}}\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("metrics.step_response.wheel = 4: must be in [1, 3]"));
}

TEST(ScenarioFileTest, RefusesADuplicateKeyAtAnyDepth) {
  EXPECT_THAT(refusal("name: x\nsequence:\n  - {command: stop, until: {duration_s: 1, duration_s: 5}}\n"),
              StartsWith("s.yaml:3:44: sequence[0].until.duration_s: duplicate key (first at line 3, "
                         "column 29)"));
  EXPECT_THAT(refusal("name: x\nseed: 1\nseed: 2\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              StartsWith("s.yaml:3:1: seed: duplicate key (first at line 2)"));
}

TEST(ScenarioFileTest, ReadsAndChecksFaults) {
  const bench::Scenario s = parse_scenario(
      "name: x\n"
      "faults:\n"
      "  command_loss_pct: 10\n"
      "  telemetry_loss_pct: 5\n"
      "  duplicate_pct: 1\n"
      "  reorder_pct: 2\n"
      "  delay_s: 0.03\n"
      "  jitter_s: 0.01\n"
      "  cut: {at_s: 3, duration_s: 1}\n"
      "  motor_open: {wheel: 2, at_s: 1}\n"
      "  encoder_stuck: {wheel: 3, at_s: 2}\n"
      "  battery_sag: {at_s: 1, volts_per_s: 0.5, min_v: 10}\n"
      "sequence: [{command: stop, until: {duration_s: 1}}]\n",
      "s.yaml");
  EXPECT_EQ(s.faults.command_loss_pct, 10.0);
  EXPECT_EQ(s.faults.cut_s, 1.0);
  EXPECT_EQ(s.faults.motor_open.wheel, 2);
  EXPECT_EQ(s.faults.encoder_stuck.at_s, 2.0);
  EXPECT_EQ(s.faults.battery_min_v, 10.0);
  EXPECT_TRUE(s.faults.any());
  const std::string tail = "sequence: [{command: stop, until: {duration_s: 1}}]\n";
  EXPECT_THAT(refusal("name: x\nfaults: {command_loss_pct: 120}\n" + tail),
              AllOf(StartsWith("s.yaml:2:28: faults.command_loss_pct"), HasSubstr("[0, 100] %")));
  EXPECT_THAT(refusal("name: x\nfaults: {motor_open: {wheel: 4}}\n" + tail),
              AllOf(HasSubstr("faults.motor_open.wheel = 4"), HasSubstr("1, 2 or 3")));
  EXPECT_THAT(refusal("name: x\nfaults: {motor_open: {at_s: 1}}\n" + tail),
              HasSubstr("faults.motor_open.wheel: missing"));
  EXPECT_THAT(refusal("name: x\nfaults: {cut: {at_s: 1, duration_s: -2}}\n" + tail),
              HasSubstr("faults.cut.duration_s = -2"));
  EXPECT_THAT(refusal("name: x\nfaults: {loss_pct: 1}\n" + tail),
              AllOf(HasSubstr("faults.loss_pct: unknown key"), HasSubstr("command_loss_pct")));
  EXPECT_THAT(refusal("name: x\nfaults: {delay_s: .nan}\n" + tail), HasSubstr("faults.delay_s = nan"));
}

TEST(ScenarioFileTest, UnknownScenarioNameListsTheShippedOnes) {
  try {
    (void)resolve_scenario_path("table9");
    ADD_FAILURE();
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("no such scenario"), HasSubstr("table1-pi-tuning")));
  }
}

TEST(ScenarioFileTest, CaseOverridesAreAppliedAndChecked) {
  bench::Case c;
  c.overrides.ki = 0.5;
  c.overrides.lifted = true;
  const plant::RobotConfig r = robot_for_case(plant::RobotConfig{}, c, 42);
  EXPECT_EQ(r.firmware.ki, 0.5);
  EXPECT_TRUE(r.sim.lifted);
  EXPECT_EQ(r.sim.seed, 42u);
  c.overrides.period_s = 0.0155;  // not a whole number of 1 ms steps
  EXPECT_THROW((void)robot_for_case(plant::RobotConfig{}, c, 42), omni::ConfigError);
}

// A scenario with every field there is, each number in turn made nan, -1e9 and 1e9: every one is
// refused at its line, naming the key as the file spells it, on one line.
constexpr const char* kEveryField = R"(name: every-field
cycles: 2
variation:
  battery_sd_v: 0.1
  rolling_resistance_sd: 0.04
faults:
  command_loss_pct: 1
  telemetry_loss_pct: 1
  duplicate_pct: 1
  reorder_pct: 1
  delay_s: 0.01
  jitter_s: 0.01
  cut:
    at_s: 3
    duration_s: 0.1
  motor_open:
    wheel: 2
    at_s: 1
  encoder_stuck:
    wheel: 3
    at_s: 1
  battery_sag:
    at_s: 1
    volts_per_s: 0.1
    min_v: 10
cases:
  - name: a
    kp: 0.1
    ki: 0.3
    period_s: 0.015
sequence:
  - command: world_twist
    speed_mps: 0.5
    direction_deg: 30
    omega_rad_s: 0.1
    until:
      distance_m: 0.5
      timeout_s: 10
  - command: wheel_speeds
    values: [1, 2, 3]
    until:
      settled:
        settle_band_pct: 5
        hold_s: 0.5
  - command: body_twist
    values: [0.1, 0.2, 0.3]
    until:
      x_m: 0.5
  - command: stop
    until:
      y_m: 0.5
  - command: raw_pwm
    values: [10, 20, 30]
    until:
      duration_s: 1
metrics:
  step_response:
    wheel: 1
    settle_band_pct: 5
  drift:
    at_distance_m: 2.5
  direction:
    at_x_m: 4.0)";

TEST(ScenarioFileTest, EveryNumberOfEveryFieldIsCheckedWhereItStands) {
  std::vector<std::string> lines;
  std::string text = kEveryField;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = text.find('\n', at);
    lines.push_back(text.substr(at, end == std::string::npos ? std::string::npos : end - at));
    at = end == std::string::npos ? text.size() + 1 : end + 1;
  }
  EXPECT_NO_THROW((void)parse_scenario(testing::joined(lines), "s.yaml"));
  const int fields = testing::expect_every_value_refused(
      lines, "s.yaml", [](const std::string& t) { return refusal(t); },
      [](const std::string&) { return false; });
  EXPECT_GE(fields, 38);
}

}  // namespace
}  // namespace omni::config
