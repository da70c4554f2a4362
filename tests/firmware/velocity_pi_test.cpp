#include "omni/firmware/velocity_pi.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "../support/constants.hpp"

namespace omni::firmware {
namespace {

using omni::testing::kExactTol;
using Pi = VelocityPi<double>;

Pi::Config paper_gains() {
  Pi::Config c;
  c.kp = 0.1;
  c.ki = 0.3;
  c.output_limit = 255.0;
  c.period_s = 0.015;
  return c;
}

TEST(VelocityPiTest, FollowsTheHandComputedSequence) {
  Pi dut(paper_gains());
  const double setpoint = 15.0;
  const double measured[10] = {0, 2, 5, 8, 10, 12, 13, 14, 15, 16};
  // e = 15, 13, 10, 7, 5, 3, 2, 1, 0, -1; u_k = u_{k-1} + 0.1 (e_k - e_{k-1}) + 0.3 e_k:
  // u1 = 0 + 1.5 + 4.5 = 6.0        u2 = 6.0 - 0.2 + 3.9 = 9.7     u3 = 9.7 - 0.3 + 3.0 = 12.4
  // u4 = 12.4 - 0.3 + 2.1 = 14.2    u5 = 14.2 - 0.2 + 1.5 = 15.5   u6 = 15.5 - 0.2 + 0.9 = 16.2
  // u7 = 16.2 - 0.1 + 0.6 = 16.7    u8 = 16.7 - 0.1 + 0.3 = 16.9   u9 = 16.9 - 0.1 + 0 = 16.8
  // u10 = 16.8 - 0.1 - 0.3 = 16.4
  const double expected[10] = {6.0, 9.7, 12.4, 14.2, 15.5, 16.2, 16.7, 16.9, 16.8, 16.4};
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(dut.step(setpoint, measured[k]), expected[k], kExactTol) << "sample " << k + 1;
  }
  EXPECT_NEAR(dut.output(), 16.4, kExactTol);
  EXPECT_NEAR(dut.last_error(), -1.0, kExactTol);
}

TEST(VelocityPiTest, ClampsToTheOutputLimit) {
  Pi dut(paper_gains());
  double u = 0.0;
  for (int k = 0; k < 100; ++k) {
    u = dut.step(1000.0, 0.0);  // +300 counts a sample
  }
  EXPECT_EQ(u, 255.0);
  for (int k = 0; k < 100; ++k) {
    u = dut.step(-1000.0, 0.0);
  }
  EXPECT_EQ(u, -255.0);
}

TEST(VelocityPiTest, DoesNotWindUpWhileSaturated) {
  Pi dut(paper_gains());
  for (int k = 0; k < 1000; ++k) {
    (void)dut.step(100.0, 0.0);  // saturated for 15 s
  }
  ASSERT_EQ(dut.output(), 255.0);
  // The error turns negative: the stored u is the clamped 255, so the output leaves the limit on the
  // very next sample: u = 255 + 0.1 (-1 - 100) - 0.3 = 244.6. A positional PI would stay saturated.
  EXPECT_NEAR(dut.step(100.0, 101.0), 244.6, kExactTol);
}

TEST(VelocityPiTest, ZeroSetpointCutsTheOutputAndResets) {
  Pi dut(paper_gains());
  for (int k = 0; k < 20; ++k) {
    (void)dut.step(15.0, 3.0);
  }
  ASSERT_GT(dut.output(), 0.0);
  EXPECT_EQ(dut.step(0.0, 3.0), 0.0);
  EXPECT_EQ(dut.output(), 0.0);
  EXPECT_EQ(dut.last_error(), 0.0);
  // After the reset the first sample starts from zero: u1 = 0.1 * 15 + 0.3 * 15 = 6.
  EXPECT_NEAR(dut.step(15.0, 0.0), 6.0, kExactTol);
}

TEST(VelocityPiTest, WithoutTheCutAZeroSetpointBrakes) {
  Pi::Config c = paper_gains();
  c.cut_at_zero_setpoint = false;
  Pi dut(c);
  // e = -3: u1 = 0.1 (-3) + 0.3 (-3) = -1.2.
  EXPECT_NEAR(dut.step(0.0, 3.0), -1.2, kExactTol);
}

TEST(VelocityPiTest, NonFiniteInputsHoldTheOutputAndAreCounted) {
  Pi dut(paper_gains());
  (void)dut.step(15.0, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NEAR(dut.step(nan, 0.0), 6.0, kExactTol);  // held: u1 = 0.1 * 15 + 0.3 * 15 = 6
  EXPECT_NEAR(dut.step(15.0, std::numeric_limits<double>::infinity()), 6.0, kExactTol);
  EXPECT_EQ(dut.rejected_inputs(), 2u);
  EXPECT_NEAR(dut.last_error(), 15.0, kExactTol);  // e1 = 15 - 0, from the one accepted sample
}

TEST(VelocityPiTest, SetGainsIsBumpless) {
  Pi dut(paper_gains());
  (void)dut.step(15.0, 0.0);  // u = 6, e = 15
  dut.set_gains(0.2, 0.5);
  // u = 6 + 0.2 (15 - 15) + 0.5 * 15 = 13.5.
  EXPECT_NEAR(dut.step(15.0, 0.0), 13.5, kExactTol);
}

// Closed loop against a first-order wheel: omega' = (g u - omega) / tau, discretised exactly over the
// period T with the PWM held (zero-order hold): omega+ = a omega + (1 - a) g u, a = exp(-T / tau).
TEST(VelocityPiTest, ClosedLoopWithFirstOrderPlantSettlesOnTheSetpoint) {
  const double gain = 20.4 / 255.0;  // rad/s per PWM count: the paper robot's no-load speed at 255
  const double tau_s = 0.15;
  const double a = std::exp(-0.015 / tau_s);
  Pi dut(paper_gains());
  double omega = 0.0;
  double peak = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 30 s
    const double u = dut.step(15.0, omega);
    omega = a * omega + (1.0 - a) * gain * u;
    peak = std::max(peak, omega);
  }
  // Poles 0.962, 0.940 (real): the error is ~0.962^2000, round-off only; no overshoot (peak 15.0).
  EXPECT_NEAR(omega, 15.0, 1e-9);
  EXPECT_LT(peak, 15.0 * 1.2);  // a well-damped loop at the paper's gains
}

TEST(VelocityPiTest, FloatAndDoubleAgree) {
  VelocityPi<float>::Config cf;
  VelocityPi<float> f(cf);
  Pi d(paper_gains());
  for (int k = 0; k < 50; ++k) {
    const double m = 0.3 * k;
    const float uf = f.step(15.0f, static_cast<float>(m));
    const double ud = d.step(15.0, m);
    EXPECT_NEAR(uf, ud, 1e-4 * (1.0 + std::abs(ud)));
  }
}

// --- configuration rules ---

TEST(VelocityPiTest, CheckAcceptsThePaperGains) {
  EXPECT_EQ(Pi::check(paper_gains()), PiConfigError::kNone);
}

TEST(VelocityPiTest, CheckRefusesEachBadField) {
  struct Case {
    void (*spoil)(Pi::Config&);
    PiConfigError error;
    const char* field;
  };
  const Case cases[] = {
      {[](Pi::Config& c) { c.kp = -0.1; }, PiConfigError::kKp, "pi.kp"},
      {[](Pi::Config& c) { c.kp = std::numeric_limits<double>::quiet_NaN(); }, PiConfigError::kKp,
       "pi.kp"},
      {[](Pi::Config& c) { c.ki = 1001.0; }, PiConfigError::kKi, "pi.ki"},
      {[](Pi::Config& c) { c.output_limit = 0.0; }, PiConfigError::kOutputLimit,
       "pi.output_limit"},
      {[](Pi::Config& c) { c.period_s = 0.0; }, PiConfigError::kPeriod, "pi.period_s"},
      {[](Pi::Config& c) { c.period_s = -0.015; }, PiConfigError::kPeriod, "pi.period_s"},
      {[](Pi::Config& c) { c.period_s = std::numeric_limits<double>::infinity(); },
       PiConfigError::kPeriod, "pi.period_s"},
  };
  for (const Case& k : cases) {
    Pi::Config c = paper_gains();
    k.spoil(c);
    EXPECT_EQ(Pi::check(c), k.error);
    const std::string message = describe(Pi::check(c));
    EXPECT_NE(message.find(k.field), std::string::npos) << message;
    EXPECT_NE(message.find(" in "), std::string::npos) << message;  // names the range
  }
}

}  // namespace
}  // namespace omni::firmware
