// The references that are not one move to rest: the speed profile between two speeds, the waypoint
// path, the closed curves by arc length and the moving target met where it will be, checked against
// closed forms and seeded random cases.
#include "omni/motion/path.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include "../support/constants.hpp"
#include "plan_tolerance.hpp"

namespace omni::motion {
namespace {

using omni::motion::testing::kExactTol;
using omni::testing::kPi;

TEST(SpeedProfileTest, ReachesItsEndSpeedOverItsDistanceInTheClosedFormTime) {
  // 2 m from 0.2 to 0.4 m/s under v 1, a 0.5: peak sqrt(0.5 * 2 + (0.04 + 0.16) / 2) = 1.049 > 1,
  // so it cruises at 1: t1 = 0.8 / 0.5 = 1.6 s over (1 - 0.04) / 1 = 0.96 m, t3 = 1.2 s over
  // 0.84 m, the cruise 2 - 0.96 - 0.84 = 0.2 m in 0.2 s: 3.0 s in all.
  const auto dut = SpeedProfile<double>::plan(2.0, 0.2, 0.4, 1.0, 0.5);
  EXPECT_NEAR(dut.duration(), 1.6 + 0.2 + 1.2, kExactTol);
  double s = 0.0;
  double v = 0.0;
  dut.state_at(dut.duration(), s, v);
  EXPECT_NEAR(s, 2.0, kExactTol);
  EXPECT_NEAR(v, 0.4, kExactTol);
  dut.state_at(1.7, s, v);
  EXPECT_NEAR(v, 1.0, kExactTol);  // cruising
}

TEST(SpeedProfileTest, AShortLegIsATriangleThatNeverExceedsItsPeak) {
  // 0.1 m from rest to rest under a 1: peak sqrt(0.1) = 0.316 m/s, 2 x 0.316 s.
  const auto dut = SpeedProfile<double>::plan(0.1, 0.0, 0.0, 5.0, 1.0);
  EXPECT_NEAR(dut.duration(), 2.0 * std::sqrt(0.1), kExactTol);
  double s = 0.0;
  double v = 0.0;
  dut.state_at(std::sqrt(0.1), s, v);
  EXPECT_NEAR(v, std::sqrt(0.1), kExactTol);
  EXPECT_NEAR(s, 0.05, kExactTol);
}

// Samples a path's state every dt: positions continuous, speeds and accelerations within limits.
TEST(WaypointPathTest, PassesThroughEachWaypointWithinItsLimitsFromRestToRest) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  const double speed = 0.8;
  const double a_max = 0.6;
  for (int c = 0; c < 100; ++c) {
    double xy[8][2];
    const int n = 1 + c % 8;
    for (int i = 0; i < n; ++i) {
      xy[i][0] = pos(rng);
      xy[i][1] = pos(rng);
    }
    const double corner = 0.1 * (c % 5);
    const auto dut = WaypointPath<double, 8>::plan(0.0, 0.0, xy, n, speed, corner, a_max);
    ASSERT_TRUE(dut.valid());
    const double dt = 1e-3;
    double x0 = 0.0;
    double y0 = 0.0;
    double vx0 = 0.0;
    double vy0 = 0.0;
    dut.state_at(0.0, x0, y0, vx0, vy0);
    EXPECT_NEAR(std::hypot(vx0, vy0), 0.0, kExactTol);
    int next = 0;  // the waypoint it must come to next
    double nearest = 1e9;
    for (double t = dt; t <= dut.duration() + dt; t += dt) {
      double x = 0.0;
      double y = 0.0;
      double vx = 0.0;
      double vy = 0.0;
      dut.state_at(t, x, y, vx, vy);
      EXPECT_LE(std::hypot(vx, vy), speed + 1e-9);
      EXPECT_LE(std::hypot(x - x0, y - y0), speed * dt + 1e-9);  // no jump
      const double d = std::hypot(x - xy[next][0], y - xy[next][1]);
      nearest = std::min(nearest, d);
      if (d < 1e-6 || (next + 1 < n && nearest < 1e-3 && d > nearest)) {
        EXPECT_LT(nearest, 1e-3) << "case " << c << " waypoint " << next;
        next = std::min(next + 1, n - 1);
        nearest = 1e9;
      }
      x0 = x;
      y0 = y;
      vx0 = vx;
      vy0 = vy;
    }
    EXPECT_EQ(next, n - 1) << "case " << c << ": not every waypoint was passed in order";
    EXPECT_NEAR(x0, xy[n - 1][0], 1e-9);
    EXPECT_NEAR(y0, xy[n - 1][1], 1e-9);
    EXPECT_NEAR(std::hypot(vx0, vy0), 0.0, kExactTol);
  }
}

TEST(WaypointPathTest, CornersAreTakenAtTheCornerSpeed) {
  // (0,0) -> (2,0) -> (2,2) at 1 m/s, corners at 0.2 m/s, a 1: at the corner the speed is 0.2.
  const double xy[2][2] = {{2.0, 0.0}, {2.0, 2.0}};
  const auto dut = WaypointPath<double, 4>::plan(0.0, 0.0, xy, 2, 1.0, 0.2, 1.0);
  // Leg 1: 0 -> 1 (0.5 m, 1 s), cruise, 1 -> 0.2 (0.48 m, 0.8 s): cruise 2 - 0.98 = 1.02 m, 1.02 s.
  const double corner_s = 1.0 + 1.02 + 0.8;
  double x = 0.0;
  double y = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  dut.state_at(corner_s - 1e-9, x, y, vx, vy);
  EXPECT_NEAR(x, 2.0, 1e-6);
  EXPECT_NEAR(vx, 0.2, 1e-6);
  dut.state_at(corner_s + 1e-9, x, y, vx, vy);
  EXPECT_NEAR(vy, 0.2, 1e-6);
  EXPECT_NEAR(dut.duration(), 2.0 * corner_s, 1e-9);  // the second leg mirrors the first
}

TEST(WaypointPathTest, ACornerSpeedALegCannotReachIsLowered) {
  // 0.02 m to the first waypoint from rest at a 0.5: at most sqrt(2 x 0.5 x 0.02) = 0.141 m/s there.
  const double xy[2][2] = {{0.02, 0.0}, {1.0, 0.0}};
  const auto dut = WaypointPath<double, 4>::plan(0.0, 0.0, xy, 2, 1.0, 0.8, 0.5);
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  for (; x < 0.02 - 1e-12; t += 1e-5) {
    dut.state_at(t, x, y, vx, vy);
  }
  EXPECT_NEAR(vx, std::sqrt(0.02), 1e-3);
}

TEST(WaypointPathTest, RefusesWhatItCannotHold) {
  const double xy[1][2] = {{1.0, 0.0}};
  EXPECT_FALSE((WaypointPath<double, 4>::plan(0, 0, xy, 0, 1.0, 0.1, 1.0).valid()));
  EXPECT_FALSE((WaypointPath<double, 4>::plan(0, 0, xy, 5, 1.0, 0.1, 1.0).valid()));
  EXPECT_FALSE((WaypointPath<double, 4>::plan(0, 0, xy, 1, 0.0, 0.1, 1.0).valid()));
  EXPECT_FALSE((WaypointPath<double, 4>::plan(0, 0, xy, 1, 1.0, -0.1, 1.0).valid()));
}

TEST(ClosedCurveTest, ACircleStaysOnItsRadiusAtItsSpeedAndEndsWhereItStarted) {
  // r 0.5 from (1, 2) heading 90 deg: the centre 0.5 to the left, at (0.5, 2).
  const auto dut = ClosedCurve<double>::plan(kCircle, 0.5, 2.0, 0.4, 0.3, 1.0, 2.0, kPi / 2.0);
  ASSERT_TRUE(dut.valid());
  EXPECT_NEAR(dut.perimeter(), 2.0 * kPi * 0.5, 1e-9);  // Simpson on a constant |p'| is exact
  // Rest to rest over 2 laps = 6.283 m at v 0.4, a 0.3: 6.283 / 0.4 + 0.4 / 0.3 s.
  EXPECT_NEAR(dut.duration(), 2.0 * kPi / 0.4 + 0.4 / 0.3, 1e-9);
  for (double t = 0.0; t <= dut.duration(); t += 0.05) {
    double x = 0.0;
    double y = 0.0;
    double vx = 0.0;
    double vy = 0.0;
    dut.state_at(t, x, y, vx, vy);
    EXPECT_NEAR(std::hypot(x - 0.5, y - 2.0), 0.5, 1e-9);
    EXPECT_NEAR((x - 0.5) * vx + (y - 2.0) * vy, 0.0, 1e-9);  // tangent
    EXPECT_LE(std::hypot(vx, vy), 0.4 + 1e-12);
  }
  double x = 0.0;
  double y = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  dut.state_at(dut.duration(), x, y, vx, vy);
  EXPECT_NEAR(x, 1.0, 1e-9);
  EXPECT_NEAR(y, 2.0, 1e-9);
  dut.state_at(1e-3, x, y, vx, vy);
  EXPECT_GT(vy, 0.0);  // it leaves along its heading (+y)
}

// A curve's point at arc length arc, in the curve's own scalar.
template <typename Curve, typename Scalar>
std::pair<double, double> point_at(const Curve& curve, Scalar arc) {
  Scalar x{};
  Scalar y{};
  Scalar tx{};
  Scalar ty{};
  curve.point_at_arc(arc, x, y, tx, ty);
  return {x, y};
}

// The board plans in float without an FPU, its table built without a sine and a cosine a point:
// in float the curve is the double one to float's rounding, on every part of every lap (a
// two-term cosine recurrence restarted every 16 points once grew its error 80-fold a restart and
// overflowed the figure-eight's length).
TEST(ClosedCurveTest, InFloatBothCurvesAreTheDoubleOnesToFloatRounding) {
  for (const CurveShape shape : {kCircle, kFigureEight}) {
    for (const double size : {0.4, 1.2, 3.0}) {
      const auto wide = ClosedCurve<double>::plan(shape, size, 2.0, 0.3, 0.5, 0.2, -0.1, 0.7);
      const auto narrow = ClosedCurve<float>::plan(shape, static_cast<float>(size), 2.0F, 0.3F, 0.5F,
                                                   0.2F, -0.1F, 0.7F);
      ASSERT_TRUE(narrow.valid());
      EXPECT_NEAR(narrow.perimeter(), wide.perimeter(), 2e-6 * wide.perimeter()) << shape << " " << size;
      double worst = 0.0;
      for (int k = 0; k <= 1000; ++k) {
        const double arc = 2.0 * wide.perimeter() * k / 1000.0;
        const auto [x, y] = point_at(wide, arc);
        const auto [xf, yf] = point_at(narrow, static_cast<float>(arc));
        worst = std::max(worst, std::hypot(xf - x, yf - y));
      }
      EXPECT_LT(worst, 1e-5 * size) << shape << " " << size;
    }
  }
}

TEST(ClosedCurveTest, AFigureEightIsRunAtAConstantSpeedAlongItsArc) {
  const double size = 1.6;
  const double speed = 0.3;
  const auto dut = ClosedCurve<double>::plan(kFigureEight, size, 1.0, speed, 0.5, 0.0, 0.0, 0.0);
  // Its length by a fine trapezoid sum of |p'(phi)| = a sqrt(cos^2 phi + cos^2 2 phi), a = 0.8.
  double length = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double phi = 2.0 * kPi * (k + 0.5) / n;
    length += 0.8 * std::hypot(std::cos(phi), std::cos(2.0 * phi)) * 2.0 * kPi / n;
  }
  EXPECT_NEAR(dut.perimeter(), length, 1e-7);
  // At the cruise the point moves speed x dt a step, everywhere on the curve.
  const double cruise_from = speed / 0.5 + 0.01;
  const double cruise_to = dut.duration() - speed / 0.5 - 0.01;
  const double dt = 0.01;
  double x0 = 0.0;
  double y0 = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  dut.state_at(cruise_from, x0, y0, vx, vy);
  double worst = 0.0;
  for (double t = cruise_from + dt; t < cruise_to; t += dt) {
    double x = 0.0;
    double y = 0.0;
    dut.state_at(t, x, y, vx, vy);
    // The chord of an arc of length speed dt: shorter by at most (speed dt)^3 kappa^2 / 24.
    worst = std::max(worst, std::abs(std::hypot(x - x0, y - y0) - speed * dt));
    EXPECT_NEAR(std::hypot(vx, vy), speed, 1e-9);
    x0 = x;
    y0 = y;
  }
  EXPECT_LT(worst, 1e-6);
  // It crosses itself at the start half way: phi = pi is the origin again.
  double x = 1.0;
  double y = 1.0;
  double tx = 0.0;
  double ty = 0.0;
  dut.point_at_arc(0.5 * dut.perimeter(), x, y, tx, ty);
  EXPECT_NEAR(x, 0.0, 1e-6);
  EXPECT_NEAR(y, 0.0, 1e-6);
}

TEST(MovingTargetTest, ABoundedTargetBouncesOffTheSidesOfItsBox) {
  // From (0.5, 0) at (1, 0) in [0, 1] x [-1, 1]: at the wall x = 1 after 0.5 s, back at 0.5 at 1 s.
  const MovingTarget<double> dut = {0.5, 0.0, 1.0, 0.0, true, 0.0, 1.0, -1.0, 1.0};
  double x = 0.0;
  double y = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  dut.state_at(1.0, x, y, vx, vy);
  EXPECT_NEAR(x, 0.5, kExactTol);
  EXPECT_NEAR(vx, -1.0, kExactTol);
  dut.state_at(2.25, x, y, vx, vy);  // 2.25 m of travel: 0.5 -> 1 -> 0 -> 0.75
  EXPECT_NEAR(x, 0.75, kExactTol);
  EXPECT_NEAR(vx, 1.0, kExactTol);
  for (double t = 0.0; t < 20.0; t += 0.037) {
    dut.state_at(t, x, y, vx, vy);
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 1.0);
  }
}

TEST(InterceptTest, AStandingTargetIsMetWhenTheMoveToItEnds) {
  const MovingTarget<double> still = {1.0, 0.5, 0.0, 0.0, false, 0, 0, 0, 0};
  const double t = intercept_time(0.0, 0.0, 0.0, 0.0, still, 1.0, 0.8, 20.0, 0.05);
  const auto move = BangBang2D<double>::plan(0.0, 0.0, 0.0, 0.0, 1.0, 0.5, 1.0, 0.8);
  EXPECT_NEAR(t, move.duration(), 0.05 / 1e5);
}

TEST(InterceptTest, AMovingTargetIsMetAtTheEarliestTimeTheRobotCanBeThere) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> vel(-0.4, 0.4);
  for (int c = 0; c < 100; ++c) {
    const MovingTarget<double> target = {pos(rng), pos(rng), vel(rng), vel(rng), false, 0, 0, 0, 0};
    const double t = intercept_time(0.0, 0.0, 0.0, 0.0, target, 1.0, 0.8, 60.0, 0.05);
    ASSERT_GT(t, 0.0);  // a target slower than the robot is always met
    double x = 0.0;
    double y = 0.0;
    double vx = 0.0;
    double vy = 0.0;
    target.state_at(t, x, y, vx, vy);
    EXPECT_LE(BangBang2D<double>::plan(0, 0, 0, 0, x, y, 1.0, 0.8).duration(), t + 1e-12);
    // A little earlier the target's position could not have been reached in time.
    target.state_at(t - 1e-3, x, y, vx, vy);
    EXPECT_GT(BangBang2D<double>::plan(0, 0, 0, 0, x, y, 1.0, 0.8).duration(), t - 1e-3);
  }
}

TEST(InterceptTest, ATargetThatOutrunsTheRobotIsNeverMet) {
  const MovingTarget<double> fast = {0.5, 0.0, 2.0, 0.0, false, 0, 0, 0, 0};
  EXPECT_LT(intercept_time(0.0, 0.0, 0.0, 0.0, fast, 1.0, 0.8, 30.0, 0.05), 0.0);
}

}  // namespace
}  // namespace omni::motion
