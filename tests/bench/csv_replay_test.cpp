// telemetry.csv read back: the metrics of a run again, exactly; a malformed file refused where it is.

#include "omni/bench/csv_replay.hpp"

#include <memory>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/refusal.hpp"

#include "omni/bench/experiment.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/link/sim_link.hpp"

namespace omni::bench {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

Scenario triangle() {
  Scenario s;
  s.name = "t";
  s.cycles = 2;
  s.metrics.cycle_error = true;
  Segment leg;
  leg.command = CommandKind::kWorldTwist;
  leg.values = {0.6, 0.3, 0.0};
  leg.until.kind = EndKind::kDistance;
  leg.until.value = 0.5;
  Segment back = leg;
  back.values = {-0.6, -0.3, 0.0};
  Segment pause;
  pause.until.value = 0.3;
  s.sequence = {leg, pause, back, pause};
  return s;
}

link::RobotInfo info_of(const plant::RobotConfig& c) { return link::robot_info(c); }

void expect_same_metrics(const Scenario& s, std::uint64_t seed) {
  const ScenarioResult live = run_scenario(
      s,
      [](const Case&, std::uint64_t k) {
        plant::RobotConfig c;
        c.sim.seed = k;
        return std::unique_ptr<link::RobotLink>(new link::SimLink(c));
      },
      seed);
  ASSERT_TRUE(live.complete());
  const std::string csv = telemetry_csv(live.cases.front().run);
  link::RobotInfo info = info_of(plant::RobotConfig{});
  const ScenarioResult again = run_scenario(
      s,
      [&csv, &info](const Case&, std::uint64_t) {
        return std::unique_ptr<link::RobotLink>(new CsvReplayLink(csv, "telemetry.csv", info));
      },
      seed);
  ASSERT_TRUE(again.complete());
  EXPECT_EQ(metrics_json(live), metrics_json(again));
}

TEST(CsvReplayTest, ATelemetryFileGivesItsRunsMetricsExactly) { expect_same_metrics(triangle(), 7); }

TEST(CsvReplayTest, GapsFromLostTelemetryReplayAsGaps) {
  Scenario s = triangle();
  s.faults.telemetry_loss_pct = 15;
  // The replay sees the gaps the live run saw (and nothing of the fault layer itself).
  const ScenarioResult live = run_scenario(
      s,
      [](const Case&, std::uint64_t k) {
        plant::RobotConfig c;
        c.sim.seed = k;
        return std::unique_ptr<link::RobotLink>(new link::SimLink(c));
      },
      3);
  const std::string csv = telemetry_csv(live.cases.front().run);
  Scenario plain = s;
  plain.faults = {};
  const ScenarioResult again = run_scenario(
      plain,
      [&csv](const Case&, std::uint64_t) {
        return std::unique_ptr<link::RobotLink>(
            new CsvReplayLink(csv, "t.csv", info_of(plant::RobotConfig{})));
      },
      3);
  EXPECT_GT(live.cases.front().metrics.get("link.telemetry_gaps"), 10.0);  // guard: observed 82
  EXPECT_EQ(live.cases.front().metrics.get("link.telemetry_gaps"),
            again.cases.front().metrics.get("link.telemetry_gaps"));
  EXPECT_EQ(live.cases.front().metrics.get("cycle_error.true.mean_cm"),
            again.cases.front().metrics.get("cycle_error.true.mean_cm"));
}

ScenarioResult live_run(const Scenario& s, std::uint64_t seed) {
  return run_scenario(
      s,
      [](const Case&, std::uint64_t k) {
        plant::RobotConfig c;
        c.sim.seed = k;
        return std::unique_ptr<link::RobotLink>(new link::SimLink(c));
      },
      seed);
}

ScenarioResult replayed_run(const Scenario& s, const std::string& csv, std::uint64_t seed) {
  return run_scenario(
      s,
      [&csv](const Case&, std::uint64_t) {
        return std::unique_ptr<link::RobotLink>(
            new CsvReplayLink(csv, "telemetry.csv", info_of(plant::RobotConfig{})));
      },
      seed);
}

// Wheel speeds beyond the firmware's 30 rad/s for 0.3 s, then a stop.
Scenario beyond_the_limit() {
  Scenario s;
  s.name = "fast";
  s.metrics.step_response = StepResponseSpec{2, 5.0};
  Segment fast;
  fast.name = "too fast, \"40\"";
  fast.command = CommandKind::kWheelSpeeds;
  fast.values = {0.0, 40.0, -40.0};
  fast.until.value = 0.3;
  Segment stop;
  stop.name = "stop";
  stop.until.value = 0.15;
  s.sequence = {fast, stop};
  return s;
}

TEST(CsvReplayTest, TheFirmwaresCountsOfClampedCommandsComeBackFromTheFile) {
  const Scenario s = beyond_the_limit();
  const ScenarioResult live = live_run(s, 2);
  // Each of the segment's 20 ticks (0.3 s / 15 ms) takes a fresh command beyond the limit.
  EXPECT_EQ(live.cases[0].metrics.get("firmware.commands_clamped"), 20.0);
  EXPECT_EQ(live.cases[0].metrics.get("firmware.commands_rejected"), 0.0);
  const ScenarioResult again = replayed_run(s, telemetry_csv(live.cases[0].run), 2);
  EXPECT_EQ(metrics_json(live), metrics_json(again));
}

// The file as written before the segment name, the firmware counts and the true slip, current and
// voltage were added: the first 30 columns of each line.
std::string old_format(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    std::size_t cut = 0;
    for (int k = 0; k < 30; ++k) {
      cut = line.find(',', cut) + 1;
    }
    out += line.substr(0, cut - 1) + "\n";
  }
  return out;
}

TEST(CsvReplayTest, AFileOfTheOldColumnsStillGivesItsRunsMetrics) {
  const Scenario s = triangle();
  const ScenarioResult live = live_run(s, 7);
  const std::string old = old_format(telemetry_csv(live.cases.front().run));
  ASSERT_EQ(old.find("segment_name"), std::string::npos);
  const ScenarioResult again = replayed_run(s, old, 7);
  ASSERT_TRUE(again.complete());
  const Metrics& a = live.cases.front().metrics;
  const Metrics& b = again.cases.front().metrics;
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    const auto& [name, value] = a.values[k];
    if (name.rfind("firmware.", 0) == 0) {
      EXPECT_EQ(b.values[k].second, 0.0) << name;  // the old file does not hold them
    } else {
      EXPECT_EQ(b.values[k].second, value) << name;
    }
  }
}

std::string refusal(const std::string& csv) {
  return omni::testing::refusal_of(
      [](const std::string& text) { (void)CsvReplayLink(text, "t.csv", info_of(plant::RobotConfig{})); }, csv);
}

TEST(CsvReplayTest, AMalformedFileIsRefusedAtItsLineAndColumn) {
  const std::string header =
      "time_s,cycle,segment,counts_1,counts_2,counts_3,measured_1_rad_s,measured_2_rad_s,"
      "measured_3_rad_s,setpoint_1_rad_s,setpoint_2_rad_s,setpoint_3_rad_s,pwm_1,pwm_2,pwm_3,"
      "battery_v,watchdog,odom_x_m,odom_y_m,odom_theta_rad\n";
  const std::string row = "0.000000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,12,0,0,0,0\n";
  EXPECT_NO_THROW(CsvReplayLink(header + row, "t.csv", info_of(plant::RobotConfig{})));
  EXPECT_THAT(refusal(""), StartsWith("t.csv:1: (header): empty file"));
  EXPECT_THAT(refusal("time,cycle\n"),
              HasSubstr("expected 31 columns, or 52 with ground truth (a file of before the motion "
                        "columns: 23 or 44; of before the segment name column: 20 or 30), found 2"));
  EXPECT_THAT(refusal(header), StartsWith("t.csv:2: (row): no ticks"));
  std::string renamed = header;
  renamed.replace(0, 6, "time_x");
  EXPECT_THAT(refusal(renamed + row), StartsWith("t.csv:1: column 1: 'time_x', expected 'time_s'"));
  EXPECT_THAT(refusal(header + row + "0.015,0,0,1,2\n"), StartsWith("t.csv:3: (row): expected 20 values, found 5"));
  EXPECT_THAT(refusal(header + "0.000000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,nan,0,0,0,0\n"),
              StartsWith("t.csv:2: battery_v: 'nan' is not a finite number"));
  EXPECT_THAT(refusal(header + "0.000000,0,0,0,0,0,0,0,0,0,0,0,0,0,99999,12,0,0,0,0\n"),
              StartsWith("t.csv:2: pwm_3: '99999' is not a whole number"));
  EXPECT_THAT(refusal(header + "0.000000,0,0,0.5,0,0,0,0,0,0,0,0,0,0,0,12,0,0,0,0\n"),
              StartsWith("t.csv:2: counts_1: '0.5' is not a whole number"));
  EXPECT_THAT(refusal(header + row + row), StartsWith("t.csv:3: time_s: '0.000000' does not come after"));
  // A record of a 10 ms robot read on the 15 ms one: 0.010 rounds to the tick 0.000 was (a user
  // read "does not come after" of rows that do).
  const std::string at_10 = "0.010000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,12,0,0,0,0\n";
  const std::string at_20 = "0.020000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,12,0,0,0,0\n";
  EXPECT_THAT(refusal(header + row + at_10 + at_20),
              StartsWith("t.csv:4: time_s: '0.020000' comes 0.01 s after the row before it, less than the robot's "
                         "firmware period of 0.015 s: the robot given (its robot.yaml, or --robot-config) is not "
                         "the one that ran this record"));
  EXPECT_THAT(refusal(header + "-1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,12,0,0,0,0\n"), HasSubstr("out of [0, 1e7] s"));
  // The present columns: the segment's name may be quoted; the counters are 16-bit.
  const std::string now = header.substr(0, header.size() - 1) +
                          ",segment_name,commands_clamped,commands_rejected\n";
  const std::string zeros = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,12,0,0,0,0";
  EXPECT_NO_THROW(CsvReplayLink(now + "0.000000," + zeros + ",\"a, \"\"b\"\"\n2\",3,4\n", "t.csv",
                                info_of(plant::RobotConfig{})));
  EXPECT_THAT(refusal(now + "0.000000," + zeros + ",\"a,3,4\n"),
              StartsWith("t.csv:2: (row): a quoted field is not closed"));
  EXPECT_THAT(refusal(now + "0.000000," + zeros + ",a,70000,0\n"),
              StartsWith("t.csv:2: commands_clamped: '70000' is not a whole number in [0, 65535]"));
  std::string misnamed = now;
  misnamed.replace(misnamed.find("segment_name"), 12, "segment_text");
  EXPECT_THAT(refusal(misnamed + "0.000000," + zeros + ",a,3,4\n"),
              StartsWith("t.csv:1: column 21: 'segment_text', expected 'segment_name'"));
}

}  // namespace
}  // namespace omni::bench
