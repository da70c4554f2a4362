#include "omni/bench/metrics.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "omni/bench/experiment.hpp"
#include "omni/core/random.hpp"
#include "../support/constants.hpp"
#include "../support/metrics_soup.hpp"
#include "omni/bench/runner.hpp"
#include "omni/link/sim_link.hpp"

namespace omni::bench {
namespace {

constexpr double kDt = 0.001;
using omni::testing::kExactTol;

// y(t) = sp (1 - exp(-t / tau)), sampled every kDt for `seconds`.
void first_order(double sp, double tau, double seconds, std::vector<double>& t,
                 std::vector<double>& y) {
  for (double s = 0.0; s <= seconds; s += kDt) {
    t.push_back(s);
    y.push_back(sp * (1.0 - std::exp(-s / tau)));
  }
}

TEST(StepResponseTest, FirstOrderHasTheTextbookNumbers) {
  std::vector<double> t;
  std::vector<double> y;
  first_order(15.0, 0.5, 10.0, t, y);
  const StepResponse dut = step_response(t, y, 15.0, 5.0);
  // 10-90 % rise of a first-order lag: tau ln 9 = 1.0986 s; 5 % settling: tau ln 20 = 1.4979 s.
  EXPECT_NEAR(dut.rise_time_s, 0.5 * std::log(9.0), 1e-3);
  EXPECT_NEAR(dut.settling_time_s, 0.5 * std::log(20.0), 2e-3);
  EXPECT_EQ(dut.overshoot_pct, 0.0);
  EXPECT_NEAR(dut.steady_state_error, 0.0, 1e-6);
}

TEST(StepResponseTest, UnderdampedSecondOrderOvershootsByTheFormula) {
  // Unit-gain second order, zeta 0.3, wn 5 rad/s: overshoot exp(-pi zeta / sqrt(1 - zeta^2)) =
  // 37.23 %; 2 % settling ~ 4 / (zeta wn) = 2.67 s (the envelope estimate).
  const double zeta = 0.3;
  const double wn = 5.0;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double phi = std::acos(zeta);
  std::vector<double> t;
  std::vector<double> y;
  for (double s = 0.0; s <= 10.0; s += kDt) {
    t.push_back(s);
    y.push_back(2.0 * (1.0 - std::exp(-zeta * wn * s) * std::sin(wd * s + phi) /
                                 std::sqrt(1.0 - zeta * zeta)));
  }
  const StepResponse dut = step_response(t, y, 2.0, 2.0);
  EXPECT_NEAR(dut.overshoot_pct,
              100.0 * std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)), 0.05);
  // Last exit from the 2 % band of the samples: 2.246 s by hand; the envelope bound is 2.64 s.
  EXPECT_GT(dut.settling_time_s, 2.0);
  EXPECT_LT(dut.settling_time_s, 2.8);
}

TEST(StepResponseTest, NegativeStepIsMirrored) {
  std::vector<double> t;
  std::vector<double> y;
  first_order(-15.0, 0.5, 10.0, t, y);
  const StepResponse dut = step_response(t, y, -15.0, 5.0);
  EXPECT_NEAR(dut.rise_time_s, 0.5 * std::log(9.0), 1e-3);
  EXPECT_NEAR(dut.final_value, -15.0, 1e-3);
}

TEST(StepResponseTest, NeverReachingGivesNotANumber) {
  std::vector<double> t;
  std::vector<double> y;
  first_order(5.0, 0.5, 10.0, t, y);  // heads for 5, asked about 15
  const StepResponse dut = step_response(t, y, 15.0, 5.0);
  EXPECT_TRUE(std::isnan(dut.rise_time_s));
  EXPECT_TRUE(std::isnan(dut.settling_time_s));
  EXPECT_NEAR(dut.steady_state_error, -10.0, 1e-3);
}

// A run laid down by hand: the robot moves along a path given as a function of time.
template <typename Path>
CaseRun synthetic_run(const Segment& segment, Path path, double seconds) {
  CaseRun run;
  run.info.period_s = 0.015;
  run.sequence = {segment};
  const int n = static_cast<int>(seconds / 0.015);
  for (int k = 0; k <= n; ++k) {
    TickRecord r;
    r.t_s = k * 0.015;
    r.odometry = path(r.t_s);
    link::TruthSample truth;
    truth.X_WB = r.odometry;
    r.truth = truth;
    run.ticks.push_back(r);
  }
  run.spans.push_back({0, 0, 1, run.ticks.size() - 1, false});
  return run;
}

TEST(TrajectoryMetricsTest, StraightLineWithAKnownSlantGivesItsDrift) {
  Scenario s;
  s.metrics.drift = DriftSpec{2.5};
  Segment forward;
  forward.command = CommandKind::kWheelSpeeds;
  forward.values = {0.0, 10.0, -10.0};  // -x in the body frame
  // Travels along -x, drifting 0.06 m to the left (-y side is the right of -x... left of -x is -y).
  const CaseRun run = synthetic_run(
      forward, [](double t) { return Pose2{-0.5 * t, -0.02 * t, 0.0}; }, 6.0);
  const Metrics m = compute_metrics(s, run);
  EXPECT_NEAR(m.get("drift.direction_deg"), 180.0, 1e-9);
  // At 2.5 m along (t = 5 s): y = -0.1; left of the direction (-1, 0) is (0, -1): lateral +0.1.
  EXPECT_NEAR(m.get("drift.true.lateral_m"), 0.1, 0.002);
  EXPECT_NEAR(m.get("drift.odometry.lateral_m"), 0.1, 0.002);
}

TEST(TrajectoryMetricsTest, DirectionOfALineAt66Degrees) {
  Scenario s;
  s.metrics.direction = DirectionSpec{4.0};
  Segment diagonal;
  diagonal.command = CommandKind::kWorldTwist;
  diagonal.values = {std::cos(65.0 * std::numbers::pi / 180.0), std::sin(65.0 * std::numbers::pi / 180.0), 0.0};
  const double a = 66.0 * std::numbers::pi / 180.0;
  const CaseRun run = synthetic_run(
      diagonal, [a](double t) { return Pose2{t * std::cos(a), t * std::sin(a), 0.0}; }, 12.0);
  const Metrics m = compute_metrics(s, run);
  EXPECT_NEAR(m.get("direction.true.direction_deg"), 66.0, 1e-6);
  EXPECT_NEAR(m.get("direction.true.angle_error_deg"), 1.0, 1e-6);
  // At x = 4 m: y = 4 tan 66 = 8.98 m; drift from the 65 deg line: 4 (tan 66 - tan 65) = 0.406 m.
  EXPECT_NEAR(m.get("direction.true.y_m"), 4.0 * std::tan(a), 0.02);
  EXPECT_NEAR(m.get("direction.true.drift_m"),
              m.get("direction.true.x_m") * (std::tan(a) - std::tan(65.0 * std::numbers::pi / 180.0)),
              1e-9);
}

TEST(TrajectoryMetricsTest, ClosedCircleHasNoCycleError) {
  Scenario s;
  s.metrics.cycle_error = true;
  Segment loop;
  loop.command = CommandKind::kBodyTwist;
  const double period = 6.0;
  CaseRun run = synthetic_run(
      loop,
      [period](double t) {
        const double a = 2.0 * std::numbers::pi * t / period;
        return Pose2{std::sin(a), 1.0 - std::cos(a), a};
      },
      period);
  const Metrics m = compute_metrics(s, run);
  // 6 s / 15 ms = 400 ticks: the last sample is exactly one turn, back at the start.
  EXPECT_NEAR(m.get("cycle_error.true.mean_cm"), 0.0, 1e-6);
  // Stop half way round: the end is 2 m from the start.
  run.spans.back().last = run.ticks.size() / 2;
  EXPECT_NEAR(compute_metrics(s, run).get("cycle_error.true.mean_cm"), 200.0, 1e-6);
}

// The same names in the same order, every value the same bits (NaN included), the same series
// and reasons.
void expect_identical(const Metrics& a, const Metrics& b) {
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    EXPECT_EQ(a.values[k].first, b.values[k].first);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.values[k].second),
              std::bit_cast<std::uint64_t>(b.values[k].second))
        << a.values[k].first << ": " << a.values[k].second << " vs " << b.values[k].second;
  }
  EXPECT_EQ(a.series, b.series);
  EXPECT_EQ(a.reasons, b.reasons);
}

// One hour of robot time at T = 15 ms (240 000 ticks) with every metric family on: 600 cycles of
// a leg forward and back (2.1 s = 140 ticks at 0.5 m/s) each with a pause (0.9 s = 60 ticks),
// battery and rolling resistance drawn from the seed.
Scenario hour_long() {
  Scenario s;
  s.name = "hour";
  s.cycles = 600;
  s.variation.battery_sd_v = 0.1;
  s.variation.rolling_resistance_sd = 0.04;
  s.metrics.step_response = StepResponseSpec{2, 5.0};
  s.metrics.cycle_error = true;
  s.metrics.drift = DriftSpec{0.5};
  s.metrics.direction = DirectionSpec{0.5};
  s.metrics.speed_limits = true;
  Segment forward;
  forward.name = "forward";
  forward.command = CommandKind::kBodyTwist;
  forward.values = {0.5, 0.0, 0.0};
  forward.until.value = 2.1;
  Segment back = forward;
  back.name = "back";
  back.values = {-0.5, 0.0, 0.0};
  Segment pause;
  pause.name = "pause";
  pause.until.value = 0.9;
  s.sequence = {forward, pause, back, pause};
  return s;
}

ScenarioResult run_on_sim(const Scenario& s, bool keep_ticks) {
  ScenarioOptions options;
  options.keep_ticks = keep_ticks;
  return run_scenario(
      s,
      [](const Case&, std::uint64_t seed) {
        plant::RobotConfig c;
        c.sim.seed = seed;
        return std::unique_ptr<link::RobotLink>(new link::SimLink(c));
      },
      4, options);
}

TEST(MetricsAccumulatorTest, AnHourLongRunThatKeepsNoTicksGivesTheKeptRunsMetricsBitForBit) {
  const Scenario s = hour_long();
  const ScenarioResult kept = run_on_sim(s, true);
  const ScenarioResult streamed = run_on_sim(s, false);
  ASSERT_TRUE(kept.complete());
  ASSERT_TRUE(streamed.complete());
  const CaseRun& a = kept.cases[0].run;
  const CaseRun& b = streamed.cases[0].run;
  EXPECT_EQ(a.ticks.size(), 240001u);  // 3600 s / 15 ms, and the tick before the first segment
  EXPECT_EQ(a.tick_count, a.ticks.size());
  EXPECT_TRUE(b.ticks.empty());
  EXPECT_EQ(b.tick_count, a.tick_count);
  ASSERT_EQ(b.spans.size(), a.spans.size());
  EXPECT_EQ(b.spans.back().last, a.spans.back().last);
  expect_identical(kept.cases[0].metrics, streamed.cases[0].metrics);
  // The kept run replayed afterwards gives the numbers the run took as it went.
  expect_identical(compute_metrics(s, a), kept.cases[0].metrics);
  // Every family measured something.
  for (const char* name : {"step.true.rise_time_s", "cycle_error.true.mean_cm", "drift.true.lateral_m",
                           "direction.true.direction_deg", "limits.odometry.linear_accel_mps2",
                           "energy_j"}) {
    EXPECT_TRUE(std::isfinite(streamed.cases[0].metrics.get(name))) << name;
  }
  EXPECT_EQ(streamed.cases[0].metrics.series.front().second.size(), 600u);
}

// A tick of a run laid down by hand, with the firmware's running counts of clamped and rejected
// commands.
TickRecord tick_with_counts(int k, std::uint16_t clamped, std::uint16_t rejected) {
  TickRecord r;
  r.tick = k;
  r.t_s = k * 0.015;
  r.telemetry.commands_clamped = clamped;
  r.telemetry.commands_rejected = rejected;
  return r;
}

TEST(MetricsAccumulatorTest, FirmwareCountsAreTheRunsOwnAcrossAWrapOfTheir16Bits) {
  Scenario s;
  link::RobotInfo info;
  MetricsAccumulator dut(s, info, {Segment{}});
  dut.add(tick_with_counts(0, 65530, 7));  // counts from before the run are not the run's
  dut.begin_span(0, 0);
  dut.add(tick_with_counts(1, 65534, 7));
  dut.add(tick_with_counts(2, 3, 9));  // wrapped: 65534 -> 65535, 0, 1, 2, 3
  dut.end_span(false);
  const Metrics m = dut.finish(CaseRun{});
  EXPECT_EQ(m.get("firmware.commands_clamped"), 9.0);  // 4 + 5
  EXPECT_EQ(m.get("firmware.commands_rejected"), 2.0);
}

TEST(MetricsAccumulatorTest, ARunWithNoTicksHasEveryMeasureMissingWithAReason) {
  Scenario s = hour_long();
  link::RobotInfo info;
  info.simulated = true;
  const MetricsAccumulator dut(s, info, s.sequence);
  CaseRun lost;
  lost.complete = false;
  lost.incomplete_reason = "no telemetry from the robot before the first segment";
  const Metrics m = dut.finish(lost);
  const std::vector<std::string> counts = {"link.telemetry_stale", "link.telemetry_gaps",
                                           "health.watchdog_s", "health.unresponsive_wheel_s",
                                           "segments_timed_out"};
  const std::vector<std::string> settings = {"step.settle_band_pct", "drift.at_distance_m"};
  int missing = 0;
  for (const auto& [name, value] : m.values) {
    if (std::find(counts.begin(), counts.end(), name) != counts.end()) {
      EXPECT_EQ(value, 0.0) << name;
    } else if (std::find(settings.begin(), settings.end(), name) == settings.end()) {
      EXPECT_TRUE(std::isnan(value)) << name;
      EXPECT_EQ(m.reason(name),
                "the run has no ticks (no telemetry from the robot before the first segment)")
          << name;
      ++missing;
    }
  }
  EXPECT_GT(missing, 40);  // every family, odometry and truth (regression guard: observed 53)
  EXPECT_TRUE(m.series.empty());
}

TEST(TrajectoryMetricsTest, ADriftNeverReachedIsNotANumberAndSaysWhy) {
  Scenario s;
  s.metrics.drift = DriftSpec{2.5};
  Segment forward;
  forward.command = CommandKind::kBodyTwist;
  forward.values = {0.5, 0.0, 0.0};
  const CaseRun run = synthetic_run(
      forward, [](double t) { return Pose2{0.5 * t, 0.0, 0.0}; }, 4.0);  // 2 m of the 2.5
  const Metrics m = compute_metrics(s, run);
  for (const char* name : {"drift.true.lateral_m", "drift.true.heading_change_deg", "drift.true.time_s",
                           "drift.odometry.lateral_m"}) {
    EXPECT_TRUE(std::isnan(m.get(name))) << name;
    EXPECT_EQ(m.reason(name), "the robot never went 2.5 m along the direction of travel") << name;
  }
  EXPECT_EQ(m.get("drift.direction_deg"), 0.0);
  EXPECT_EQ(m.reason("drift.direction_deg"), "");
}

TEST(MetricsAccumulatorTest, ASpeedWindowReachesBackBeforeTheSegmentsFirstTick) {
  // The robot moves 1 cm a tick from the start (even in the stop segment): the speed at the moving
  // segment's first tick is taken over the five ticks before it, not over the one tick it has.
  Scenario s;
  s.metrics.speed_limits = true;
  Segment stop;
  Segment move;
  move.command = CommandKind::kBodyTwist;
  move.values = {1.0, 0.0, 0.0};
  CaseRun run;
  run.info.period_s = 0.015;
  run.sequence = {stop, move};
  for (int k = 0; k <= 30; ++k) {
    TickRecord r;
    r.tick = k;
    r.t_s = k * 0.015;
    r.odometry = {0.01 * k, 0.0, 0.0};
    run.ticks.push_back(r);
  }
  run.spans = {{0, 0, 1, 10, false}, {0, 1, 11, 30, false}};
  const Metrics m = compute_metrics(s, run);
  // 0.01 m per 0.015 s at every tick of the segment: 0.6667 m/s, reached at its first tick, which is
  // 0.015 s after the command.
  EXPECT_NEAR(m.get("limits.odometry.linear_speed_mps"), 0.01 / 0.015, kExactTol);
  // 0.9 v_top / t_90 (docs/metrics.md), t_90 = 0.015 s.
  EXPECT_NEAR(m.get("limits.odometry.linear_accel_mps2"), 0.9 * (0.01 / 0.015) / 0.015, 1e-9);
}

TEST(MetricsTest, AbsentNameIsNotANumber) {
  Metrics m;
  m.set("a", 1.0);
  EXPECT_EQ(m.get("a"), 1.0);
  EXPECT_TRUE(std::isnan(m.get("b")));
}

// Found by a user: driving into a wall, the odometry said 1.04 m and the distance segment
// "completed" while the robot stood at 0.43 m, and nothing in the metrics said so.
TEST(MetricsAccumulatorTest, AWallInTheWayShowsAsTimeAndImpulseOfContact) {
  Scenario s;
  s.name = "wall";
  Segment drive;
  drive.command = CommandKind::kBodyTwist;
  drive.values = {0.5, 0.0, 0.0};
  drive.until.kind = EndKind::kDistance;
  drive.until.value = 1.0;
  s.sequence = {drive};
  const auto run_with = [&s](bool wall) {
    plant::RobotConfig robot;
    if (wall) {
      // The wall's face at 0.43 + 0.16 (the chassis circle) + 0.01 (Box2D's polygon skin) = 0.60.
      robot.arena.boxes.push_back({0.43 + 0.16 + 0.01 + 0.05, 0.0, 0.05, 1.0, 0.0});
    }
    return run_scenario(s, [robot](const Case&, std::uint64_t seed) {
      plant::RobotConfig c = robot;
      c.sim.seed = seed;
      return std::unique_ptr<link::RobotLink>(new link::SimLink(c));
    }, 1);
  };
  const ScenarioResult open = run_with(false);
  EXPECT_EQ(open.cases[0].metrics.get("contact.time_s"), 0.0);
  EXPECT_EQ(open.cases[0].metrics.get("contact.impulse_n_s"), 0.0);
  const ScenarioResult blocked = run_with(true);
  const Metrics& m = blocked.cases[0].metrics;
  const TickRecord& last = blocked.cases[0].run.ticks.back();
  EXPECT_NEAR(last.truth->X_WB.x, 0.43, 0.005);    // stopped at the wall...
  EXPECT_GT(last.odometry.x, 0.9);                  // ...while the odometry ran on to 1.0 m
  EXPECT_GT(m.get("contact.time_s"), 0.5);  // regression guard: observed 1.77 s (2026-12-16)
  EXPECT_TRUE(last.truth->contact);
  EXPECT_GT(m.get("contact.impulse_n_s"), 0.1);  // regression guard: observed 16.5 N s, a floor
}

// Generated bytes for metrics_of_soup: a run of up to 600 ticks, a seed each.
class SeededBytes {
 public:
  explicit SeededBytes(std::uint64_t seed) : rng_(make_rng(seed, RandomStream::kRun)) {
    length_ = 1 + rng_() % 2400;
  }
  [[nodiscard]] bool done() const { return used_ >= length_; }
  std::uint8_t u8() {
    ++used_;
    return static_cast<std::uint8_t>(rng_() >> 56);
  }

 private:
  std::mt19937_64 rng_;
  std::uint64_t length_ = 0;
  std::uint64_t used_ = 0;
};

TEST(MetricsAccumulatorTest, AnyTickSequenceGivesNumbersOrNanWithReasons) {
  // 0, 1, 2 or many ticks, times that go back, NaN and infinite values, spans begun anywhere.
  int with_nan = 0;
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    SeededBytes in(seed);
    const Metrics m = omni::testing::metrics_of_soup(in, 600);
    ASSERT_EQ(omni::testing::first_unreasoned(m), "") << "seed " << seed;
    with_nan += std::any_of(m.values.begin(), m.values.end(),
                            [](const auto& v) { return std::isnan(v.second); })
                    ? 1
                    : 0;
  }
  EXPECT_GT(with_nan, 100);  // the generator does reach the awkward values
}

TEST(MetricsAccumulatorTest, AnInfiniteValueIsKeptAsNanWithItsReason) {
  Metrics m;
  m.set("a", INFINITY);
  m.set("b", -INFINITY, "never happens");
  m.set("c", 2.5);
  EXPECT_TRUE(std::isnan(m.get("a")));
  EXPECT_NE(m.reason("a").find("not finite"), std::string::npos);
  EXPECT_NE(m.reason("b").find("not finite"), std::string::npos);
  EXPECT_EQ(m.get("c"), 2.5);
  EXPECT_EQ(m.reason("c"), "");
}

}  // namespace
}  // namespace omni::bench
