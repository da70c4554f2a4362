#include "omni/config/scenario_file.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/refusal.hpp"

#include "omni/core/checks.hpp"

#include "value_lines.hpp"

namespace omni::config {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string scenario_refusal(const std::string& yaml) {
  return omni::testing::refusal_of(
      [](const std::string& text) { (void)parse_scenario(text, "s.yaml"); }, yaml);
}

TEST(ScenarioFileTest, EveryShippedScenarioLoads) {
  const auto names = shipped_scenarios();
  EXPECT_EQ(names.size(), 13u);  // the paper's six experiments, four motion ones, umbmark-omni,
                                 // team-cross, ball-push
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const bench::Scenario s = load_scenario(resolve_scenario_path(name));
    EXPECT_EQ(s.name, name);
    EXPECT_NO_THROW((void)resolve_robot_path(s.robot, resolve_scenario_path(name)));
  }
}

// A robot reference ending in .yml is a path beside the scenario, as one in .yaml is (it was
// taken for a shipped robot's name); a robot asked for without a scenario is named by itself.
TEST(ScenarioFileTest, ARobotPathInYmlIsAPathAndAMissingRobotIsNamed) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "yml_robot";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "mine.yml") << "name: mine\n";
  const std::string scenario = (dir / "s.yaml").string();
  EXPECT_EQ(resolve_robot_path("mine.yml", scenario), (dir / "mine.yml").string());
  EXPECT_THAT([&] { (void)resolve_robot_path("other.yml", scenario); },
              ::testing::ThrowsMessage<FileError>(::testing::StartsWith(scenario + ": robot: 'other.yml'")));
  EXPECT_THAT([] { (void)resolve_robot_path("nosuch", ""); },
              ::testing::ThrowsMessage<FileError>(
                  ::testing::StartsWith("'nosuch': no such robot file, nor a shipped robot of that name")));
}

TEST(ScenarioFileTest, ACaseMayRunItsOwnCyclesAndReturnErrorsAreAMetric) {
  const bench::Scenario s = parse_scenario(R"(
name: mine
cycles: 5
cases:
  - {name: many}
  - {name: once, cycles: 1}
sequence:
  - {goto: {x_m: 1, y_m: 0, theta_deg: 0}, until: {timeout_s: 10}}
metrics: {return_error: true}
)",
                                           "s.yaml");
  EXPECT_EQ(bench::cycles_of(s, s.cases[0]), 5);
  EXPECT_EQ(bench::cycles_of(s, s.cases[1]), 1);
  EXPECT_TRUE(s.metrics.return_error);
  EXPECT_FALSE(s.metrics.cycle_error);
  EXPECT_EQ(parse_scenario(to_yaml(s), "again.yaml"), s);  // written back as read
  EXPECT_THAT(scenario_refusal("name: x\nsequence: [{command: stop, until: {duration_s: 1}}]\ncases: [{name: a, cycles: 0}]\n"),
              HasSubstr("cases[0].cycles = 0: must be in [1, 10000]"));
  EXPECT_THAT(scenario_refusal("name: x\nsequence: [{command: stop, until: {duration_s: 1}}]\ncases: [{name: a, cycles: 1.5}]\n"),
              HasSubstr("cases[0].cycles"));
  EXPECT_THAT(scenario_refusal("name: x\nsequence: [{command: stop, until: {duration_s: 1}}]\nmetrics: {return_error: maybe}\n"),
              HasSubstr("metrics.return_error"));
}

TEST(ScenarioFileTest, ExpectationsAreReadWrittenBackAndRefusedForAMetricTheScenarioDoesNotGive) {
  const bench::Scenario s = parse_scenario(R"(
name: mine
cases:
  - {name: a, expect: {duration_s: [0, 10]}}
  - {name: b}
sequence:
  - {command: body_twist, values: [0.5, 0, 0], until: {duration_s: 2}}
  - {command: stop, until: {duration_s: 1}}
metrics: {drift: {at_distance_m: 0.5}}
expect:
  p95: {drift.true.lateral_m: [-0.05, 0.05]}
  drift.true.lateral_m: [-0.02, 0.02]
)",
                                           "s.yaml");
  ASSERT_EQ(s.expect.size(), 2u);
  EXPECT_EQ(s.expect[0], (bench::Expectation{"drift.true.lateral_m", -0.02, 0.02, ""}));  // a run's first
  EXPECT_EQ(s.expect[1], (bench::Expectation{"drift.true.lateral_m", -0.05, 0.05, "p95"}));
  EXPECT_EQ(s.cases[0].expect, (std::vector<bench::Expectation>{{"duration_s", 0.0, 10.0, ""}}));
  EXPECT_EQ(parse_scenario(to_yaml(s), "again.yaml"), s);

  const std::string base = "name: x\nsequence: [{command: stop, until: {duration_s: 1}}]\n";
  EXPECT_THAT(scenario_refusal(base + "expect: {cycle_error.true.mean_cm: [0, 4.5]}\n"),
              HasSubstr("s.yaml:3:36: expect.cycle_error.true.mean_cm: not a metric of case default"));
  EXPECT_THAT(scenario_refusal(base + "expect: {duration_s: [5, 1]}\n"), HasSubstr("lo <= hi"));
  EXPECT_THAT(scenario_refusal(base + "expect: {duration_s: 3}\n"), HasSubstr("expect.duration_s: expected [lo, hi]"));
  EXPECT_THAT(scenario_refusal(base + "expect: {duration_s: [0, .nan]}\n"), HasSubstr("two finite numbers"));
  EXPECT_THAT(scenario_refusal(base + "expect: {p95: [0, 1]}\n"), HasSubstr("expect.p95: expected a map"));
  EXPECT_THAT(scenario_refusal(base + "expect: {p95: {nope: [0, 1]}}\n"), HasSubstr("expect.p95.nope: not a metric"));
  EXPECT_THAT(scenario_refusal(base + "cases: [{name: a, expect: {nope: [0, 1]}}]\n"),
              HasSubstr("cases[0].expect.nope: not a metric of case a"));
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

// A team: its robots (each a case of its name), their own poses, seeds and sequences, a ball, and
// bands for the team's own metrics; written back as read.
TEST(ScenarioFileTest, ATeamsRobotsBallAndBandsReadAndWriteBack) {
  const bench::Scenario s = parse_scenario(R"(name: two
robot: paper
team:
  - name: a
    seed: 11
    start_pose: {x_m: -1, y_m: 0.5, theta_deg: 90}
    sequence: [{command: stop, until: {duration_s: 1}}]
    expect: {duration_s: [0.9, 1.1]}
  - name: b
    robot: my-robot
ball: {x_m: 0.3, mass_kg: 0.05}
team_expect:
  least_separation_m: [0.1, 10]
  ball.touches.b: [0, 0]
sequence: [{command: stop, until: {duration_s: 2}}]
)",
                                           "s.yaml");
  ASSERT_EQ(s.team.size(), 2u);
  EXPECT_EQ(*s.team[0].seed, 11u);
  EXPECT_EQ(s.team[0].start_pose->theta_deg, 90.0);
  EXPECT_EQ(s.team[0].sequence.size(), 1u);
  EXPECT_EQ(s.team[1].robot, "my-robot");
  EXPECT_FALSE(s.team[1].start_pose.has_value());
  EXPECT_EQ(s.ball->x_m, 0.3);
  EXPECT_EQ(s.ball->radius_m, 0.0215);  // the SSL ball's, where the file is silent
  ASSERT_EQ(s.team_expect.size(), 2u);
  const std::vector<bench::Case> cases = bench::cases_of(s);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].name, "a");
  EXPECT_EQ(cases[0].expect.size(), 1u);
  EXPECT_TRUE(cases[1].sequence.empty());  // b runs the scenario's
  EXPECT_EQ(parse_scenario(to_yaml(s), "again.yaml"), s) << to_yaml(s);
}

// `kick: true` on a segment asks for a kick with each of its commands; it is written back only
// where given, so a scenario without kicks writes as before; it lists a `kicks` metric, and a
// team with a ball the ball's kicks and where it ends.
TEST(ScenarioFileTest, AKickOnASegmentReadsWritesBackAndGivesTheKicksMetric) {
  const std::string file = R"(name: k
team:
  - name: a
    sequence:
      - {command: body_twist, values: [-0.5, 0, 0], until: {duration_s: 1}}
      - {command: stop, kick: true, until: {duration_s: 0.1}}
ball: {x_m: -0.2}
)";
  const bench::Scenario s = parse_scenario(file, "s.yaml");
  const std::vector<bench::Segment>& seq = s.team[0].sequence;
  ASSERT_EQ(seq.size(), 2u);
  EXPECT_FALSE(seq[0].kick);
  EXPECT_TRUE(seq[1].kick);
  const std::string text = to_yaml(s);
  EXPECT_EQ(text.find("kick: true"), text.rfind("kick: true"));  // once: the second segment's
  EXPECT_NE(text.find("kick: true"), std::string::npos);
  EXPECT_EQ(parse_scenario(text, "again.yaml"), s) << text;
  // Its bands are on metrics it gives: the member's kicks, the ball's kicks and where it ends.
  EXPECT_NO_THROW((void)parse_scenario(
      file + "expect: {kicks: [1, 1]}\nteam_expect: {ball.kicks: [1, 1], ball.end.x_m: [-9, -1], "
             "ball.end.y_m: [-1, 1]}\n",
      "bands.yaml"));
  const bench::Scenario fig9 = load_scenario(resolve_scenario_path("fig9-forward"));
  EXPECT_EQ(to_yaml(fig9).find("kick"), std::string::npos);
  const std::string base = "name: x\nsequence: [{command: stop, until: {duration_s: 1}}]\n";
  EXPECT_THAT(scenario_refusal(base + "expect: {kicks: [0, 0]}\n"),
              HasSubstr("expect.kicks: not a metric of case default"));
  EXPECT_THAT(scenario_refusal("name: x\nsequence: [{command: stop, kick: 3, until: {duration_s: 1}}]\n"),
              HasSubstr("sequence[0].kick"));
}

TEST(ScenarioFileTest, RefusesABadTeamWithLineAndKey) {
  const std::string stop = "sequence: [{command: stop, until: {duration_s: 1}}]\n";
  EXPECT_THAT(scenario_refusal("name: x\nteam:\n  - {name: a, start_pose: {theta_deg: 400}}\n" + stop),
              AllOf(StartsWith("s.yaml:3:"), HasSubstr("team[0].start_pose.theta_deg = 400: must be in [-360, 360] deg")));
  EXPECT_THAT(scenario_refusal("name: x\nteam:\n  - {name: a, pose: {x_m: 1}}\n" + stop),
              AllOf(StartsWith("s.yaml:3:"), HasSubstr("team[0].pose: unknown key")));
  EXPECT_THAT(scenario_refusal("name: x\nteam:\n  - {name: a}\n  - {name: a}\n" + stop),
              AllOf(StartsWith("s.yaml:4:"), HasSubstr("team[1].name: 'a' names two robots of the team")));
  EXPECT_THAT(scenario_refusal("name: x\nteam:\n  - {name: team}\n" + stop), HasSubstr("'team' names the team's own metrics"));
  EXPECT_THAT(scenario_refusal("name: x\nteam: []\n" + stop),
              AllOf(StartsWith("s.yaml:2:"), HasSubstr("team: an empty list: a team has at least one robot")));
  EXPECT_THAT(scenario_refusal("name: x\nteam: {name: a}\n" + stop), AllOf(StartsWith("s.yaml:2:"), HasSubstr("team: expected a list")));
  EXPECT_THAT(scenario_refusal("name: x\nteam: [{name: a}]\ncases: [{name: c}]\n" + stop),
              AllOf(StartsWith("s.yaml:2:"), HasSubstr("give team: or cases:, not both")));
  EXPECT_THAT(scenario_refusal("name: x\nball: {x_m: 1}\n" + stop), HasSubstr("ball: only with team:"));
  EXPECT_THAT(scenario_refusal("name: x\nteam: [{name: a}]\nball: {mass_kg: 0}\n" + stop),
              AllOf(StartsWith("s.yaml:3:"), HasSubstr("ball.mass_kg = 0: must be in (0, 10] kg")));
  EXPECT_THAT(scenario_refusal("name: x\nteam: [{name: a}]\nteam_expect: {ball.touches: [0, 1]}\n" + stop),
              AllOf(StartsWith("s.yaml:3:"), HasSubstr("team_expect.ball.touches: not a metric of the team (no ball")));
  EXPECT_THAT(scenario_refusal("name: x\nteam_expect: {least_separation_m: [0, 1]}\n" + stop), HasSubstr("team_expect: bands for a team's own metrics: only with team:"));
  EXPECT_THAT(scenario_refusal("name: x\nteam: [{name: a, expect: {nope: [0, 1]}}]\n" + stop),
              AllOf(StartsWith("s.yaml:2:"), HasSubstr("team[0].expect.nope: not a metric of case a")));
}

TEST(ScenarioFileTest, RefusesBadFilesWithLineAndKey) {
  EXPECT_THAT(scenario_refusal("name: x\nsequence:\n  - {command: fly, until: {duration_s: 1}}\n"),
              AllOf(StartsWith("s.yaml:3:15: sequence[0].command"), HasSubstr("'fly' is not a command")));
  EXPECT_THAT(scenario_refusal("name: x\nsequence:\n  - {command: stop, until: {duration_s: 1, x_m: 2}}\n"),
              HasSubstr("give exactly one of duration_s, distance_m, x_m, y_m, settled"));
  EXPECT_THAT(scenario_refusal("name: x\nsequence:\n  - {command: stop, until: {duration_s: -1}}\n"),
              AllOf(StartsWith("s.yaml:3:41: sequence[0].until.duration_s"), HasSubstr("[0, 86400] s")));
  EXPECT_THAT(scenario_refusal("name: x\nsequence:\n  - {command: raw_pwm, until: {duration_s: 1}}\n"),
              HasSubstr("sequence[0].values: missing"));
  EXPECT_THAT(scenario_refusal("name: x\ncycles: 0\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              AllOf(StartsWith("s.yaml:2:9: cycles"), HasSubstr("[1, 10000]")));
  EXPECT_THAT(scenario_refusal("name: x\nsequence: []\n"), HasSubstr("sequence: must hold at least one segment"));
  EXPECT_THAT(scenario_refusal("name: x\nsequense: []\n"), HasSubstr("sequense: unknown key"));
  // A missing name is said to be missing, as every other missing key is (a new-user trial read
  // "must not be empty" of a key it had not written); one given empty is refused as such.
  EXPECT_THAT(scenario_refusal("sequence: [{command: stop, until: {duration_s: 1}}]\n"),
              AllOf(StartsWith("s.yaml:1:1: name: missing"), HasSubstr("the scenario's name")));
  EXPECT_THAT(scenario_refusal("name: ''\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("name: must not be empty"));
  EXPECT_THAT(scenario_refusal("name: x\nvariation: {battery_sd_v: .nan}\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("variation.battery_sd_v = nan"));
  EXPECT_THAT(scenario_refusal("name: x\ncases: [{name: a}, {name: a}]\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("'a' names two cases"));
  EXPECT_THAT(scenario_refusal("name: x\ncases: [{name: a/b}, {name: a_b}]\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("cases[1].name: 'a_b' would share the folder 'a_b' with case 'a/b'"));
  EXPECT_THAT(scenario_refusal("name: x\nmetrics: {step_response: {wheel: 4}}\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
              HasSubstr("metrics.step_response.wheel = 4: must be in [1, 3]"));
}

TEST(ScenarioFileTest, ReadsTheMotionCommands) {
  const bench::Scenario s = parse_scenario(R"(
name: m
sequence:
  - {name: a, goto: {x_m: 1, y_m: 0.5, theta_deg: 90}, tolerance: {position_m: 0.02, heading_deg: 2}}
  - {command: path, path: {waypoints: [[1, 0], [1, 1]], speed_mps: 0.5, corner_speed_mps: 0.1}, until: {timeout_s: 9}}
  - {circle: {radius_m: 0.5, speed_mps: 0.3, laps: 2}}
  - {figure8: {size_m: 1.6, speed_mps: 0.3}}
  - {intercept: {target: {x_m: 1, y_m: 0, vx_mps: 0, vy_mps: 0.2, bounds: {x_min_m: -2, x_max_m: 2, y_min_m: -1, y_max_m: 1}}}}
  - {command: body_twist, values: [0, 0, 2], until: {theta_deg: -360}}
)",
                                           "s.yaml");
  ASSERT_EQ(s.sequence.size(), 6u);
  const bench::Segment& go = s.sequence[0];
  EXPECT_EQ(go.command, bench::CommandKind::kGoto);
  EXPECT_EQ(go.until.kind, bench::EndKind::kReached);  // no until: it ends when it is there
  EXPECT_DOUBLE_EQ(go.motion.y_m, 0.5);
  EXPECT_DOUBLE_EQ(go.motion.theta_deg, 90.0);
  EXPECT_DOUBLE_EQ(go.motion.tolerance.position_m, 0.02);
  const bench::Segment& path = s.sequence[1];
  EXPECT_EQ(path.command, bench::CommandKind::kPath);
  EXPECT_EQ(path.motion.waypoints, (std::vector<std::array<double, 2>>{{1, 0}, {1, 1}}));
  EXPECT_DOUBLE_EQ(path.motion.corner_speed_mps, 0.1);
  EXPECT_EQ(path.until.kind, bench::EndKind::kReached);
  EXPECT_DOUBLE_EQ(path.until.timeout_s, 9.0);
  EXPECT_EQ(s.sequence[2].command, bench::CommandKind::kCircle);
  EXPECT_DOUBLE_EQ(s.sequence[2].motion.laps, 2.0);
  EXPECT_EQ(s.sequence[3].command, bench::CommandKind::kFigureEight);
  EXPECT_DOUBLE_EQ(s.sequence[3].motion.laps, 1.0);  // the default
  EXPECT_TRUE(s.sequence[4].motion.target.bounded);
  EXPECT_DOUBLE_EQ(s.sequence[4].motion.target.y_max_m, 1.0);
  EXPECT_EQ(s.sequence[5].until.kind, bench::EndKind::kTurned);
  EXPECT_DOUBLE_EQ(s.sequence[5].until.value, -360.0);
  EXPECT_EQ(parse_scenario(to_yaml(s), "again.yaml"), s) << to_yaml(s);
}

TEST(ScenarioFileTest, ReadsTheTrackerAndRefusesWhatTheRobotCannotTrack) {
  const std::string go = "sequence:\n  - {goto: {x_m: 1}}\n";
  EXPECT_THAT(scenario_refusal("name: x\ntracker: firmware\n" + go),
              AllOf(StartsWith("s.yaml:2:"), HasSubstr("tracker: 'firmware' is not a tracker; allowed: bench, robot")));
  EXPECT_THAT(scenario_refusal("name: x\ntracker: robot\npose_source: camera\n" + go),
              AllOf(StartsWith("s.yaml:2:"), HasSubstr("tracker: robot tracks on the firmware's own odometry: it needs pose_source odometry")));
  EXPECT_THAT(scenario_refusal("name: x\ntracker: robot\nsequence:\n  - {name: ball, intercept: {target: {x_m: 1}}}\n"),
              HasSubstr("tracker: robot cannot run segment ball: an intercept needs the target"));
  EXPECT_THAT(scenario_refusal("name: x\ntracker: robot\nsequence:\n  - {goto: {x_m: 1}}\n  - {intercept: {target: {x_m: 1}}}\n"),
              HasSubstr("tracker: robot cannot run segment sequence[1]: an intercept"));
  EXPECT_THAT(scenario_refusal("name: x\ncases:\n  - {name: a, pose_source: camera, tracker: robot}\n" + go),
              AllOf(StartsWith("s.yaml:3:"), HasSubstr("cases[0].tracker: robot tracks on the firmware's own odometry")));
  EXPECT_THAT(scenario_refusal("name: x\ncases:\n  - {name: a, tracker: onboard}\n" + go),
              HasSubstr("cases[0].tracker: 'onboard' is not a tracker; allowed: bench, robot"));
}

TEST(ScenarioFileTest, ADurationIsNotCutShortByTheDefaultTimeout) {
  // Found by a user: until: {duration_s: 120} ran 60 s and was counted as timed out.
  const bench::Scenario s = parse_scenario(
      "name: x\nsequence:\n  - {command: stop, until: {duration_s: 120}}\n"
      "  - {command: stop, until: {duration_s: 5}}\n  - {command: stop, until: {duration_s: 5, timeout_s: 5}}\n",
      "s.yaml");
  EXPECT_EQ(s.sequence[0].until.timeout_s, 120.0);
  EXPECT_EQ(s.sequence[1].until.timeout_s, bench::EndCondition{}.timeout_s);  // a shorter one keeps the default
  EXPECT_EQ(s.sequence[2].until.timeout_s, 5.0);
  EXPECT_EQ(parse_scenario(to_yaml(s), "again.yaml"), s);
  // A duration beyond the timeout's range is refused as the duration it is.
  EXPECT_THAT(scenario_refusal("name: x\nsequence:\n  - {command: stop, until: {duration_s: 1e9}}\n"),
              HasSubstr("sequence[0].until.duration_s"));
}

TEST(ScenarioFileTest, RefusesBadMotionCommandsWithLineAndKey) {
  const auto one = [](const std::string& segment) { return scenario_refusal("name: x\nsequence:\n  - " + segment + "\n"); };
  // A goto steers its own heading: a turn to end it is refused (it had run to its 60 s timeout).
  EXPECT_THAT(one("{goto: {x_m: 0.5, theta_deg: 0}, until: {theta_deg: 90}}"),
              AllOf(StartsWith("s.yaml:3:"), HasSubstr("sequence[0].until.theta_deg: "),
                    HasSubstr("cannot end a motion command (goto): it steers its own heading")));
  EXPECT_THAT(one("{circle: {radius_m: 0.5, speed_mps: 0.3}, until: {theta_deg: 360}}"),
              HasSubstr("cannot end a motion command (circle)"));
  EXPECT_THAT(one("{goto: {x_m: 0.5}, until: {settled: {settle_band_pct: 5, hold_s: 0.5}}}"),
              AllOf(StartsWith("s.yaml:3:"), HasSubstr("sequence[0].until.settled: cannot end a motion command (goto)")));
  EXPECT_THAT(one("{goto: {x_m: 1, z_m: 2}}"), AllOf(StartsWith("s.yaml:3:"), HasSubstr("sequence[0].goto.z_m: unknown key")));
  EXPECT_THAT(one("{command: goto}"), HasSubstr("sequence[0].goto: missing"));
  EXPECT_THAT(one("{goto: {x_m: 1}, circle: {radius_m: 1, speed_mps: 1}}"), HasSubstr("goto or circle, not both"));
  EXPECT_THAT(one("{command: circle, goto: {x_m: 1}}"), HasSubstr("goes with command: goto, not circle"));
  EXPECT_THAT(one("{goto: {x_m: 1}, values: [1, 0, 0]}"), HasSubstr("takes no values"));
  EXPECT_THAT(one("{command: stop, tolerance: {position_m: 1}, until: {duration_s: 1}}"),
              HasSubstr("sequence[0].tolerance: goes with a motion command only"));
  EXPECT_THAT(one("{command: stop, until: {timeout_s: 1}}"), HasSubstr("give exactly one of"));
  EXPECT_THAT(one("{goto: {x_m: 1}, until: {timeout_s: 1, duration_s: 1, theta_deg: 3}}"), HasSubstr("give exactly one of"));
  EXPECT_THAT(one("{goto: {x_m: 20000}}"), AllOf(StartsWith("s.yaml:3:"), HasSubstr("sequence[0].goto.x_m = 20000: must be in [-10000, 10000] m")));
  EXPECT_THAT(one("{goto: {x_m: 1}, tolerance: {position_m: 0}}"), HasSubstr("sequence[0].tolerance.position_m = 0: must be in (0, 10] m"));
  EXPECT_THAT(one("{goto: {x_m: 1}, tolerance: {heading_deg: 200}}"), HasSubstr("sequence[0].tolerance.heading_deg = 200"));
  EXPECT_THAT(one("{path: {waypoints: [], speed_mps: 1}}"), HasSubstr("sequence[0].path.waypoints = 0: must hold 1 to 32 points"));
  EXPECT_THAT(one("{path: {speed_mps: 1}}"), HasSubstr("sequence[0].path.waypoints: expected a list of points"));
  EXPECT_THAT(one("{path: {waypoints: [[1, 2, 3]], speed_mps: 1}}"), HasSubstr("sequence[0].path.waypoints[0]: expected a point [x_m, y_m]"));
  EXPECT_THAT(one("{path: {waypoints: [[1, a]], speed_mps: 1}}"), HasSubstr("sequence[0].path.waypoints[0][1]: expected a number"));
  EXPECT_THAT(one("{path: {waypoints: [[1, 2e5]], speed_mps: 1}}"), HasSubstr("sequence[0].path.waypoints[0][1] = 2e+05: must be in [-10000, 10000] m"));
  EXPECT_THAT(one("{path: {waypoints: [[1, 0]], speed_mps: 0}}"), HasSubstr("sequence[0].path.speed_mps = 0: must be in (0, 10] m/s"));
  EXPECT_THAT(one("{path: {waypoints: [[1, 0]], speed_mps: 0.5, corner_speed_mps: 0.6}}"),
              HasSubstr("sequence[0].path.corner_speed_mps = 0.6: must be at most speed_mps = 0.5 m/s"));
  std::string many = "{path: {speed_mps: 1, waypoints: [";
  for (int i = 0; i < 33; ++i) {
    many += std::string(i ? ", " : "") + "[" + std::to_string(i) + ", 0]";
  }
  EXPECT_THAT(one(many + "]}}"), HasSubstr("sequence[0].path.waypoints = 33: must hold 1 to 32 points"));
  EXPECT_THAT(one("{circle: {radius_m: 0, speed_mps: 1}}"), HasSubstr("sequence[0].circle.radius_m = 0: must be in (0, 100] m"));
  EXPECT_THAT(one("{circle: {radius_m: 1}}"), HasSubstr("sequence[0].circle.speed_mps: missing: required"));
  EXPECT_THAT(one("{figure8: {speed_mps: 1}}"), HasSubstr("sequence[0].figure8.size_m: missing: required"));
  EXPECT_THAT(one("{path: {waypoints: [[1, 0]]}}"), HasSubstr("sequence[0].path.speed_mps: missing: required"));
  EXPECT_THAT(one("{circle: {radius_m: 1, speed_mps: 1, laps: 0}}"), HasSubstr("sequence[0].circle.laps = 0: must be in (0, 1000]"));
  EXPECT_THAT(one("{figure8: {size_m: -1, speed_mps: 1}}"), HasSubstr("sequence[0].figure8.size_m = -1"));
  EXPECT_THAT(one("{figure8: {size_m: 1, speed_mps: 11}}"), HasSubstr("sequence[0].figure8.speed_mps = 11: must be in (0, 10] m/s"));
  EXPECT_THAT(one("{intercept: {}}"), HasSubstr("sequence[0].intercept.target: missing"));
  EXPECT_THAT(one("{intercept: {target: {x_m: 1, vx_mps: 20}}}"), HasSubstr("sequence[0].intercept.target.vx_mps = 20: must be in [-10, 10] m/s"));
  EXPECT_THAT(one("{intercept: {target: {x_m: 1, bounds: {x_min_m: 2, x_max_m: 1}}}}"),
              HasSubstr("sequence[0].intercept.target.bounds.x_max_m = 1: must be in (2, 10000] m"));
  EXPECT_THAT(one("{intercept: {target: {x_m: 3, bounds: {x_min_m: -2, x_max_m: 2}}}}"),
              HasSubstr("sequence[0].intercept.target.x_m = 3: must be in [-2, 2] m"));
  EXPECT_THAT(one("{command: body_twist, values: [0, 0, 1], until: {theta_deg: 0}}"),
              HasSubstr("sequence[0].until.theta_deg = 0: must not be 0"));
  EXPECT_THAT(one("{command: body_twist, values: [0, 0, 1], until: {theta_deg: 40000}}"),
              HasSubstr("sequence[0].until.theta_deg = 40000: must be in [-36000, 36000] deg"));
}

TEST(ScenarioFileTest, TextThatIsNotUtf8IsRefusedAtItsKey) {
  // Found by fuzz_scenario_file: a stray byte in a description did not read back as itself once
  // written (the run folder's scenario.yaml).
  const std::string head = "name: t\nsequence:\n  - {command: stop, until: {duration_s: 1}}\n";
  EXPECT_THAT(scenario_refusal(head + "description: \"ar\xE9 the\"\n"),
              HasSubstr("s.yaml:4:14: description: expected UTF-8 text; byte 0xE9 at character 3 is not"));
  EXPECT_THAT(scenario_refusal(head + "description: \"cut \xE2\x82\"\n"), HasSubstr("byte 0xE2 at character 5"));
  EXPECT_THAT(scenario_refusal(head + "description: \"overlong \xC0\xAF\"\n"), HasSubstr("byte 0xC0"));
  // Real UTF-8 (an en dash, a degree sign, an emoji) reads as it is.
  const bench::Scenario s = parse_scenario(head + "description: \"1\xE2\x80\x93" "2 m at 65\xC2\xB0 \xF0\x9F\x9A\x80\"\n", "s.yaml");
  EXPECT_EQ(s.description, "1\xE2\x80\x93" "2 m at 65\xC2\xB0 \xF0\x9F\x9A\x80");
  EXPECT_EQ(parse_scenario(to_yaml(s), "again.yaml"), s);
}

TEST(ScenarioFileTest, RefusesADuplicateKeyAtAnyDepth) {
  EXPECT_THAT(scenario_refusal("name: x\nsequence:\n  - {command: stop, until: {duration_s: 1, duration_s: 5}}\n"),
              StartsWith("s.yaml:3:44: sequence[0].until.duration_s: duplicate key (first at line 3, "
                         "column 29)"));
  EXPECT_THAT(scenario_refusal("name: x\nseed: 1\nseed: 2\nsequence: [{command: stop, until: {duration_s: 1}}]\n"),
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
  EXPECT_THAT(scenario_refusal("name: x\nfaults: {command_loss_pct: 120}\n" + tail),
              AllOf(StartsWith("s.yaml:2:28: faults.command_loss_pct"), HasSubstr("[0, 100] %")));
  EXPECT_THAT(scenario_refusal("name: x\nfaults: {motor_open: {wheel: 4}}\n" + tail),
              AllOf(HasSubstr("faults.motor_open.wheel = 4"), HasSubstr("1, 2 or 3")));
  EXPECT_THAT(scenario_refusal("name: x\nfaults: {motor_open: {at_s: 1}}\n" + tail),
              HasSubstr("faults.motor_open.wheel: missing"));
  EXPECT_THAT(scenario_refusal("name: x\nfaults: {cut: {at_s: 1, duration_s: -2}}\n" + tail),
              HasSubstr("faults.cut.duration_s = -2"));
  EXPECT_THAT(scenario_refusal("name: x\nfaults: {loss_pct: 1}\n" + tail),
              AllOf(HasSubstr("faults.loss_pct: unknown key"), HasSubstr("command_loss_pct")));
  EXPECT_THAT(scenario_refusal("name: x\nfaults: {delay_s: .nan}\n" + tail), HasSubstr("faults.delay_s = nan"));
}

TEST(ScenarioFileTest, UnknownScenarioNameListsTheShippedOnes) {
  try {
    (void)resolve_scenario_path("table9");
    ADD_FAILURE();
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("no such scenario"), HasSubstr("table1-pi-tuning")));
  }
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

TEST(ScenarioFileTest, AStopTakesNoValuesAndASpinNeedsNoSpeed) {
  EXPECT_THAT(scenario_refusal("name: x\nsequence:\n  - {command: stop, values: [1, 2, 3], until: {duration_s: 1}}\n"),
              StartsWith("s.yaml:3:21: sequence[0].values: stop takes no values"));
  // omega_rad_s alone was dropped without a word beside values; alone it is the polar form.
  EXPECT_THAT(scenario_refusal("name: x\nsequence:\n  - {command: body_twist, values: [1, 0, 0], omega_rad_s: 2, "
                      "until: {duration_s: 1}}\n"),
              HasSubstr("give values or speed_mps/direction_deg/omega_rad_s, not both"));
  const bench::Scenario spin = parse_scenario(
      "name: x\nsequence: [{command: body_twist, omega_rad_s: 2, until: {duration_s: 1}}]\n", "s.yaml");
  EXPECT_EQ(spin.sequence[0].values, (std::array<double, 3>{0.0, 0.0, 2.0}));
}

// parse_scenario(to_yaml(s)) == s: the shipped scenarios, the file with every field, and seeded
// random scenarios over every field a file can hold.
TEST(ScenarioFileTest, TheWrittenScenarioReadsBackTheSame) {
  for (const std::string& name : shipped_scenarios()) {
    SCOPED_TRACE(name);
    const bench::Scenario s = load_scenario(resolve_scenario_path(name));
    const std::string text = to_yaml(s);
    EXPECT_EQ(parse_scenario(text, "again.yaml"), s) << text;
  }
  const bench::Scenario every = parse_scenario(kEveryField, "s.yaml");
  EXPECT_EQ(parse_scenario(to_yaml(every), "again.yaml"), every) << to_yaml(every);
}

bench::Scenario random_scenario(std::mt19937_64& rng) {
  const auto real = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const auto chance = [&rng](double p) { return std::bernoulli_distribution(p)(rng); };
  const auto whole = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const auto text = [&](bool may_be_empty) {
    static const std::vector<std::string> pieces = {"a", "Z", " ", ":", "#", "'", "\"", "\\", "\n",
                                                    "\t", "- ", "[", "{", "é", "0.5", "yes", "~"};
    std::string out = may_be_empty ? "" : "n";
    for (int i = whole(0, 6); i > 0; --i) {
      out += pieces[static_cast<std::size_t>(whole(0, static_cast<int>(pieces.size()) - 1))];
    }
    return out;
  };
  const auto segment = [&]() {
    bench::Segment seg;
    seg.name = chance(0.5) ? text(true) : "";
    seg.command = static_cast<bench::CommandKind>(whole(0, 9));
    bench::MotionSpec& m = seg.motion;
    switch (seg.command) {
      case bench::CommandKind::kStop:
        break;
      case bench::CommandKind::kGoto:
        m.x_m = real(-1e4, 1e4);
        m.y_m = real(-1e4, 1e4);
        m.theta_deg = real(-3600, 3600);
        break;
      case bench::CommandKind::kPath:
        for (int k = whole(1, bench::kMaxWaypoints); k > 0; --k) {
          m.waypoints.push_back({real(-1e4, 1e4), real(-1e4, 1e4)});
        }
        m.speed_mps = real(1e-3, 10);
        m.corner_speed_mps = real(0, m.speed_mps);
        break;
      case bench::CommandKind::kCircle:
      case bench::CommandKind::kFigureEight:
        (seg.command == bench::CommandKind::kCircle ? m.radius_m : m.size_m) = real(1e-3, 100);
        m.speed_mps = real(1e-3, 10);
        m.laps = real(1e-3, 1000);
        break;
      case bench::CommandKind::kIntercept:
        m.target.bounded = chance(0.5);
        if (m.target.bounded) {
          m.target.x_min_m = real(-1e4, 0);
          m.target.x_max_m = real(1, 1e4);
          m.target.y_min_m = real(-1e4, 0);
          m.target.y_max_m = real(1, 1e4);
        }
        m.target.x_m = real(-0.5, 0.5);
        m.target.y_m = real(-0.5, 0.5);
        m.target.vx_mps = real(-10, 10);
        m.target.vy_mps = real(-10, 10);
        break;
      default: {
        const double limit = seg.command == bench::CommandKind::kRawPwm ? 32767.0 : 1000.0;
        seg.values = {real(-limit, limit), real(-limit, limit), chance(0.3) ? 0.0 : real(-limit, limit)};
        break;
      }
    }
    if (bench::is_motion(seg.command)) {
      m.tolerance = {real(1e-3, 10), real(1e-3, 180)};
    }
    seg.until.kind = static_cast<bench::EndKind>(whole(0, bench::is_motion(seg.command) ? 6 : 5));
    if (bench::is_motion(seg.command) &&
        (seg.until.kind == bench::EndKind::kTurned || seg.until.kind == bench::EndKind::kSettled)) {
      seg.until.kind = bench::EndKind::kReached;  // a motion command steers its own heading and wheels
    }
    seg.until.timeout_s = real(1e-3, 86400.0);
    switch (seg.until.kind) {
      case bench::EndKind::kDuration:
        seg.until.value = real(0.0, 86400.0);
        break;
      case bench::EndKind::kDistance:
        seg.until.value = real(1e-6, 1e5);
        break;
      case bench::EndKind::kPositionX:
      case bench::EndKind::kPositionY:
        seg.until.value = real(-1e5, 1e5);
        break;
      case bench::EndKind::kSettled:
        seg.until.settle_band_pct = real(1e-3, 100.0);
        seg.until.hold_s = real(0.0, 3600.0);
        break;
      case bench::EndKind::kTurned:
        seg.until.value = chance(0.5) ? real(1e-3, 36000.0) : -real(1e-3, 36000.0);
        break;
      case bench::EndKind::kReached:
        break;
    }
    return seg;
  };
  bench::Scenario s;
  s.name = text(false);
  s.description = text(true);
  s.notes = text(true);
  s.robot = chance(0.5) ? "paper" : text(false) + ".yaml";
  s.seed = rng();
  s.cycles = whole(1, 10000);
  s.variation = {real(0, 2), real(0, 0.5)};
  s.faults.command_loss_pct = real(0, 100);
  s.faults.telemetry_loss_pct = chance(0.5) ? 0.0 : real(0, 100);
  s.faults.duplicate_pct = real(0, 100);
  s.faults.reorder_pct = real(0, 100);
  s.faults.delay_s = real(0, 10);
  s.faults.jitter_s = real(0, 10);
  s.faults.cut_at_s = real(0, 86400);
  s.faults.cut_s = real(0, 86400);
  s.faults.motor_open = {whole(0, 3), real(0, 86400)};
  s.faults.encoder_stuck = {whole(0, 3), real(0, 86400)};
  s.faults.battery_sag_at_s = real(0, 86400);
  s.faults.battery_sag_v_per_s = real(0, 100);
  s.faults.battery_min_v = real(0, 50);
  s.pose_source = chance(0.5) ? bench::PoseSource::kCamera : bench::PoseSource::kOdometry;
  s.camera = {real(1e-3, 1000), real(0, 1), real(0, 90), real(0, 1), real(0, 100), real(1e-3, 1)};
  s.tracker = chance(0.5) ? bench::Tracker::kRobot : bench::Tracker::kBench;
  for (int i = whole(1, 4); i > 0; --i) {
    s.sequence.push_back(segment());
  }
  for (int i = whole(0, 3); i > 0; --i) {
    bench::Case c;
    c.name = text(false) + std::to_string(i);
    if (chance(0.5)) c.overrides.kp = real(0, 1000);
    if (chance(0.5)) c.overrides.ki = real(0, 1000);
    if (chance(0.5)) c.overrides.period_s = real(0.0005, 1);
    if (chance(0.5)) c.overrides.lifted = chance(0.5);
    if (chance(0.5)) c.overrides.pose_source = chance(0.5) ? bench::PoseSource::kCamera : bench::PoseSource::kOdometry;
    if (chance(0.5)) c.overrides.tracker = chance(0.5) ? bench::Tracker::kRobot : bench::Tracker::kBench;
    for (int k = chance(0.5) ? whole(1, 3) : 0; k > 0; --k) {
      c.sequence.push_back(segment());
    }
    s.cases.push_back(c);
  }
  if (chance(0.5)) s.metrics.step_response = bench::StepResponseSpec{whole(1, 3), real(1e-3, 100)};
  s.metrics.cycle_error = chance(0.5);
  if (chance(0.5)) s.metrics.drift = bench::DriftSpec{real(1e-3, 1e4)};
  if (chance(0.5)) s.metrics.direction = bench::DirectionSpec{real(-1e4, 1e4)};
  s.metrics.speed_limits = chance(0.5);
  if (chance(0.5)) {
    s.kinematics_check = bench::KinematicsCheckSpec{real(-100, 100), real(-100, 100),
                                                    real(-1000, 1000), real(-3600, 3600)};
  }
  // What the robot cannot track (the camera, an intercept) goes back to the bench, as validate() asks.
  const auto trackable = [&s](const bench::Case& c) {
    if (c.overrides.pose_source.value_or(s.pose_source) == bench::PoseSource::kCamera) {
      return false;
    }
    for (const bench::Segment& seg : bench::sequence_of(s, c)) {
      if (seg.command == bench::CommandKind::kIntercept) {
        return false;
      }
    }
    return true;
  };
  for (bench::Case& c : s.cases) {
    if (c.overrides.tracker == bench::Tracker::kRobot && !trackable(c)) {
      c.overrides.tracker = bench::Tracker::kBench;
    }
  }
  for (const bench::Case& c : bench::cases_of(s)) {
    if (!c.overrides.tracker && !trackable(c)) {
      s.tracker = bench::Tracker::kBench;
    }
  }
  return s;
}

TEST(ScenarioFileTest, SeededRandomScenariosReadBackTheSame) {
  std::mt19937_64 rng(20261213);
  constexpr int kCases = 2000;
  for (int i = 0; i < kCases; ++i) {
    const bench::Scenario s = random_scenario(rng);
    ASSERT_NO_THROW(bench::validate(s)) << "case " << i << " is not a valid scenario";
    const std::string text = to_yaml(s);
    bench::Scenario back;
    ASSERT_NO_THROW(back = parse_scenario(text, "random.yaml")) << text;
    ASSERT_EQ(back, s) << "case " << i << ":\n" << text;
  }
}

// The key table of docs/scenarios.md is the one the scenario field tables give.
TEST(ScenarioFileTest, TheDocsKeyTableIsTheFieldTable) {
  std::ifstream in(std::string(OMNI_SOURCE_DIR) + "/docs/scenarios.md");
  std::stringstream doc_text;
  doc_text << in.rdbuf();
  const std::string doc = doc_text.str();
  const std::size_t open = doc.find("<!-- keys:");
  const std::size_t close = doc.find("<!-- end keys -->");
  ASSERT_NE(open, std::string::npos);
  ASSERT_NE(close, std::string::npos);
  const std::size_t from = doc.find("-->", open) + 4;
  EXPECT_EQ(doc.substr(from, close - from), scenario_keys_markdown())
      << "paste the second table (scenario_keys_markdown()) between the markers of "
         "docs/scenarios.md";
}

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
      lines, "s.yaml", [](const std::string& t) { return scenario_refusal(t); },
      [](const std::string&) { return false; });
  EXPECT_GE(fields, 38);  // regression guard: observed 38 (2026-12-16), no slack: one lost fails
}

}  // namespace
}  // namespace omni::config
