#include "omni/firmware/speed_estimator.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "../support/constants.hpp"

namespace omni::firmware {
namespace {

using omni::testing::kExactTol;
constexpr double kCpr = 550.0;
constexpr double kPeriodS = 0.015;
// One count in one period: 2 pi / (550 * 0.015) = 6.283185 / 8.25 = 0.761598 rad/s.
const double kOneCountRadS = 2.0 * std::numbers::pi / (kCpr * kPeriodS);

TEST(SpeedEstimatorTest, OneCountIsTheResolution) {
  SpeedEstimator<double> dut(kCpr, kPeriodS);
  EXPECT_NEAR(dut.resolution_rad_s(), 0.761598, 1e-6);
  EXPECT_NEAR(dut.update(13), 13.0 * kOneCountRadS, kExactTol);
  EXPECT_NEAR(dut.update(13), 0.0, kExactTol);
  EXPECT_NEAR(dut.update(3), -10.0 * kOneCountRadS, kExactTol);  // turning backwards
  EXPECT_EQ(dut.last_delta(), -10);
}

TEST(SpeedEstimatorTest, QuantisedEstimatesAverageToTheTrueSpeed) {
  // A wheel at exactly 15 rad/s makes 19.69 counts a period: the estimate alternates between 19 and
  // 20 counts (14.47 and 15.23 rad/s) and its mean converges on 15 rad/s.
  SpeedEstimator<double> dut(kCpr, kPeriodS);
  const double counts_per_s = 15.0 * kCpr / (2.0 * std::numbers::pi);
  double sum = 0.0;
  const int n = 4000;
  for (int k = 1; k <= n; ++k) {
    const auto counts = static_cast<int32_t>(std::floor(counts_per_s * kPeriodS * k));
    const double w = dut.update(counts);
    EXPECT_TRUE(std::abs(w - 19.0 * kOneCountRadS) < 1e-9 ||
                std::abs(w - 20.0 * kOneCountRadS) < 1e-9)
        << w;
    sum += w;
  }
  // The mean of n samples is the total angle over n T, within one count of the end.
  EXPECT_NEAR(sum / n, 15.0, kOneCountRadS / n);
}

TEST(SpeedEstimatorTest, IsRightAcrossInt32Wrap) {
  const int32_t start = std::numeric_limits<int32_t>::max() - 5;
  SpeedEstimator<double> dut(kCpr, kPeriodS, start);
  // max - 5 + 20 wraps to min + 14.
  const auto wrapped = static_cast<int32_t>(std::numeric_limits<int32_t>::min() + 14);
  EXPECT_NEAR(dut.update(wrapped), 20.0 * kOneCountRadS, kExactTol);
  // And backwards across the wrap.
  EXPECT_NEAR(dut.update(start), -20.0 * kOneCountRadS, kExactTol);
}

TEST(SpeedEstimatorTest, IsRightAcrossInt16Wrap) {
  // The Arduino may keep 16-bit counters so that an interrupt cannot tear a read.
  SpeedEstimator<float, int16_t> dut(550.0f, 0.015f, static_cast<int16_t>(32760));
  // -32766 - 32760 = -65526 = +10 mod 2^16.
  EXPECT_NEAR(dut.update(static_cast<int16_t>(-32766)), 10.0f * kOneCountRadS, 1e-4);
  EXPECT_EQ(dut.last_delta(), 10);
}

TEST(SpeedEstimatorTest, CountDeltaWrapsModuloTheCounterWidth) {
  EXPECT_EQ(count_delta<int32_t>(std::numeric_limits<int32_t>::min(),
                                 std::numeric_limits<int32_t>::max()),
            1);
  EXPECT_EQ(count_delta<int16_t>(-32768, 32767), 1);
  EXPECT_EQ(count_delta<int64_t>(-5, 5), -10);
}

TEST(SpeedEstimatorTest, ResetMeasuresFromTheNewCount) {
  SpeedEstimator<double> dut(kCpr, kPeriodS);
  (void)dut.update(100);
  dut.reset(1000);
  EXPECT_EQ(dut.last_delta(), 0);
  EXPECT_NEAR(dut.update(1001), kOneCountRadS, kExactTol);
}

TEST(SpeedEstimatorTest, CheckRefusesBadParameters) {
  using E = SpeedEstimator<double>;
  EXPECT_EQ(E::check(kCpr, kPeriodS), EstimatorConfigError::kNone);
  EXPECT_EQ(E::check(0.0, kPeriodS), EstimatorConfigError::kCountsPerRev);
  EXPECT_EQ(E::check(std::numeric_limits<double>::quiet_NaN(), kPeriodS),
            EstimatorConfigError::kCountsPerRev);
  EXPECT_EQ(E::check(kCpr, 0.0), EstimatorConfigError::kPeriod);
  EXPECT_EQ(E::check(kCpr, -1.0), EstimatorConfigError::kPeriod);
  const std::string cpr = describe(EstimatorConfigError::kCountsPerRev);
  EXPECT_NE(cpr.find("encoder.counts_per_rev"), std::string::npos);
  EXPECT_NE(cpr.find("[1, 1e7]"), std::string::npos);
  const std::string period = describe(EstimatorConfigError::kPeriod);
  EXPECT_NE(period.find("period_s"), std::string::npos);
  EXPECT_NE(period.find("(0, 10] s"), std::string::npos);
}

}  // namespace
}  // namespace omni::firmware
