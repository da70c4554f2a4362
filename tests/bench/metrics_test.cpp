#include "omni/bench/metrics.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "omni/bench/runner.hpp"

namespace omni::bench {
namespace {

constexpr double kDt = 0.001;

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

TEST(MetricsTest, AbsentNameIsNotANumber) {
  Metrics m;
  m.set("a", 1.0);
  EXPECT_EQ(m.get("a"), 1.0);
  EXPECT_TRUE(std::isnan(m.get("b")));
}

}  // namespace
}  // namespace omni::bench
