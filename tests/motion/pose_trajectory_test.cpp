// The whole pose to a goal: the heading the shorter way round, position and heading at rest on the
// goal together; and the tracker on an ideal plant (one that turns the commanded body twist into
// motion exactly, held for each 15 ms tick): it follows the plan within a fraction of a millimetre
// and converges onto the goal from any start error.
#include "omni/motion/pose_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "omni/core/se2.hpp"

#include "../support/constants.hpp"

namespace omni::motion {
namespace {

using S = State2<double>;
using omni::testing::kPi;
using omni::testing::kTickS;
const Limits<double> kLimits{1.0, 0.8, 6.0, 6.0};
const TrackerGains<double> kGains{4.0, 4.0};

TEST(PoseTrajectoryTest, TheHeadingTurnsTheShorterWayRound) {
  // From 170 deg to -170 deg is 20 deg forward, not 340 back.
  const auto dut = PoseTrajectory<double>::plan({0, 0, 170.0 * kPi / 180.0}, {0, 0, 0},
                                                {0, 0, -170.0 * kPi / 180.0}, kLimits);
  const double end = dut.pose(dut.duration()).theta;
  EXPECT_NEAR(wrap_angle(end - (-170.0 * kPi / 180.0)), 0.0, 1e-9);
  EXPECT_NEAR(end - 170.0 * kPi / 180.0, 20.0 * kPi / 180.0, 1e-9);
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(7.0), 7.0 - 2.0 * kPi, 1e-12);
}

TEST(PoseTrajectoryTest, AHeadingThatWouldArriveFirstIsStretchedToArriveWithThePosition) {
  // 2 m and a quarter turn: the turn alone would take 2 sqrt((pi / 2) / 6) = 1.02 s, the move
  // D / v + v / a = 2 / 1 + 1 / 0.8 = 3.25 s (sqrt(a D) = 1.26 > v: it cruises), so the turn is
  // slowed to 3.25 s.
  const auto dut = PoseTrajectory<double>::plan({0, 0, 0}, {0, 0, 0}, {2, 0, kPi / 2.0}, kLimits);
  EXPECT_NEAR(dut.xy().duration(), 3.25, 1e-9);
  EXPECT_NEAR(dut.heading().duration(), dut.xy().duration(), 1e-6);
  EXPECT_NEAR(dut.pose(dut.duration()).theta, kPi / 2.0, 1e-9);
  EXPECT_LT(std::abs(dut.velocity(0.5 * dut.duration()).theta), kLimits.omega_max);
  // A heading that takes longer than the move keeps its own limits.
  const auto turn = PoseTrajectory<double>::plan({0, 0, 0}, {0, 0, 0}, {0.01, 0, kPi}, kLimits);
  EXPECT_NEAR(turn.heading().duration(), 2.0 * std::sqrt(kPi / 6.0), 1e-9);
}

// Follows the plan on the ideal plant from start (the plan's own start, or off it), then holds the
// goal; returns the largest distance from the reference while the plan runs and the final pose.
S follow(const PoseTrajectory<double>& plan, const S& start, double hold_s, double& max_dev_m) {
  Pose2 X_WB{start.x, start.y, start.theta};
  max_dev_m = 0.0;
  const int ticks = static_cast<int>((plan.duration() + hold_s) / kTickS);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kTickS;
    const S ref = plan.pose(t);
    if (t <= plan.duration()) {
      max_dev_m = std::max(max_dev_m, std::hypot(ref.x - X_WB.x, ref.y - X_WB.y));
    }
    const S twist = track(plan, t, S{X_WB.x, X_WB.y, X_WB.theta}, kGains, kTickS);
    X_WB = integrate(X_WB, Twist2{twist.x, twist.y, twist.theta}, kTickS);
  }
  return S{X_WB.x, X_WB.y, X_WB.theta};
}

TEST(TrackerTest, OnAnIdealPlantItFollowsThePlanAndSettlesOnTheGoal) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  double worst = 0.0;
  for (int c = 0; c < 200; ++c) {
    const S start{pos(rng), pos(rng), ang(rng)};
    const S goal{pos(rng), pos(rng), ang(rng)};
    const auto plan = PoseTrajectory<double>::plan(start, {0, 0, 0}, goal, kLimits);
    ASSERT_TRUE(plan.valid());
    double max_dev = 0.0;
    const S end = follow(plan, start, 3.0, max_dev);
    // The hold's mean velocity is the feedforward and its mean heading turns it, so only the ticks
    // with a phase switch leave an error (under a dt^2 / 4 = 0.05 mm each) and the turn's shortening
    // of the mean (v (omega dt)^2 / 24 dt = 0.1 mm at 6 rad/s): the feedback keeps the sum small.
    EXPECT_LT(max_dev, 0.0005) << "case " << c;
    worst = std::max(worst, max_dev);
    // 3 s of holding at k = 4/s: the error shrinks by (1 - k dt)^200 ~ 1e-6 at least.
    EXPECT_NEAR(end.x, goal.x, 1e-5) << "case " << c;
    EXPECT_NEAR(end.y, goal.y, 1e-5);
    EXPECT_NEAR(wrap_angle(end.theta - goal.theta), 0.0, 1e-5);
  }
  RecordProperty("worst_deviation_um", static_cast<int>(worst * 1e6));
  std::printf("worst deviation from the plan: %.1f um\n", worst * 1e6);
}

TEST(TrackerTest, FromAStartOffThePlanItConvergesOntoIt) {
  const auto plan = PoseTrajectory<double>::plan({0, 0, 0}, {0, 0, 0}, {1.0, 0.5, kPi / 2}, kLimits);
  double max_dev = 0.0;
  const S end = follow(plan, S{0.05, -0.03, 0.1}, 5.0, max_dev);
  EXPECT_GT(max_dev, 0.05);  // it started 5.8 cm off
  EXPECT_NEAR(end.x, 1.0, 1e-6);
  EXPECT_NEAR(end.y, 0.5, 1e-6);
  EXPECT_NEAR(end.theta, kPi / 2, 1e-6);
}

}  // namespace
}  // namespace omni::motion
