// The fault layer: each fault with the behaviour it must have (docs/reliability.md).

#include "omni/bench/fault_link.hpp"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "omni/bench/experiment.hpp"
#include "omni/link/sim_link.hpp"

#include "../support/sim_factory.hpp"

namespace omni::bench {
namespace {

using omni::testing::sim_factory;

Scenario forward(double seconds) {
  Scenario s;
  s.name = "forward";
  Segment drive;
  drive.command = CommandKind::kWheelSpeeds;
  drive.values = {0.0, 10.0, -10.0};
  drive.until.value = seconds;
  s.sequence = {drive};
  return s;
}

const TickRecord& last(const ScenarioResult& r) { return r.cases.front().run.ticks.back(); }

TEST(FaultLinkTest, DuplicatedAndReorderedTelemetryIsCountedNotDoubleCounted) {
  const Scenario clean = forward(3.0);
  Scenario faulty = clean;
  faulty.faults.duplicate_pct = 10;
  faulty.faults.reorder_pct = 10;
  const ScenarioResult a = run_scenario(clean, sim_factory(), 4);
  const ScenarioResult b = run_scenario(faulty, sim_factory(), 4);
  ASSERT_TRUE(b.complete());
  const Metrics& m = b.cases.front().metrics;
  // 201 ticks x 10 %: ~20 each expected; observed 18 and 15 (2026-12-16).
  EXPECT_GT(m.get("faults.telemetry_duplicated"), 5.0);
  EXPECT_GT(m.get("faults.telemetry_reordered"), 5.0);
  // Every duplicate, and the older of every reordered pair, is refused by its sequence number (one
  // may still be held back when the run ends).
  const double faults = m.get("faults.telemetry_duplicated") + m.get("faults.telemetry_reordered");
  EXPECT_LE(m.get("link.telemetry_stale"), faults);
  EXPECT_GE(m.get("link.telemetry_stale"), faults - 1);
  EXPECT_GT(m.get("link.telemetry_gaps"), 0.0);  // the older of a pair is never seen in order
  // The odometry takes absolute counts: nothing is counted twice. At every tick the bench kept, the
  // robot did exactly what it did without faults, and the estimate agrees to 0.1 mm (a skipped
  // tick's counts arrive with the next one and are integrated as one arc); a tick counted twice
  // would put it 9 mm off at this speed.
  std::size_t compared = 0;
  for (const TickRecord& rb : b.cases.front().run.ticks) {
    for (const TickRecord& ra : a.cases.front().run.ticks) {
      if (ra.telemetry.sequence == rb.telemetry.sequence) {
        EXPECT_EQ(ra.truth->X_WB.x, rb.truth->X_WB.x);
        EXPECT_NEAR(ra.odometry.x, rb.odometry.x, 1e-4);
        EXPECT_NEAR(ra.odometry.y, rb.odometry.y, 1e-4);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 150u);  // regression guard: observed 186 of 201 (2026-12-16), a floor
  EXPECT_EQ(a.cases.front().metrics.get("link.telemetry_stale"), 0.0);
}

TEST(FaultLinkTest, TheSameSeedGivesTheSameFaults) {
  Scenario s = forward(2.0);
  s.faults.command_loss_pct = 20;
  s.faults.telemetry_loss_pct = 20;
  s.faults.jitter_s = 0.03;
  const ScenarioResult a = run_scenario(s, sim_factory(), 9);
  const ScenarioResult b = run_scenario(s, sim_factory(), 9);
  const ScenarioResult c = run_scenario(s, sim_factory(), 10);
  EXPECT_EQ(a.cases.front().metrics.get("faults.commands_lost"),
            b.cases.front().metrics.get("faults.commands_lost"));
  EXPECT_EQ(last(a).truth->X_WB.y, last(b).truth->X_WB.y);
  EXPECT_NE(a.cases.front().metrics.get("faults.commands_lost"),
            c.cases.front().metrics.get("faults.commands_lost"));
  // 134 ticks x 20 % loss: ~27 expected; observed 27 (2026-12-16).
  EXPECT_GT(a.cases.front().metrics.get("link.telemetry_gaps"), 10.0);  // losses show as gaps
}

// Drives through FaultLink directly, to see what the robot did while the bench heard nothing.
struct Probe {
  std::unique_ptr<FaultLink> link;
  explicit Probe(const Faults& f, double timeout_s) {
    link = std::make_unique<FaultLink>(std::make_unique<link::SimLink>(plant::RobotConfig{}), f, 1,
                                       timeout_s);
  }
  link::LinkStatus tick(link::Telemetry& t) {
    (void)link->send(firmware::make_command(firmware::Mode::kWheelSpeeds, 0.0, 10.0, -10.0, ++seq));
    const link::LinkStatus status = link->next(last);
    t = last.telemetry;
    return status;
  }
  std::uint32_t seq = 0;
  link::TickSample last;  ///< the last tick delivered
};

TEST(FaultLinkTest, ACutShorterThanTheWatchdogLeavesTheLastCommandInForce) {
  Faults f;
  f.cut_at_s = 1.0;
  f.cut_s = 0.3;  // the firmware's watchdog is 0.5 s
  Probe p(f, 2.0);
  link::Telemetry t;
  double last_before_cut = 0;
  while (p.last.utime_us < 1'000'000) {
    ASSERT_EQ(p.tick(t), link::LinkStatus::kOk);
    last_before_cut = static_cast<double>(p.last.utime_us);
  }
  ASSERT_EQ(p.tick(t), link::LinkStatus::kOk);  // the first tick after the cut
  EXPECT_GE(static_cast<double>(p.last.utime_us) - last_before_cut, 0.3e6);
  EXPECT_FALSE(t.watchdog_tripped);
  EXPECT_NE(t.pwm[1], 0);                 // still driving on the last command
  // 0.051 x 20 / sqrt(3) = 0.589 m/s commanded; observed 0.549 (2026-12-16).
  EXPECT_GT(p.last.truth->twist_B.vx * -1.0, 0.4);  // "forward" is -x here
}

TEST(FaultLinkTest, ACutLongerThanTheWatchdogStopsTheRobot) {
  Faults f;
  f.cut_at_s = 1.0;
  f.cut_s = 1.5;
  Probe p(f, 3.0);  // a patient bench: the link timeout is longer than the cut
  link::Telemetry t;
  while (p.last.utime_us < 1'000'000) {
    ASSERT_EQ(p.tick(t), link::LinkStatus::kOk);
  }
  ASSERT_EQ(p.tick(t), link::LinkStatus::kOk);  // after the cut
  EXPECT_TRUE(t.watchdog_tripped);
  EXPECT_EQ(t.pwm[1], 0);
  EXPECT_EQ(t.pwm[2], 0);
  EXPECT_LT(std::hypot(p.last.truth->twist_B.vx, p.last.truth->twist_B.vy), 0.02);
  // The next command gets it going again.
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(p.tick(t), link::LinkStatus::kOk);
  }
  EXPECT_FALSE(t.watchdog_tripped);
  EXPECT_NE(t.pwm[1], 0);
}

TEST(FaultLinkTest, ACutLongerThanTheLinkTimeoutEndsTheRunIncomplete) {
  Scenario s = forward(5.0);
  s.faults.cut_at_s = 2.0;
  s.faults.cut_s = 2.0;
  const ScenarioResult r = run_scenario(s, sim_factory(), 1);
  ASSERT_EQ(r.cases.size(), 1u);
  EXPECT_FALSE(r.complete());
  EXPECT_EQ(r.cases.front().run.incomplete_reason, "the robot stopped sending telemetry");
  // What ran is there: two seconds of it, and its metrics.
  EXPECT_NEAR(last(r).t_s, 2.0, 0.05);
  EXPECT_TRUE(std::isfinite(r.cases.front().metrics.get("duration_s")));
}

TEST(FaultLinkTest, AFailedMotorOrEncoderShowsInTheMetrics) {
  const Scenario clean = forward(3.0);
  const ScenarioResult a = run_scenario(clean, sim_factory(), 2);
  EXPECT_LT(a.cases.front().metrics.get("health.unresponsive_wheel_s"), 0.1);

  Scenario motor = clean;
  motor.faults.motor_open = {2, 1.0};
  const ScenarioResult b = run_scenario(motor, sim_factory(), 2);
  ASSERT_TRUE(b.complete());
  // Wheel 2 dead from 1 s: its PI saturates against a wheel that only the others drag along.
  EXPECT_GT(std::abs(last(b).telemetry.pwm[1]), 250);  // pwm_limit 255: observed 255
  // regression guard: observed 2.01 rad (2026-12-16), a floor
  EXPECT_GT(std::abs(last(a).truth->X_WB.theta - last(b).truth->X_WB.theta), 0.5);  // it turns
  for (std::size_t k = 0; k < b.cases.front().run.ticks.size(); ++k) {
    const auto& truth = b.cases.front().run.ticks[k].truth;
    if (truth->time_us > 1'100'000) {
      EXPECT_EQ(truth->current_a[1], 0.0) << k;  // an open circuit carries no current
    }
  }

  Scenario encoder = clean;
  encoder.faults.encoder_stuck = {3, 1.0};
  const ScenarioResult c = run_scenario(encoder, sim_factory(), 2);
  ASSERT_TRUE(c.complete());
  const Metrics& m = c.cases.front().metrics;
  // At most the 2 s from the fault to the end; regression guard: observed 1.71 s and 17.7 rad/s.
  EXPECT_GT(m.get("health.unresponsive_wheel_s"), 1.0);  // full PWM, no counts
  EXPECT_EQ(last(c).telemetry.measured_rad_s[2], 0.0);
  EXPECT_GT(std::abs(last(c).truth->wheel_speed_rad_s[2]), 15.0);  // the wheel races on
}

TEST(FaultLinkTest, BatterySagLowersTheSupplyAndTheSpeed) {
  Scenario s;
  s.name = "sag";
  Segment full;
  full.command = CommandKind::kRawPwm;
  full.values = {0.0, 255.0, -255.0};
  full.until.value = 4.0;
  s.sequence = {full};
  const ScenarioResult a = run_scenario(s, sim_factory(), 1);
  s.faults.battery_sag_at_s = 2.0;
  s.faults.battery_sag_v_per_s = 2.0;
  s.faults.battery_min_v = 9.0;
  const ScenarioResult b = run_scenario(s, sim_factory(), 1);
  EXPECT_NEAR(last(a).telemetry.battery_v, 12.0, 0.1);
  EXPECT_NEAR(last(b).telemetry.battery_v, 9.0, 0.1);  // 12 - 2 V/s x 2 s = 8, floored at 9
  const double va = std::hypot(last(a).truth->twist_B.vx, last(a).truth->twist_B.vy);
  const double vb = std::hypot(last(b).truth->twist_B.vx, last(b).truth->twist_B.vy);
  // With friction the steady ratio is 0.372 / 0.514 = 0.724 (sim_robot_test's force balance);
  // observed 0.734 (2026-12-16): at 4 s it is still slowing from the sag that ended at 3.5 s.
  EXPECT_NEAR(vb / va, 9.0 / 12.0, 0.05);  // top speed follows the supply
}

}  // namespace
}  // namespace omni::bench
