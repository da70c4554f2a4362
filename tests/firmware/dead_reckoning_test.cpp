#include "omni/firmware/dead_reckoning.hpp"

#include <cstdint>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "omni/core/kinematics.hpp"
#include "omni/core/odometry.hpp"

namespace omni::firmware {
namespace {

OdometryMap<double> map_of(const OmniKinematics& kin, double counts_per_rev) {
  OdometryMap<double> m{};
  const double radians_per_count = 2.0 * std::numbers::pi / counts_per_rev;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      m.m[i][j] = kin.forward_matrix()(i, j) * radians_per_count;
    }
  }
  return m;
}

// Onboard equals offboard only if the firmware's odometry is the bench's to the last bit: seeded
// random count increments (turns fast and slow, both sides of the series' 1e-4 rad switch, and the
// counters wrapping at 32 bits) give the same pose from both, compared with ==.
TEST(DeadReckoningTest, IsTheBenchsOdometryBitForBit) {
  const OmniKinematics kin;
  Odometry host(kin, 550.0);
  int32_t counts[3] = {2147483600, -2147483600, 7};
  DeadReckoning<double> robot(map_of(kin, 550.0), counts);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> step(-25, 25);
  for (int n = 0; n < 20000; ++n) {
    CountDeltas delta{};
    const bool straight = n % 7 == 0;  // equal and opposite: no turn, the series branch
    for (std::size_t i = 0; i < 3; ++i) {
      delta[i] = straight ? (i == 0 ? 0 : (i == 1 ? 9 : -9)) : step(rng);
      counts[i] = static_cast<int32_t>(static_cast<uint32_t>(counts[i]) + static_cast<uint32_t>(delta[i]));
    }
    host.update(delta);
    robot.update(counts);
    ASSERT_EQ(robot.pose().x, host.pose().x) << "tick " << n;
    ASSERT_EQ(robot.pose().y, host.pose().y) << "tick " << n;
    ASSERT_EQ(robot.pose().theta, host.pose().theta) << "tick " << n;
  }
  EXPECT_NE(host.pose().x, 0.0);
}

TEST(DeadReckoningTest, APoseSetFromOutsideIsWhereTheNextStepStarts) {
  const OmniKinematics kin;
  int32_t counts[3] = {100, 200, 300};
  DeadReckoning<double> robot(map_of(kin, 550.0), counts);
  robot.set_pose({1.0, -2.0, 0.5});
  robot.update(counts);  // no increments: no move
  EXPECT_EQ(robot.pose().x, 1.0);
  EXPECT_EQ(robot.pose().y, -2.0);
  EXPECT_EQ(robot.pose().theta, 0.5);
  // Wheel 2 and 3 opposite, wheel 1 still: body x, turned into the world by theta 0.5.
  const int32_t moved[3] = {100, 200 - 55, 300 + 55};
  robot.update(moved);
  const double dx = kin.forward_matrix()(0, 1) * -55.0 * 2.0 * std::numbers::pi / 550.0 +
                    kin.forward_matrix()(0, 2) * 55.0 * 2.0 * std::numbers::pi / 550.0;
  EXPECT_NEAR(robot.pose().x, 1.0 + std::cos(0.5) * dx, 1e-12);
  EXPECT_NEAR(robot.pose().y, -2.0 + std::sin(0.5) * dx, 1e-12);
  EXPECT_NEAR(robot.pose().theta, 0.5, 1e-12);
}

}  // namespace
}  // namespace omni::firmware
