#include "omni/core/odometry.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/constants.hpp"

namespace omni {
namespace {

using ::testing::HasSubstr;

using omni::testing::kExactTol;
using omni::testing::kPi;
constexpr double kCpr = 550.0;  // 11 pulses per motor turn x 50 gear ratio

// Drives the robot with a constant body twist for about t seconds (a whole number of steps h), producing the integer
// encoder counts an ideal encoder would (floor of the true wheel angle in counts), and feeds their
// increments to the odometry. Returns the true end pose for comparison.
Pose2 drive(Odometry& dut, const OmniKinematics& kin, const Twist2& twist_B, double t, double h) {
  const WheelVector w = kin.wheel_speeds(twist_B);
  const int steps = static_cast<int>(std::lround(t / h));
  std::array<std::int64_t, kNumWheels> previous{0, 0, 0};
  for (int k = 1; k <= steps; ++k) {
    CountDeltas delta{};
    for (int i = 0; i < kNumWheels; ++i) {
      const double angle = w(i) * h * k;
      const auto counts = static_cast<std::int64_t>(std::floor(angle * kCpr / (2.0 * kPi)));
      delta[static_cast<std::size_t>(i)] =
          static_cast<std::int32_t>(counts - previous[static_cast<std::size_t>(i)]);
      previous[static_cast<std::size_t>(i)] = counts;
    }
    dut.update(delta);
  }
  return integrate({}, twist_B, h * steps);
}

TEST(OdometryTest, ExactCountsGiveTheExactPose) {
  // One count on each wheel: dphi = 2 pi / 550 each, the body turns by r dphi / R.
  const OmniKinematics kin;
  Odometry dut(kin, kCpr);
  dut.update({1, 1, 1});
  const double dphi = 2.0 * kPi / kCpr;
  EXPECT_NEAR(dut.pose().theta, 0.051 * dphi / 0.13, kExactTol);
  EXPECT_NEAR(dut.pose().x, 0.0, kExactTol);
  EXPECT_NEAR(dut.pose().y, 0.0, kExactTol);
}

TEST(OdometryTest, ConstantCountIncrementsFollowTheExactArc) {
  // Equal increments every step are a constant body twist: N steps must land on the closed-form
  // SE(2) arc of N times one step's displacement.
  const OmniKinematics kin;
  Odometry dut(kin, kCpr);
  const CountDeltas delta{7, -3, 12};
  for (int k = 0; k < 400; ++k) {
    dut.update(delta);
  }
  const Twist2 one_step = kin.body_twist(WheelVector(7.0, -3.0, 12.0) * (2.0 * kPi / kCpr));
  const Pose2 expected = integrate({}, one_step, 400.0);
  EXPECT_NEAR(dut.pose().x, expected.x, 1e-9);
  EXPECT_NEAR(dut.pose().y, expected.y, 1e-9);
  EXPECT_NEAR(dut.pose().theta, expected.theta, 1e-9);
}

TEST(OdometryTest, StraightLineErrorIsWithinQuantisation) {
  const OmniKinematics kin;
  Odometry dut(kin, kCpr);
  const Pose2 truth = drive(dut, kin, {0.0, -0.5, 0.0}, 4.995, 0.015);  // 333 steps
  // Each wheel's total angle is known to one count, so the end point is known to about one count of
  // wheel travel, r 2 pi / CPR = 0.58 mm; but the heading wobbles by up to three counts' worth,
  // r / (3R) * 3 * 2 pi / CPR = 4.5 mrad, and the path is laid down along that heading: over
  // 2.5 m that bounds the lateral error by 11 mm.
  const double one_count_m = 0.051 * 2.0 * kPi / kCpr;
  const double heading_wobble_rad = 0.051 / (3.0 * 0.13) * 3.0 * 2.0 * kPi / kCpr;
  EXPECT_NEAR(dut.pose().theta, truth.theta, heading_wobble_rad);
  EXPECT_NEAR(dut.pose().x, truth.x, 2.5 * heading_wobble_rad + 2.0 * one_count_m);
  EXPECT_NEAR(dut.pose().y, truth.y, 2.0 * one_count_m + 2.5 * heading_wobble_rad *
                                                            heading_wobble_rad);
  EXPECT_NEAR(truth.y, -2.4975, 1e-12);  // -0.5 m/s x 333 x 0.015 s
  EXPECT_NEAR(dut.path_length_m(), 2.4975, 0.01);  // observed 9e-6 m off (2026-12-16): 0.01 is loose
}

TEST(OdometryTest, CircleIsTrackedOnSe2) {
  const OmniKinematics kin;
  Odometry dut(kin, kCpr, {});
  const Pose2 truth = drive(dut, kin, {0.4, 0.0, 0.8}, 7.5, 0.015);  // more than a half turn
  // Heading errors of a count's worth (r dphi / R ~ 4.5 mm over R) bend the path slightly.
  // regression guard: observed 2.0 mrad, 0.14 mm, 0.09 mm (2026-12-16), bounds loose for quantisation
  EXPECT_NEAR(dut.pose().theta, truth.theta, 0.01);
  EXPECT_NEAR(dut.pose().x, truth.x, 0.005);
  EXPECT_NEAR(dut.pose().y, truth.y, 0.005);
}

TEST(OdometryTest, ResetRestartsFromThePoseGiven) {
  const OmniKinematics kin;
  Odometry dut(kin, kCpr);
  dut.update({10, -20, 30});
  dut.reset({1.0, 2.0, 0.5});
  EXPECT_EQ(dut.pose().x, 1.0);
  EXPECT_EQ(dut.pose().theta, 0.5);
  EXPECT_EQ(dut.path_length_m(), 0.0);
}

TEST(OdometryTest, RefusesBadCountsPerRev) {
  const OmniKinematics kin;
  for (const double cpr : {0.0, -550.0, std::numeric_limits<double>::quiet_NaN(), 1e8}) {
    try {
      Odometry dut(kin, cpr);
      ADD_FAILURE() << "accepted counts_per_rev " << cpr;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("odometry.counts_per_rev"));
      EXPECT_THAT(e.what(), HasSubstr("must be in (0, 1e+07] counts"));
    }
  }
}

}  // namespace
}  // namespace omni
