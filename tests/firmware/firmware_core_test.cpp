#include "omni/firmware/firmware_core.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>

#include <vector>

#include <gtest/gtest.h>

#include "omni/core/kinematics.hpp"

#include "../support/constants.hpp"
#include "core_fixtures.hpp"

namespace omni::firmware {
namespace {

using omni::testing::kExactTol;

// A HAL with a hand-driven clock and counters, recording the last PWM.
struct FakeHal {
  int32_t counts[3] = {0, 0, 0};
  int16_t pwm[3] = {0, 0, 0};
  uint32_t now_us = 0;
  double battery = 12.0;
  int writes = 0;
  void read_counts(int32_t out[3]) {
    for (int i = 0; i < 3; ++i) {
      out[i] = counts[i];
    }
  }
  void write_pwm(const int16_t in[3]) {
    for (int i = 0; i < 3; ++i) {
      pwm[i] = in[i];
    }
    ++writes;
  }
  uint32_t micros() { return now_us; }
  double battery_v() { return battery; }
};

using Core = FirmwareCore<double, FakeHal>;

Command<double> command(Mode mode, double a, double b, double c, uint32_t sequence = 1) {
  return make_command(mode, a, b, c, sequence);
}

// Advances the fake clock by one period and ticks.
void tick(Core& dut, FakeHal& hal) {
  hal.now_us += dut.period_us();
  dut.tick();
}

TEST(FirmwareCoreTest, StartsStoppedWithZeroPwm) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  tick(dut, hal);
  EXPECT_EQ(dut.telemetry().mode, Mode::kStop);
  EXPECT_EQ(hal.pwm[0], 0);
  EXPECT_EQ(dut.telemetry().sequence, 1u);
  EXPECT_EQ(dut.period_us(), 15000u);  // period_s 0.015 s
}

TEST(FirmwareCoreTest, WheelSpeedModeRunsThePiOnMeasuredCounts) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  ASSERT_EQ(dut.on_command(command(Mode::kWheelSpeeds, 15.0, 0.0, -15.0)),
            CommandStatus::kAccepted);
  // No counts yet: e = 15, u1 = 0.1 * 15 + 0.3 * 15 = 6 PWM; wheel 2 has a zero setpoint: cut to 0.
  tick(dut, hal);
  EXPECT_EQ(hal.pwm[0], 6);
  EXPECT_EQ(hal.pwm[1], 0);
  EXPECT_EQ(hal.pwm[2], -6);
  // 13 counts in the next period: 13 * 2 pi / (550 * 0.015) = 9.9008 rad/s measured.
  hal.counts[0] = 13;
  tick(dut, hal);
  const double measured = 13.0 * 2.0 * std::numbers::pi / (550.0 * 0.015);
  EXPECT_NEAR(dut.telemetry().measured_rad_s[0], measured, kExactTol);
  // u2 = 6 + 0.1 (e2 - 15) + 0.3 e2 with e2 = 15 - 9.9008 = 5.0992: 6 - 0.990 + 1.530 = 6.54 -> 7.
  EXPECT_EQ(hal.pwm[0], 7);
  EXPECT_EQ(dut.telemetry().setpoint_rad_s[0], 15.0);
  EXPECT_EQ(dut.telemetry().counts[0], 13);
}

TEST(FirmwareCoreTest, BodyTwistGoesThroughTheMatrix) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  (void)dut.on_command(command(Mode::kBodyTwist, 0.5, 0.0, 0.0));
  tick(dut, hal);
  // Section 4.2: (0.5, 0, 0) -> (0, -8.4904, 8.4904) rad/s.
  EXPECT_NEAR(dut.telemetry().setpoint_rad_s[0], 0.0, kExactTol);
  EXPECT_NEAR(dut.telemetry().setpoint_rad_s[1], -8.490445, 1e-6);
  EXPECT_NEAR(dut.telemetry().setpoint_rad_s[2], 8.490445, 1e-6);
}

TEST(FirmwareCoreTest, RawPwmIsOpenLoopAndClamped) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  EXPECT_EQ(dut.on_command(command(Mode::kRawPwm, 255.0, -100.4, 400.0)),
            CommandStatus::kAccepted);
  tick(dut, hal);
  EXPECT_EQ(hal.pwm[0], 255);
  EXPECT_EQ(hal.pwm[1], -100);
  EXPECT_EQ(hal.pwm[2], 255);  // clamped to pwm_limit
  EXPECT_EQ(dut.telemetry().commands_clamped, 1u);
  tick(dut, hal);
  EXPECT_EQ(dut.telemetry().commands_clamped, 1u);  // counted once per command
}

TEST(FirmwareCoreTest, AbsurdSetpointsAreScaledBackTogether) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  (void)dut.on_command(command(Mode::kWheelSpeeds, 60.0, -30.0, 0.0));
  tick(dut, hal);
  // max_wheel_speed 30: scaled by 0.5, keeping the ratio.
  EXPECT_NEAR(dut.telemetry().setpoint_rad_s[0], 30.0, kExactTol);
  EXPECT_NEAR(dut.telemetry().setpoint_rad_s[1], -15.0, kExactTol);
  EXPECT_EQ(dut.telemetry().commands_clamped, 1u);
}

TEST(FirmwareCoreTest, NonFiniteOrUnknownCommandsAreRejectedAndTheLastHolds) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  (void)dut.on_command(command(Mode::kRawPwm, 50.0, 50.0, 50.0, 7));
  EXPECT_EQ(dut.on_command(command(Mode::kRawPwm, std::numeric_limits<double>::quiet_NaN(), 0,
                                   0, 8)),
            CommandStatus::kRejected);
  Command<double> bad = command(Mode::kRawPwm, 0, 0, 0, 9);
  bad.mode = static_cast<Mode>(42);
  EXPECT_EQ(dut.on_command(bad), CommandStatus::kRejected);
  tick(dut, hal);
  EXPECT_EQ(hal.pwm[0], 50);
  EXPECT_EQ(dut.telemetry().command_sequence, 7u);
  EXPECT_EQ(dut.telemetry().commands_rejected, 2u);
}

TEST(FirmwareCoreTest, WatchdogCutsThePwmAfterTheTimeoutAndANewCommandClearsIt) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);  // timeout 0.5 s
  (void)dut.on_command(command(Mode::kRawPwm, 100.0, 100.0, 100.0));
  for (int k = 0; k < 33; ++k) {  // 33 * 15 ms = 495 ms: still in time
    tick(dut, hal);
  }
  EXPECT_FALSE(dut.telemetry().watchdog_tripped);
  EXPECT_EQ(hal.pwm[0], 100);
  tick(dut, hal);  // 510 ms
  EXPECT_TRUE(dut.telemetry().watchdog_tripped);
  EXPECT_EQ(hal.pwm[0], 0);
  (void)dut.on_command(command(Mode::kRawPwm, 80.0, 80.0, 80.0, 2));
  tick(dut, hal);
  EXPECT_FALSE(dut.telemetry().watchdog_tripped);
  EXPECT_EQ(hal.pwm[0], 80);
}

TEST(FirmwareCoreTest, WatchdogSurvivesClockWrap) {
  FakeHal hal;
  hal.now_us = 0xFFFFFFFFu - 100000u;  // 0.1 s before the 32-bit clock wraps
  Core dut(testing::paper_config(), hal);
  (void)dut.on_command(command(Mode::kRawPwm, 100.0, 100.0, 100.0));
  for (int k = 0; k < 20; ++k) {  // 0.3 s, across the wrap
    tick(dut, hal);
  }
  EXPECT_FALSE(dut.telemetry().watchdog_tripped);
  for (int k = 0; k < 20; ++k) {
    tick(dut, hal);
  }
  EXPECT_TRUE(dut.telemetry().watchdog_tripped);
}

TEST(FirmwareCoreTest, ZeroTimeoutDisablesTheWatchdog) {
  FakeHal hal;
  Core::Config c = testing::paper_config();
  c.command_timeout_s = 0.0;
  Core dut(c, hal);
  (void)dut.on_command(command(Mode::kRawPwm, 100.0, 100.0, 100.0));
  for (int k = 0; k < 1000; ++k) {
    tick(dut, hal);
  }
  EXPECT_FALSE(dut.telemetry().watchdog_tripped);
  EXPECT_EQ(hal.pwm[2], 100);
}

TEST(FirmwareCoreTest, PollTicksOncePerPeriod) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  int ticks = 0;
  for (uint32_t t = 0; t <= 150000; t += 500) {  // a 2 kHz loop() for 150 ms
    hal.now_us = t;
    ticks += dut.poll() ? 1 : 0;
  }
  EXPECT_EQ(ticks, 11);  // at 0, 15, ..., 150 ms
}

TEST(FirmwareCoreTest, ALoopHeldUpTicksOnceAndKeepsThePeriodAfter) {
  // The sketch planning a figure-eight held its loop up 343 ms; the missed ticks then ran one after
  // another as fast as the loop came round, each 11 ms after the last where the speeds take 15.
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  hal.now_us = 0;
  ASSERT_TRUE(dut.poll());
  hal.now_us = 343000;  // held up
  EXPECT_TRUE(dut.poll());
  std::vector<uint32_t> at;
  for (uint32_t t = 343000; t <= 343000 + 60000; t += 500) {
    hal.now_us = t;
    if (dut.poll()) {
      at.push_back(t);
    }
  }
  // Then a tick every 15 ms from the late one, none in between.
  EXPECT_EQ(at, (std::vector<uint32_t>{358000, 373000, 388000, 403000}));
}

TEST(FirmwareCoreTest, SetGainsRefusesBadGains) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  EXPECT_TRUE(dut.set_gains(0.2, 0.4));
  EXPECT_EQ(dut.config().ki, 0.4);
  EXPECT_FALSE(dut.set_gains(-1.0, 0.4));
  EXPECT_FALSE(dut.set_gains(0.1, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(dut.config().kp, 0.2);
}

TEST(FirmwareCoreTest, CheckRefusesEachBadField) {
  struct Case {
    void (*spoil)(Core::Config&);
    FirmwareConfigError error;
    const char* field;
  };
  const Case cases[] = {
      {[](Core::Config& c) { c.period_s = 0.0; }, FirmwareConfigError::kPeriod, "firmware.period_s"},
      {[](Core::Config& c) { c.kp = -1.0; }, FirmwareConfigError::kKp, "firmware.kp"},
      {[](Core::Config& c) { c.ki = std::nan(""); }, FirmwareConfigError::kKi, "firmware.ki"},
      {[](Core::Config& c) { c.pwm_limit = 0; }, FirmwareConfigError::kPwmLimit,
       "firmware.pwm_limit"},
      {[](Core::Config& c) { c.counts_per_rev = 0.5; }, FirmwareConfigError::kCountsPerRev,
       "firmware.counts_per_rev"},
      {[](Core::Config& c) { c.command_timeout_s = -1.0; }, FirmwareConfigError::kCommandTimeout,
       "firmware.command_timeout_s"},
      {[](Core::Config& c) { c.max_wheel_speed_rad_s = 0.0; }, FirmwareConfigError::kMaxWheelSpeed,
       "firmware.max_wheel_speed_rad_s"},
      {[](Core::Config& c) { c.twist_map.m[1][2] = INFINITY; }, FirmwareConfigError::kTwistMap,
       "firmware.twist_map"},
  };
  EXPECT_EQ(Core::check(testing::paper_config()), FirmwareConfigError::kNone);
  for (const Case& k : cases) {
    Core::Config c = testing::paper_config();
    k.spoil(c);
    EXPECT_EQ(Core::check(c), k.error) << k.field;
    EXPECT_STREQ(rule_of(Core::check(c)).field, k.field);
  }
}

// Each rule's numbers are the range check() enforces: its bounds are accepted (unless open) and the
// next double beyond either is refused. set_period and set_gains keep the same rules.
TEST(FirmwareCoreTest, EachRuleStatesTheRangeThatCheckEnforces) {
  struct Case {
    FieldRule rule;
    FirmwareConfigError error;
    void (*set)(Core::Config&, double);
  };
  const Case cases[] = {
      {kPeriodRule, FirmwareConfigError::kPeriod, [](Core::Config& c, double v) { c.period_s = v; }},
      {kKpRule, FirmwareConfigError::kKp, [](Core::Config& c, double v) { c.kp = v; }},
      {kKiRule, FirmwareConfigError::kKi, [](Core::Config& c, double v) { c.ki = v; }},
      {kCountsPerRevRule, FirmwareConfigError::kCountsPerRev,
       [](Core::Config& c, double v) { c.counts_per_rev = v; }},
      {kCommandTimeoutRule, FirmwareConfigError::kCommandTimeout,
       [](Core::Config& c, double v) { c.command_timeout_s = v; }},
      {kMaxWheelSpeedRule, FirmwareConfigError::kMaxWheelSpeed,
       [](Core::Config& c, double v) { c.max_wheel_speed_rad_s = v; }},
      {kKickRechargeRule, FirmwareConfigError::kKickRecharge,
       [](Core::Config& c, double v) { c.kick_recharge_s = v; }},
  };
  const auto check_with = [](const Case& k, double v) {
    Core::Config c = testing::paper_config();
    k.set(c, v);
    return Core::check(c);
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.rule.field);
    EXPECT_EQ(rule_of(k.error).field, k.rule.field);
    EXPECT_EQ(check_with(k, k.rule.lo),
              k.rule.lo_open ? k.error : FirmwareConfigError::kNone);
    EXPECT_EQ(check_with(k, std::nextafter(k.rule.lo, -INFINITY)), k.error);
    EXPECT_EQ(check_with(k, k.rule.hi), FirmwareConfigError::kNone);
    EXPECT_EQ(check_with(k, std::nextafter(k.rule.hi, INFINITY)), k.error);
  }
  Core::Config c = testing::paper_config();
  c.pwm_limit = static_cast<int16_t>(kPwmLimitRule.lo);
  EXPECT_EQ(Core::check(c), FirmwareConfigError::kNone);
  c.pwm_limit = static_cast<int16_t>(kPwmLimitRule.lo - 1.0);
  EXPECT_EQ(Core::check(c), FirmwareConfigError::kPwmLimit);
  EXPECT_EQ(kPwmLimitRule.hi, 32767.0);  // the largest int16_t: FirmwareConfig cannot hold more

  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  EXPECT_TRUE(dut.set_period(kPeriodRule.hi));
  EXPECT_FALSE(dut.set_period(std::nextafter(kPeriodRule.hi, INFINITY)));
  EXPECT_TRUE(dut.set_gains(kKpRule.hi, kKiRule.hi));
  EXPECT_FALSE(dut.set_gains(kKpRule.hi, std::nextafter(kKiRule.hi, INFINITY)));
}

// A command with a kick request fires the kicker at the next tick (charged from the start), then no
// more until kick_recharge_s has passed, however many requests come; telemetry says which.
TEST(FirmwareCoreTest, AKickFiresWhenChargedAndTheRechargeTimeLimitsTheRate) {
  FakeHal hal;
  Core::Config config = testing::paper_config();
  config.kick_recharge_s = 0.1;  // 100 ms: 6.67 periods of 15 ms
  Core dut(config, hal);
  tick(dut, hal);
  EXPECT_EQ(dut.telemetry().kicker, KickerState::kReady);
  EXPECT_EQ(dut.telemetry().kicks, 0u);
  Command<double> kick = command(Mode::kStop, 0.0, 0.0, 0.0, 2);
  kick.kick = true;
  ASSERT_EQ(dut.on_command(kick), CommandStatus::kAccepted);
  tick(dut, hal);  // t = 30 ms: fires
  EXPECT_EQ(dut.telemetry().kicks, 1u);
  EXPECT_EQ(dut.telemetry().kicker, KickerState::kCharging);
  std::vector<uint32_t> fired_at_us;
  uint16_t kicks = dut.telemetry().kicks;
  for (int k = 0; k < 30; ++k) {  // the request holds (resent every tick), to t = 480 ms
    kick.sequence = 3 + static_cast<uint32_t>(k);
    (void)dut.on_command(kick);
    tick(dut, hal);
    if (dut.telemetry().kicks != kicks) {
      fired_at_us.push_back(hal.now_us);
      kicks = dut.telemetry().kicks;
    }
  }
  // The first tick 100 ms or more after 30 ms is at 135 ms (30 + 7 x 15), then 240, 345, 450.
  EXPECT_EQ(fired_at_us, (std::vector<uint32_t>{135000u, 240000u, 345000u, 450000u}));
  EXPECT_EQ(dut.telemetry().kicks, 5u);
  (void)dut.on_command(command(Mode::kStop, 0.0, 0.0, 0.0, 99));  // no request: it charges and waits
  for (int k = 0; k < 10; ++k) {
    tick(dut, hal);
  }
  EXPECT_EQ(dut.telemetry().kicks, 5u);
  EXPECT_EQ(dut.telemetry().kicker, KickerState::kReady);
}

TEST(FirmwareCoreTest, AKickRequestIsIgnoredWithoutAKickerOrOnceTheWatchdogTripped) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);  // kick_recharge_s 0: no kicker
  Command<double> kick = command(Mode::kBodyTwist, 0.1, 0.0, 0.0);
  kick.kick = true;
  (void)dut.on_command(kick);
  for (int k = 0; k < 5; ++k) {
    tick(dut, hal);
  }
  EXPECT_EQ(dut.telemetry().kicker, KickerState::kNone);
  EXPECT_EQ(dut.telemetry().kicks, 0u);

  FakeHal hal2;
  Core::Config config = testing::paper_config();
  config.kick_recharge_s = 0.1;
  Core fitted(config, hal2);
  (void)fitted.on_command(command(Mode::kStop, 0.0, 0.0, 0.0));
  for (int k = 0; k < 34; ++k) {  // 510 ms without a command: the watchdog (0.5 s) trips
    tick(fitted, hal2);
  }
  ASSERT_TRUE(fitted.telemetry().watchdog_tripped);
  Command<double> late = kick;
  late.sequence = 7;
  (void)fitted.on_command(late);  // clears the watchdog: this one fires
  tick(fitted, hal2);
  EXPECT_EQ(fitted.telemetry().kicks, 1u);
  for (int k = 0; k < 50; ++k) {  // the request holds, no command comes: the watchdog trips again
    tick(fitted, hal2);
  }
  EXPECT_TRUE(fitted.telemetry().watchdog_tripped);
  // Fired 15 ms after the command, then every 7 ticks (105 ms): 120, 225, 330, 435 ms; the
  // watchdog trips at 510 ms (0.5 s, 34 ticks), before 540.
  EXPECT_EQ(fitted.telemetry().kicks, 5u);
}

TEST(FirmwareCoreTest, ANewPeriodTakesEffectAndAnAbsurdOneIsRefused) {
  FakeHal hal;
  Core dut(testing::paper_config(), hal);
  EXPECT_EQ(dut.period_us(), 15000u);  // period_s 0.015 s
  EXPECT_FALSE(dut.set_period(0.0));
  EXPECT_FALSE(dut.set_period(2.0));
  EXPECT_FALSE(dut.set_period(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(dut.period_us(), 15000u);
  hal.counts[0] = 100;  // counts before the change are not taken as motion in the new period
  ASSERT_TRUE(dut.set_period(0.030));
  EXPECT_EQ(dut.period_us(), 30000u);
  EXPECT_DOUBLE_EQ(dut.config().period_s, 0.030);
  hal.counts[0] += 11;  // 11 counts of 550 in 30 ms: 2 pi / 50 / 0.03 = 4.189 rad/s
  tick(dut, hal);
  EXPECT_NEAR(dut.telemetry().measured_rad_s[0], 2.0 * 3.141592653589793 * 11.0 / 550.0 / 0.030, 1e-9);
}

}  // namespace
}  // namespace omni::firmware
