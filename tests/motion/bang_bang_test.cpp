// Time-optimal bang-bang trajectories against closed forms, over seeded random goals: the minimum
// time from rest, the end state, limits never exceeded, velocity continuous, and two axes arriving
// together within the shared limits.
#include "omni/motion/bang_bang.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "plan_tolerance.hpp"

namespace omni::motion {
namespace {

using omni::motion::testing::kExactTol;
constexpr int kCases = 5000;

using Traj = BangBang1D<double>;

// The minimum time from rest over a distance D (hand-derived): a triangle 2 sqrt(D / a) when the
// speed limit is not reached (D < v^2 / a), else D / v + v / a.
double rest_to_rest_time(double distance, double v_max, double a_max) {
  const double d = std::abs(distance);
  return d < v_max * v_max / a_max ? 2.0 * std::sqrt(d / a_max) : d / v_max + v_max / a_max;
}

// Samples the trajectory: the limits hold, the velocity is continuous (changes by at most a dt over
// dt), the position is the integral of the velocity.
void expect_well_formed(const Traj& dut, double v0, double v_max, double a_max) {
  const double t_end = dut.duration();
  const int n = 400;
  const double dt = t_end / n;
  double s_prev = dut.position(0.0);
  double v_prev = dut.velocity(0.0);
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    const double v = dut.velocity(t);
    const double s = dut.position(t);
    ASSERT_LE(std::abs(v), std::max(v_max, std::abs(v0)) + 1e-9) << "t " << t;
    ASSERT_LE(std::abs(dut.acceleration(t - 0.5 * dt)), a_max + 1e-12);
    if (k < n) {  // the last sample is clamped to rest
      ASSERT_LE(std::abs(v - v_prev), a_max * dt + 1e-9) << "velocity jumps at t " << t;
    }
    // Trapezoid rule on a piecewise-linear velocity: exact but for the samples' phase corners.
    ASSERT_NEAR(s - s_prev, 0.5 * (v + v_prev) * dt, a_max * dt * dt + 1e-9);
    s_prev = s;
    v_prev = v;
  }
}

TEST(BangBang1DTest, FromRestItTakesTheClosedFormMinimumTime) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::uniform_real_distribution<double> lim(0.2, 2.0);
  for (int c = 0; c < kCases; ++c) {
    const double s0 = pos(rng);
    const double s1 = pos(rng);
    const double v_max = lim(rng);
    const double a_max = lim(rng);
    const Traj dut = Traj::plan(s0, 0.0, s1, v_max, a_max);
    ASSERT_TRUE(dut.valid());
    EXPECT_NEAR(dut.duration(), rest_to_rest_time(s1 - s0, v_max, a_max), 1e-9) << "case " << c;
    EXPECT_LE(dut.phase_count(), 3);
    EXPECT_NEAR(dut.position(dut.duration()), s1, kExactTol);
    EXPECT_EQ(dut.velocity(dut.duration()), 0.0);
    expect_well_formed(dut, 0.0, v_max, a_max);
    if (::testing::Test::HasFatalFailure()) {
      return;
    }
  }
}

TEST(BangBang1DTest, FromAnyStartVelocityItEndsAtRestOnTheGoal) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::uniform_real_distribution<double> vel(-3.0, 3.0);
  std::uniform_real_distribution<double> lim(0.2, 2.0);
  for (int c = 0; c < kCases; ++c) {
    const double s0 = pos(rng);
    const double v0 = vel(rng);  // may exceed v_max: braked down to it
    const double s1 = pos(rng);
    const double v_max = lim(rng);
    const double a_max = lim(rng);
    const Traj dut = Traj::plan(s0, v0, s1, v_max, a_max);
    ASSERT_TRUE(dut.valid());
    EXPECT_LE(dut.phase_count(), 3);
    EXPECT_NEAR(dut.position(dut.duration()), s1, 1e-9) << "case " << c;
    EXPECT_NEAR(dut.velocity(0.0), v0, kExactTol);
    expect_well_formed(dut, v0, v_max, a_max);
    // No plan beats stopping first and then going from rest, nor the bound that even an unlimited
    // speed would need: brake to rest and cover the rest at a triangle... (a lower bound: the time to
    // cover |s1 - s0| from the start speed at full acceleration with no speed limit and no stop).
    const double stop_t = std::abs(v0) / a_max;
    const double stop_s = s0 + v0 * stop_t - 0.5 * (v0 > 0 ? a_max : -a_max) * stop_t * stop_t;
    EXPECT_LE(dut.duration(), stop_t + rest_to_rest_time(s1 - stop_s, v_max, a_max) + 1e-9);
    if (::testing::Test::HasFatalFailure()) {
      return;
    }
  }
}

TEST(BangBang1DTest, AStartThatBrakesExactlyOntoTheGoalIsOnePhase) {
  // v0 = 1 m/s, a = 0.5 m/s^2: the stopping distance is v^2 / (2 a) = 1 m, in t = v / a = 2 s.
  const Traj dut = Traj::plan(0.0, 1.0, 1.0, 2.0, 0.5);
  EXPECT_EQ(dut.phase_count(), 1);
  EXPECT_NEAR(dut.duration(), 2.0, kExactTol);
  EXPECT_NEAR(dut.acceleration(0.5), -0.5, kExactTol);
}

TEST(BangBang1DTest, TooFastToStopItOvershootsAndComesBack) {
  // v0 = 2 m/s toward a goal 1 m away with a = 1: it stops 2 m out (at t = 2 s) and comes back 1 m
  // from rest: a triangle of 2 sqrt(1 / 1) = 2 s, so 4 s in all.
  const Traj dut = Traj::plan(0.0, 2.0, 1.0, 5.0, 1.0);
  EXPECT_NEAR(dut.duration(), 4.0, 1e-9);
  EXPECT_NEAR(dut.position(2.0), 2.0, 1e-9);
  EXPECT_NEAR(dut.position(4.0), 1.0, 1e-9);
}

TEST(BangBang1DTest, BadLimitsGiveAnInvalidTrajectoryAtRest) {
  for (const double bad : {0.0, -1.0, std::nan(""), static_cast<double>(INFINITY)}) {
    const Traj a = Traj::plan(0.0, 1.0, 2.0, bad, 1.0);
    const Traj b = Traj::plan(0.0, 1.0, 2.0, 1.0, bad);
    EXPECT_FALSE(a.valid());
    EXPECT_FALSE(b.valid());
    EXPECT_EQ(a.duration(), 0.0);
    EXPECT_EQ(a.velocity(1.0), 0.0);
  }
  EXPECT_FALSE(Traj::plan(std::nan(""), 0.0, 1.0, 1.0, 1.0).valid());
  EXPECT_TRUE(Traj::plan(1.0, 0.0, 1.0, 1.0, 1.0).valid());
  EXPECT_EQ(Traj::plan(1.0, 0.0, 1.0, 1.0, 1.0).duration(), 0.0);
}

TEST(BangBang2DTest, BothAxesArriveTogetherWithinTheSharedLimits) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> vel(-0.8, 0.8);
  for (int c = 0; c < 2000; ++c) {
    const double x0 = pos(rng), y0 = pos(rng), x1 = pos(rng), y1 = pos(rng);
    const double vx0 = vel(rng), vy0 = vel(rng);
    const double v_max = 1.0;
    const double a_max = 0.8;
    const BangBang2D<double> dut = BangBang2D<double>::plan(x0, y0, vx0, vy0, x1, y1, v_max, a_max);
    ASSERT_TRUE(dut.valid());
    const double tx = dut.x().duration();
    const double ty = dut.y().duration();
    EXPECT_NEAR(dut.x().position(dut.duration()), x1, 1e-9);
    EXPECT_NEAR(dut.y().position(dut.duration()), y1, 1e-9);
    // Together, unless one axis's own stop takes longer than the other's whole move (checked: the
    // longer of the two then is the one that needs the most of the limits).
    const double full_x = BangBang1D<double>::plan(x0, vx0, x1, v_max, a_max).duration();
    const double full_y = BangBang1D<double>::plan(y0, vy0, y1, v_max, a_max).duration();
    EXPECT_GE(dut.duration(), std::max(full_x, full_y) - 1e-9) << "beat an axis with all the limits";
    if (std::abs(tx - ty) > 1e-4 * dut.duration()) {
      // Not synchronised: only when an axis cannot be slowed to the other's time (at the split's
      // end: alpha near 0 or pi / 2).
      EXPECT_TRUE(dut.alpha() < 1e-3 || dut.alpha() > 1.5707963267948966 - 1e-3)
          << "case " << c << ": " << tx << " vs " << ty << " at alpha " << dut.alpha();
    }
    for (int k = 0; k <= 50; ++k) {
      const double t = dut.duration() * k / 50.0;
      const double vx = dut.x().velocity(t), vy = dut.y().velocity(t);
      const double ax = dut.x().acceleration(t), ay = dut.y().acceleration(t);
      // Each axis within its share of the speed, or its start speed while braking down to it.
      const double cos_a = std::cos(dut.alpha()), sin_a = std::sin(dut.alpha());
      ASSERT_LE(std::hypot(vx, vy),
                std::hypot(std::max(v_max * cos_a, std::abs(vx0)), std::max(v_max * sin_a, std::abs(vy0))) + 1e-9);
      if (std::abs(vx0) <= v_max * cos_a && std::abs(vy0) <= v_max * sin_a) {
        ASSERT_LE(std::hypot(vx, vy), v_max + 1e-9);
      }
      ASSERT_LE(std::hypot(ax, ay), a_max + 1e-9);
    }
  }
}

TEST(BangBang2DTest, AStraightMoveAlongOneAxisGivesItAllTheLimits) {
  // 1 m along x from rest with v = 1, a = 0.8: 1 < v^2 / a = 1.25, a triangle: 2 sqrt(1 / 0.8).
  const BangBang2D<double> dut = BangBang2D<double>::plan(0, 0, 0, 0, 1, 0, 1.0, 0.8);
  EXPECT_NEAR(dut.duration(), 2.0 * std::sqrt(1.0 / 0.8), 1e-6);
  // A diagonal: each axis gets 1 / sqrt(2) of the limits and covers 1 / sqrt(2) of the 1 m path:
  // the same 2 sqrt(1 / 0.8) s as the straight move of the same length.
  const double h = 1.0 / std::sqrt(2.0);
  const BangBang2D<double> diagonal = BangBang2D<double>::plan(0, 0, 0, 0, h, h, 1.0, 0.8);
  EXPECT_NEAR(diagonal.duration(), 2.0 * std::sqrt(1.0 / 0.8), 1e-6);
  EXPECT_NEAR(diagonal.alpha(), 0.7853981633974483, 1e-6);
}

}  // namespace
}  // namespace omni::motion
