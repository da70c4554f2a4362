#include "omni/core/se2.hpp"
#include "omni/core/random.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../support/constants.hpp"

namespace omni {
namespace {

using omni::testing::kExactTol;
using omni::testing::kPi;
constexpr double kIntegratedTol = 1e-9;

void expect_pose_near(const Pose2& actual, const Pose2& expected, double tol) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.theta, expected.theta, tol);
}

// End pose of a constant body twist (vx, vy, w), w != 0, held for t from X0, derived from the
// instantaneous centre of rotation: in the start body frame the centre is c = (-vy/w, vx/w), and the
// body origin turns about c by w t, so p(t) = c + Rot(w t)(-c).
Pose2 arc_end(const Pose2& X0, const Twist2& v, double t) {
  const double cx = -v.vy / v.omega;
  const double cy = v.vx / v.omega;
  const double a = v.omega * t;
  const double px = cx + std::cos(a) * (-cx) - std::sin(a) * (-cy);
  const double py = cy + std::sin(a) * (-cx) + std::cos(a) * (-cy);
  const double c0 = std::cos(X0.theta);
  const double s0 = std::sin(X0.theta);
  return {X0.x + c0 * px - s0 * py, X0.y + s0 * px + c0 * py, X0.theta + a};
}

TEST(Se2Test, WrapAngleMapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3.0 * kPi / 2.0), -kPi / 2.0, kExactTol);   // 3 pi/2 - 2 pi
  EXPECT_NEAR(wrap_angle(-3.0 * kPi / 2.0), kPi / 2.0, kExactTol);   // -3 pi/2 + 2 pi
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);    // pi stays pi
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);   // -pi maps to +pi
  EXPECT_NEAR(wrap_angle(10.0 * kPi + 0.25), 0.25, 1e-12);  // five whole turns off
}

TEST(Se2Test, BodyToWorldAtQuarterTurnRotatesForwardOntoY) {
  // Heading 90 deg: body x points along world y; body y along world -x (eqs. 6-7).
  const Twist2 twist_W = body_to_world({1.0, 2.0, 0.3}, kPi / 2.0);
  EXPECT_NEAR(twist_W.vx, -2.0, kExactTol);
  EXPECT_NEAR(twist_W.vy, 1.0, kExactTol);
  EXPECT_DOUBLE_EQ(twist_W.omega, 0.3);
}

TEST(Se2Test, WorldToBodyInvertsBodyToWorld) {
  std::mt19937_64 rng(7);
  const auto u = [](std::mt19937_64& draw) { return uniform(draw, -5.0, 5.0); };
  for (int k = 0; k < 1000; ++k) {
    const Twist2 twist_B{u(rng), u(rng), u(rng)};
    const double theta = u(rng);
    const Twist2 back = world_to_body(body_to_world(twist_B, theta), theta);
    EXPECT_NEAR(back.vx, twist_B.vx, kExactTol);
    EXPECT_NEAR(back.vy, twist_B.vy, kExactTol);
    EXPECT_EQ(back.omega, twist_B.omega);
  }
}

TEST(Se2Test, ComposeWithInverseIsIdentity) {
  const Pose2 X_AB{1.5, -0.7, 2.1};
  expect_pose_near(compose(X_AB, inverse(X_AB)), {}, kExactTol);
  expect_pose_near(compose(inverse(X_AB), X_AB), {}, kExactTol);
}

TEST(Se2Test, ComposeTranslatesInTheRotatedFrame) {
  // A at heading 90 deg, then 1 m forward in A's frame: world +y.
  expect_pose_near(compose({2.0, 3.0, kPi / 2.0}, {1.0, 0.0, 0.0}), {2.0, 4.0, kPi / 2.0},
                   kExactTol);
}

TEST(Se2Test, StraightTwistMovesAlongHeading) {
  const Pose2 end = integrate({1.0, 1.0, kPi / 4.0}, {2.0, 0.0, 0.0}, 0.5);
  // 1 m along 45 deg: +sqrt(1/2) in x and y.
  expect_pose_near(end, {1.0 + std::sqrt(0.5), 1.0 + std::sqrt(0.5), kPi / 4.0}, kExactTol);
}

TEST(Se2Test, ConstantTwistMatchesClosedFormArcWhateverTheStepCount) {
  const Pose2 X0{0.3, -1.2, 0.8};
  const Twist2 twist_B{0.7, -0.4, 1.3};
  const double t = 4.0;  // more than three quarters of a turn
  const Pose2 expected = arc_end(X0, twist_B, t);
  for (const int steps : {1, 3, 10, 1000, 100000}) {
    Pose2 X = X0;
    const double h = t / steps;
    for (int k = 0; k < steps; ++k) {
      X = integrate(X, twist_B, h);
    }
    SCOPED_TRACE(steps);
    expect_pose_near(X, expected, kIntegratedTol);
  }
}

TEST(Se2Test, BothBranchesOfTheExponentialMatchTheArcAtTheSwitch) {
  // exp_twist switches from the exact formula to a series at |phi| = 1e-4; on either side it must
  // agree with the centre-of-rotation arc. The arc itself cancels terms of size |v| / omega = 1e4,
  // so it is good to about 1e4 * 1e-16 = 1e-12.
  for (const double omega : {0.99999e-4, 1.00001e-4, -0.99999e-4, -1.00001e-4}) {
    const Twist2 twist_B{1.0, 0.5, omega};
    const Pose2 end = exp_twist(twist_B, 1.0);
    const Pose2 arc = arc_end({}, twist_B, 1.0);
    SCOPED_TRACE(omega);
    EXPECT_NEAR(end.x, arc.x, 1e-11);
    EXPECT_NEAR(end.y, arc.y, 1e-11);
    EXPECT_EQ(end.theta, omega);
  }
}

TEST(Se2Test, TinyRotationMatchesArc) {
  const Twist2 twist_B{1.0, -2.0, 3e-7};
  const Pose2 end = exp_twist(twist_B, 2.0);
  const Pose2 arc = arc_end({}, twist_B, 2.0);
  EXPECT_NEAR(end.x, arc.x, 1e-7);  // the arc formula itself loses digits at tiny omega
  EXPECT_NEAR(end.y, arc.y, 1e-7);
  // First order: x = vx t - vy t (w t / 2) = 2 - (-4)(3e-7) = 2 + 1.2e-6.
  EXPECT_NEAR(end.x, 2.0 + 1.2e-6, 1e-12);
}

}  // namespace
}  // namespace omni
