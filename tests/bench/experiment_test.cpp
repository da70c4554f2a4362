#include "omni/bench/experiment.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "omni/bench/paper_report.hpp"
#include "omni/bench/team.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/link/sim_link.hpp"
#include "../support/sim_factory.hpp"
#include "../support/stub_link.hpp"

namespace omni::bench {
namespace {

using omni::testing::sim_factory;

Segment segment(CommandKind kind, std::array<double, 3> values, EndKind until, double value) {
  Segment s;
  s.command = kind;
  s.values = values;
  s.until.kind = until;
  s.until.value = value;
  return s;
}

TEST(RunnerTest, DurationSegmentsLastTheirWholeTicks) {
  Scenario s;
  s.name = "t";
  s.sequence = {segment(CommandKind::kWheelSpeeds, {5, 5, 5}, EndKind::kDuration, 0.3),
                segment(CommandKind::kStop, {0, 0, 0}, EndKind::kDuration, 0.15)};
  const ScenarioResult r = run_scenario(s, sim_factory(), 1);
  ASSERT_EQ(r.cases.size(), 1u);
  const CaseRun& run = r.cases[0].run;
  ASSERT_EQ(run.spans.size(), 2u);
  EXPECT_EQ(run.spans[0].last - run.spans[0].first + 1, 20u);  // 0.3 s / 15 ms
  EXPECT_EQ(run.spans[1].last - run.spans[1].first + 1, 10u);
  EXPECT_EQ(run.ticks.size(), 31u);  // and the tick before the first segment
  EXPECT_TRUE(run.complete);
}

TEST(SimLinkTest, TimeAdvancesOnePeriodPerTick) {
  link::SimLink dut{plant::RobotConfig{}};
  EXPECT_EQ(dut.time_us(), 0u);
  link::TickSample t;
  ASSERT_EQ(dut.next(t), link::LinkStatus::kOk);
  ASSERT_EQ(dut.next(t), link::LinkStatus::kOk);
  EXPECT_EQ(t.utime_us, 30000u);  // two ticks of 15 ms
  EXPECT_EQ(t.telemetry.time_us, 30000u);
  EXPECT_EQ(t.truth->time_us, 30000u);
  EXPECT_TRUE(dut.info().simulated);
  EXPECT_EQ(dut.info().counts_per_rev, 550.0);
}

TEST(RunnerTest, DistanceSegmentEndsOnTheOdometry) {
  Scenario s;
  s.name = "t";
  s.sequence = {segment(CommandKind::kBodyTwist, {0.5, 0, 0}, EndKind::kDistance, 0.4)};
  const CaseRun run = run_scenario(s, sim_factory(), 1).cases[0].run;
  const TickRecord& end = run.ticks.back();
  EXPECT_GE(end.odometry.x, 0.4);
  EXPECT_LT(end.odometry.x, 0.4 + 0.5 * 0.015 + 0.002);  // stopped within one tick of it
}

TEST(RunnerTest, WorldTwistIsTurnedIntoTheBodyFrame) {
  plant::RobotConfig robot;
  robot.sim.start_pose = {0.0, 0.0, std::numbers::pi / 2.0};  // facing world +y
  Scenario s;
  s.name = "t";
  s.sequence = {segment(CommandKind::kWorldTwist, {0.5, 0, 0}, EndKind::kDuration, 2.0)};
  const CaseRun run = run_scenario(s, sim_factory(robot), 1).cases[0].run;
  // World +x at heading 90 deg is body -y; every tick the command follows the odometry heading of
  // the tick before: (0.5 cos theta, -0.5 sin theta). (The heading does wander: wheel 1 runs at twice
  // the speed of wheels 2 and 3, and their run-ups differ through the gearbox friction.)
  EXPECT_NEAR(run.ticks[1].command_values[0], 0.0, 1e-7);  // Box2D keeps the start angle in float
  EXPECT_NEAR(run.ticks[1].command_values[1], -0.5, 1e-7);
  for (std::size_t k = 2; k < run.ticks.size(); ++k) {
    const double theta = run.ticks[k - 1].odometry.theta;
    EXPECT_NEAR(run.ticks[k].command_values[0], 0.5 * std::cos(theta), 1e-12);
    EXPECT_NEAR(run.ticks[k].command_values[1], -0.5 * std::sin(theta), 1e-12);
  }
  // regression guard: observed x 0.61 m, y -0.029 m (2026-12-16); at most 0.5 m/s x 2 s = 1 m in x
  EXPECT_GT(run.ticks.back().truth->X_WB.x, 0.5);
  EXPECT_NEAR(run.ticks.back().truth->X_WB.y, 0.0, 0.05);
}

// The triangle of Table 2 (1 m legs at 1 m/s in directions 0, 120, 240 deg, 1 s stops), three
// cycles, default seed, no variation.
Scenario triangle(CommandKind kind) {
  Scenario s;
  s.name = "triangle";
  s.cycles = 3;
  s.metrics.cycle_error = true;
  for (const double deg : {0.0, 120.0, 240.0}) {
    const double a = deg * std::numbers::pi / 180.0;
    Segment leg = segment(kind, {std::cos(a), std::sin(a), 0.0}, EndKind::kDistance, 1.0);
    leg.until.timeout_s = 10.0;
    s.sequence.push_back(leg);
    s.sequence.push_back(segment(CommandKind::kStop, {0, 0, 0}, EndKind::kDuration, 1.0));
  }
  return s;
}

// The physics behind the Table 2 row (docs/paper-results.md, "The robot as built and how the
// paper's robot was driven"). Perfect wheels, legs in the robot's own frame: nothing turns the
// robot, and the triangle closes to a centimetre or two.
TEST(TrianglePhysicsTest, PerfectWheelsInTheRobotsFrameCloseTheTriangle) {
  const Metrics m = run_scenario(triangle(CommandKind::kBodyTwist), sim_factory(), 1).cases[0].metrics;
  // regression guard: observed 0.09 cm (2026-12-16), bound under the paper's 4.5 cm
  EXPECT_LT(m.get("cycle_error.true.max_cm"), 4.0);
}

// The same perfect robot with each leg's direction turned through its odometry heading: at the
// first small heading error the standing wheel is asked for a fraction of a rad/s it cannot turn
// against its friction under the nearly integral-only PI, and the stuck wheel turns the robot
// further; the first cycles miss by far more than the paper's 4.5 cm.
TEST(TrianglePhysicsTest, LegsTurnedThroughTheOdometryHeadingRunOff) {
  const Metrics m = run_scenario(triangle(CommandKind::kWorldTwist), sim_factory(), 1).cases[0].metrics;
  EXPECT_GT(m.get("cycle_error.true.max_cm"), 6.0);  // regression guard: observed 13.5 cm
}

// Driving wheels whose motor constants are 10 % apart run up unequally under their PI loops, and
// in the robot's frame nothing corrects the turn that leaves: the starting instance of the
// calibration misses by over 10 cm a cycle, which is why the default robot's motors are 1 % apart.
TEST(TrianglePhysicsTest, MotorConstantsTenPercentApartTurnTheTriangle) {
  plant::RobotConfig robot;
  robot.tolerances.motor_constant_scale = {1.0, 0.95, 1.05};
  const Metrics m =
      run_scenario(triangle(CommandKind::kBodyTwist), sim_factory(robot), 1).cases[0].metrics;
  EXPECT_GT(m.get("cycle_error.true.mean_cm"), 10.0);  // regression guard: observed 17.6 cm
}

// One drive of Table 3 for 4 s, default seed: wheel speeds through the PI, or raw PWM.
Metrics table3_drive(std::array<double, 3> wheels, CommandKind kind = CommandKind::kWheelSpeeds,
                     plant::RobotConfig robot = {}) {
  Scenario s;
  s.name = "limits";
  s.metrics.speed_limits = true;
  s.sequence = {segment(kind, wheels, EndKind::kDuration, 4.0)};
  return run_scenario(s, sim_factory(robot), 1).cases[0].metrics;
}

// Acceleration per unit of top speed (0.9 / t_90) of the spin over that of the linear drive.
double spin_over_linear(double wheel_speed) {
  const Metrics linear = table3_drive({0, wheel_speed, -wheel_speed});
  const Metrics spin = table3_drive({wheel_speed, wheel_speed, wheel_speed});
  return (spin.get("limits.true.angular_accel_rad_s2") / spin.get("limits.true.angular_speed_rad_s")) /
         (linear.get("limits.true.linear_accel_mps2") / linear.get("limits.true.linear_speed_mps"));
}

// The physics behind the Table 3 rows (docs/paper-results.md, Table 3). Asked for the motor's
// no-load speed, more than the wheels reach on the floor, the PI ends at full PWM: the drive gives
// the open-loop top speeds, as one drive per row pair of the paper does. Asked for 19 rad/s, which
// they reach, it settles short of them.
TEST(Table3PhysicsTest, AskedBeyondReachThePiEndsAtTheOpenLoopTopSpeed) {
  const double open_loop =
      table3_drive({0, 255, -255}, CommandKind::kRawPwm).get("limits.true.linear_speed_mps");
  // regression guard: observed 0.99999 and 0.9917 x open loop (2026-12-16); the second has 0.3 %
  EXPECT_NEAR(table3_drive({0, 20.4, -20.4}).get("limits.true.linear_speed_mps"), open_loop,
              1e-3 * open_loop);
  EXPECT_LT(table3_drive({0, 19, -19}).get("limits.true.linear_speed_mps"), 0.995 * open_loop);
}

// The spin's lighter load per wheel runs up ahead of the linear drive, but with a setpoint the
// wheels reach, its last approach slows as the error shrinks and the two reach 90 % together
// (0.99x); asked beyond reach the error stays large to the end (1.08x here, the paper's 1.15x).
TEST(Table3PhysicsTest, TheSpinRunsUpAheadOnlyWhenAskedBeyondReach) {
  const double reachable = spin_over_linear(19.0);
  const double beyond = spin_over_linear(20.4);
  // regression guard: observed beyond 1.078, reachable 0.988 (2026-12-16)
  EXPECT_GT(beyond, 1.03);
  EXPECT_GT(beyond, reachable + 0.05);
}

// Under the PI the yaw inertia hardly moves the spin's run-up (the integrator sets it), where at
// full PWM it does: the paper's 6.63 rad/s^2 says little about the robot's inertia.
TEST(Table3PhysicsTest, YawInertiaMovesTheOpenLoopSpinNotThePiRunUp) {
  const auto accel = [](double inertia, CommandKind kind, double value) {
    plant::RobotConfig robot;
    robot.chassis.yaw_inertia_kg_m2 = inertia;
    return table3_drive({value, value, value}, kind, robot).get("limits.true.angular_accel_rad_s2");
  };
  const double pi_light = accel(0.015, CommandKind::kWheelSpeeds, 20.4);
  const double pi_heavy = accel(0.035, CommandKind::kWheelSpeeds, 20.4);
  // regression guard: observed 0.984 and 1.283 (2026-12-16)
  EXPECT_NEAR(pi_light / pi_heavy, 1.0, 0.03);
  EXPECT_GT(accel(0.015, CommandKind::kRawPwm, 255) / accel(0.035, CommandKind::kRawPwm, 255), 1.2);
}

TEST(RunnerTest, SameSeedSameNumbersAndVariationFollowsTheSeed) {
  Scenario s;
  s.name = "t";
  s.cycles = 2;
  s.variation.battery_sd_v = 0.5;
  s.variation.rolling_resistance_sd = 0.1;
  s.metrics.cycle_error = true;
  s.sequence = {segment(CommandKind::kWorldTwist, {0.6, 0, 0}, EndKind::kDuration, 0.6),
                segment(CommandKind::kStop, {0, 0, 0}, EndKind::kDuration, 0.5)};
  const ScenarioResult a = run_scenario(s, sim_factory(), 5);
  const ScenarioResult b = run_scenario(s, sim_factory(), 5);
  const ScenarioResult c = run_scenario(s, sim_factory(), 6);
  EXPECT_EQ(a.cases[0].metrics.get("cycle_error.true.mean_cm"),
            b.cases[0].metrics.get("cycle_error.true.mean_cm"));
  EXPECT_NE(a.cases[0].metrics.get("cycle_error.true.mean_cm"),
            c.cases[0].metrics.get("cycle_error.true.mean_cm"));
  // The battery seen in telemetry is the cycle's draw, not the nominal 12 V.
  EXPECT_NE(a.cases[0].run.ticks.back().telemetry.battery_v, 12.0);
}

// A robot that goes silent after a few ticks.
class DyingLink final : public testing::StubLink {
 protected:
  std::optional<link::TickSample> make_tick(int call) override {
    if (call >= 5) {
      return std::nullopt;
    }
    link::TickSample tick;
    tick.telemetry.command_sequence = last_command();
    tick.telemetry.sequence = static_cast<std::uint32_t>(call);  // a firmware numbers its ticks
    tick.utime_us = 15000ULL * static_cast<unsigned>(call + 1);
    return tick;
  }
};

// A robot that answers but never takes a command.
class DeafLink final : public testing::StubLink {
 protected:
  std::optional<link::TickSample> make_tick(int) override { return link::TickSample{}; }
};

TEST(RunnerTest, ARobotThatIgnoresCommandsEndsTheRunIncomplete) {
  Scenario s;
  s.name = "t";
  s.sequence = {segment(CommandKind::kWheelSpeeds, {5, 5, 5}, EndKind::kDuration, 1.0)};
  const ScenarioResult r = run_scenario(
      s, [](const Case&, std::uint64_t) { return std::unique_ptr<link::RobotLink>(new DeafLink); }, 1);
  EXPECT_FALSE(r.complete());
  EXPECT_NE(r.cases[0].run.incomplete_reason.find("does not acknowledge"), std::string::npos);
}

TEST(RunnerTest, LostLinkEndsTheRunIncomplete) {
  Scenario s;
  s.name = "t";
  s.sequence = {segment(CommandKind::kWheelSpeeds, {5, 5, 5}, EndKind::kDuration, 10.0)};
  const ScenarioResult r = run_scenario(
      s, [](const Case&, std::uint64_t) { return std::unique_ptr<link::RobotLink>(new DyingLink); }, 1);
  EXPECT_FALSE(r.complete());
  EXPECT_EQ(r.cases[0].run.ticks.size(), 5u);
  EXPECT_FALSE(r.cases[0].run.incomplete_reason.empty());
}

TEST(RunnerTest, CancelEndsTheRunInterruptedNotLost) {
  Scenario s;
  s.name = "t";
  s.sequence = {segment(CommandKind::kWheelSpeeds, {5, 5, 5}, EndKind::kDuration, 10.0)};
  std::atomic<bool> cancel{false};
  ScenarioOptions options;
  options.cancel = &cancel;
  options.tick_callback_for = [&cancel](const Case&) {
    return [&cancel](const CaseRun&, const TickRecord& tick) { cancel = tick.tick >= 20; };
  };
  const ScenarioResult r = run_scenario(s, sim_factory(), 1, options);
  EXPECT_FALSE(r.complete());
  EXPECT_EQ(r.incomplete_cause(), IncompleteCause::kInterrupted);
  EXPECT_EQ(r.incomplete_reason(), "interrupted (Ctrl-C)");
  EXPECT_EQ(r.cases[0].run.ticks.size(), 21u);  // ticks 0..20: the next one is never asked for
  const ScenarioResult lost = run_scenario(
      s, [](const Case&, std::uint64_t) { return std::unique_ptr<link::RobotLink>(new DyingLink); }, 1);
  EXPECT_EQ(lost.incomplete_cause(), IncompleteCause::kLost);
  EXPECT_EQ(lost.incomplete_reason(), "the robot stopped sending telemetry");
}

TEST(RunnerTest, TheTickCallbackSeesEveryTickInOrderWhetherTheRunKeepsThemOrNot) {
  Scenario s;
  s.name = "t";
  s.cycles = 2;
  s.sequence = {segment(CommandKind::kWheelSpeeds, {5, 5, 5}, EndKind::kDuration, 0.3),
                segment(CommandKind::kStop, {0, 0, 0}, EndKind::kDuration, 0.15)};
  const auto seen_by_callback = [&s](bool keep) {
    std::vector<std::int64_t> ticks;
    ScenarioOptions options;
    options.keep_ticks = keep;
    options.tick_callback_for = [&ticks](const Case&) {
      return [&ticks](const CaseRun& run, const TickRecord& tick) {
        EXPECT_EQ(run.tick_count, ticks.size() + 1);  // the run so far includes this tick
        ticks.push_back(tick.tick);
      };
    };
    const ScenarioResult r = run_scenario(s, sim_factory(), 1, options);
    EXPECT_EQ(r.cases[0].run.ticks.size(), keep ? ticks.size() : 0u);
    return ticks;
  };
  const std::vector<std::int64_t> kept = seen_by_callback(true);
  ASSERT_EQ(kept.size(), 61u);  // two cycles of 20 + 10 ticks, and the tick before them
  for (std::size_t k = 0; k < kept.size(); ++k) {
    EXPECT_EQ(kept[k], static_cast<std::int64_t>(k));
  }
  EXPECT_EQ(seen_by_callback(false), kept);
}

// A simulated robot that shows the run's first command in force, with its ground truth, and is
// never heard of again.
class OneTickLink final : public testing::StubLink {
 public:
  explicit OneTickLink(link::RobotInfo info) : StubLink(std::move(info)) {}

 protected:
  std::optional<link::TickSample> make_tick(int call) override {
    if (call > 0) {
      return std::nullopt;
    }
    link::TickSample tick;
    tick.telemetry.sequence = 41;
    tick.telemetry.command_sequence = last_command();
    tick.telemetry.battery_v = 12.0;
    tick.truth = link::TruthSample{};
    return tick;
  }
};

// Values that are numbers in any run: counts (of ticks, of messages, of commands, in seconds of
// ticks), the scenario's own settings, and the directions commanded at the start heading.
bool counted_or_set(const std::string& name) {
  for (const char* prefix : {"link.", "health.", "faults.", "firmware.", "contact.", "segments_timed_out",
                             "duration_s", "step.settle_band_pct", "drift.at_distance_m",
                             "drift.direction_deg", "direction.commanded_deg"}) {
    if (name.rfind(prefix, 0) == 0) {
      return true;
    }
  }
  return false;
}

// Every shipped scenario on a robot of the paper's kind behind `make`: it returns, incomplete with
// `cause`, every metric a number only if it is a count or a setting, and NaN with a reason otherwise.
// A team's world in which nothing moves: each member's link is make(info)'s.
template <typename MakeLink>
class StillTeam final : public TeamWorld {
 public:
  StillTeam(MakeLink make, link::RobotInfo info) : make_(make), info_(std::move(info)) {}
  std::unique_ptr<link::RobotLink> make_link(std::size_t, const Case&, std::uint64_t) override { return make_(info_); }
  void step() override {}
  [[nodiscard]] Metrics metrics() const override { return {}; }

 private:
  MakeLink make_;
  link::RobotInfo info_;
};

template <typename MakeLink>
void expect_every_shipped_scenario_ends_incomplete(MakeLink make, IncompleteCause cause) {
  for (const std::string& name : config::shipped_scenarios()) {
    SCOPED_TRACE(name);
    const std::string path = config::resolve_scenario_path(name);
    const Scenario s = config::load_scenario(path);
    const plant::RobotConfig robot = config::load_robot_config(config::resolve_robot_path(s.robot, path));
    const link::RobotInfo info = link::robot_info(robot);
    ScenarioOptions options;
    options.motion = MotionSetup{robot.motion, robot.firmware.pwm_limit};
    if (!s.team.empty()) {
      // A team: every member on such a robot, in a world that never moves; each ends incomplete.
      EXPECT_THROW((void)run_scenario(s, [&info, &make](const Case&, std::uint64_t) { return make(info); }, s.seed,
                                      options),
                   std::invalid_argument);
      StillTeam<MakeLink> world(make, info);
      const ScenarioResult r = run_team(s, cases_of(s), world, s.seed, options);
      EXPECT_FALSE(r.complete());
      ASSERT_EQ(r.cases.size(), s.team.size() + 1);  // and the team's own
      for (std::size_t i = 0; i < s.team.size(); ++i) {
        EXPECT_FALSE(r.cases[i].run.complete) << s.team[i].name;
        EXPECT_EQ(r.cases[i].run.case_name, s.team[i].name);
      }
      EXPECT_EQ(r.incomplete_cause(), cause);
      continue;
    }
    const ScenarioResult r = run_scenario(
        s, [&info, &make](const Case&, std::uint64_t) { return make(info); }, s.seed, options);
    if (s.kinematics_check) {
      EXPECT_TRUE(r.kinematics.has_value());  // needs no robot's telemetry
      continue;
    }
    EXPECT_FALSE(r.complete());
    EXPECT_EQ(r.incomplete_cause(), cause);
    ASSERT_EQ(r.cases.size(), 1u);  // the cases after an incomplete one do not run
    const Metrics& m = r.cases[0].metrics;
    EXPECT_GT(m.values.size(), 8u);  // regression guard: observed 19 to 24 (2026-12-16), a floor
    for (const auto& [metric, value] : m.values) {
      if (std::isnan(value)) {
        EXPECT_FALSE(m.reason(metric).empty()) << metric;
      } else {
        EXPECT_TRUE(counted_or_set(metric)) << metric << " = " << value;
      }
    }
  }
}

TEST(RunScenarioTest, EveryShippedScenarioOnARobotThatNeverSendsATickEndsIncompleteWithReasons) {
  expect_every_shipped_scenario_ends_incomplete(
      [](const link::RobotInfo& info) { return std::unique_ptr<link::RobotLink>(new testing::SilentLink(info)); },
      IncompleteCause::kNoTelemetry);
}

TEST(RunScenarioTest, EveryShippedScenarioOnARobotLostAfterOneTickEndsIncompleteWithReasons) {
  expect_every_shipped_scenario_ends_incomplete(
      [](const link::RobotInfo& info) { return std::unique_ptr<link::RobotLink>(new OneTickLink(info)); },
      IncompleteCause::kLost);
}

TEST(PaperReportTest, AVerticalBarInANoteStaysInItsCell) {
  ReportRow row;
  row.id = "fig9.drift_y_m";
  row.quantity = "drift";
  row.unit = "m";
  row.omnibench = 0.13;
  row.note = "|lateral drift| at 2.5 m";
  const std::string md = report_markdown({row}, {}, ReportRobot{});
  const std::size_t at = md.find("| fig9.drift_y_m |");
  ASSERT_NE(at, std::string::npos);
  const std::string line = md.substr(at, md.find('\n', at) - at);
  EXPECT_NE(line.find("\\|lateral drift\\| at 2.5 m"), std::string::npos) << line;
  int bars = 0;  // the cell borders only: ten for nine columns
  for (std::size_t k = 0; k < line.size(); ++k) {
    bars += line[k] == '|' && (k == 0 || line[k - 1] != '\\') ? 1 : 0;
  }
  EXPECT_EQ(bars, 10) << line;
}

TEST(PaperReportTest, RowsCarryTheDocumentedIdsAndJudgeTheirBands) {
  ReportRow inside;
  ReportRow outside;
  std::vector<ReportRow> rows;
  Scenario limits;
  limits.name = "table3-limits";
  ScenarioResult result;
  result.scenario = limits;
  CaseResult linear;
  linear.run.case_name = "linear-open-loop";
  linear.metrics.set("limits.true.linear_speed_mps", 1.12);
  CaseResult spin;
  spin.run.case_name = "spin-open-loop";
  spin.metrics.set("limits.true.angular_speed_rad_s", 6.0);  // 20 % low
  result.cases = {linear, spin};
  rows = paper_rows({result}, true);
  std::set<std::string> ids;
  for (const ReportRow& r : rows) {
    ids.insert(r.id);
  }
  EXPECT_TRUE(ids.count("table3.max_linear_velocity"));
  EXPECT_TRUE(ids.count("table3.max_angular_acceleration"));
  for (const ReportRow& r : rows) {
    if (r.id == "table3.max_linear_velocity") {
      EXPECT_TRUE(*r.within);
    }
    if (r.id == "table3.max_angular_velocity") {
      EXPECT_FALSE(*r.within);
    }
    if (r.id == "table3.max_linear_acceleration") {
      EXPECT_FALSE(*r.within);  // not measured: NaN is never within
    }
  }
  EXPECT_FALSE(all_within(rows));
  const nlohmann::json j =
      nlohmann::json::parse(report_json(rows, ReportRobot{"mine", "robots/mine.yaml", "", ""}));
  ASSERT_TRUE(j.contains("experiments"));
  EXPECT_EQ(j["robot"]["name"], "mine");  // a report on the user's robot says so
  EXPECT_EQ(j["robot"]["file"], "robots/mine.yaml");
  EXPECT_TRUE(j["robot"]["measured_file"].is_null());
  const nlohmann::json& first = j["experiments"][0];
  for (const char* key : {"id", "quantity", "unit", "paper", "omnibench", "band", "within", "note"}) {
    EXPECT_TRUE(first.contains(key)) << key;
  }
}

TEST(PaperReportTest, NotesSayWhyARowWasNotMeasuredAndSpeakOfThePaperRobotOnlyOnIt) {
  // Found by a new-user trial: on a slower robot Fig. 10's run timed out before x = 4 m, and the
  // note said "from odometry (no ground truth) at x = 4 m; y there nan m"; the Fig. 9 and Table 2
  // notes spoke of robots/paper.yaml's fitted wheels on the user's own robot.
  ScenarioResult fig10;
  fig10.scenario.name = "fig10-manoeuvre";
  CaseResult run;
  run.metrics.set_missing("direction.true.direction_deg", "the robot's world x never moved 4 m from the start");
  run.metrics.set_missing("direction.odometry.direction_deg", "the odometry's x never moved 4 m from the start");
  fig10.cases = {run};
  ScenarioResult fig9;
  fig9.scenario.name = "fig9-forward";
  CaseResult drift;
  drift.metrics.set("drift.true.lateral_m", 0.0003);
  drift.metrics.set("drift.odometry.lateral_m", 0.0001);
  fig9.cases = {drift};
  const auto note_of = [](const std::vector<ReportRow>& rows, const std::string& id) {
    for (const ReportRow& r : rows) {
      if (r.id == id) {
        return r.note;
      }
    }
    return std::string("(no row)");
  };
  const std::vector<ReportRow> mine = paper_rows({fig10, fig9}, false);
  EXPECT_EQ(note_of(mine, "fig10.direction_deg"), "not measured: the robot's world x never moved 4 m from the start");
  EXPECT_EQ(note_of(mine, "fig9.drift_y_m"), "|lateral drift| at 2.5 m along, from ground truth; the robot's odometry sees 0.000 m");
  const std::vector<ReportRow> paper = paper_rows({fig9}, true);
  EXPECT_NE(note_of(paper, "fig9.drift_y_m").find("robots/paper.yaml were fitted"), std::string::npos);
  ReportRobot robot{"mine", "mine.yaml", "", ""};
  robot.paper_robot = false;
  EXPECT_NE(report_markdown(mine, {fig9}, robot).find("written for the paper's robot"), std::string::npos);
  EXPECT_EQ(report_markdown(paper, {fig9}, ReportRobot{}).find("written for the paper's robot"), std::string::npos);
}

}  // namespace
}  // namespace omni::bench
