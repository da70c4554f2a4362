#include "omni/core/kinematics.hpp"
#include "omni/core/random.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/constants.hpp"

namespace omni {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

using omni::testing::kExactTol;
using omni::testing::kPi;
constexpr double kPaperTol = 0.01;  // the paper prints two decimals
constexpr double kDeg = kPi / 180.0;

TEST(OmniKinematicsTest, Section42InverseGivesThePapersWheelSpeeds) {
  const OmniKinematics dut;
  const WheelVector w = dut.wheel_speeds({0.5, 0.0, 0.0});
  // phi2 = -sin(120 deg) 0.5 / 0.051 = -8.4904; phi3 = -sin(240 deg) 0.5 / 0.051 = +8.4904.
  EXPECT_NEAR(w(0), 0.0, kPaperTol);
  EXPECT_NEAR(w(1), -8.49, kPaperTol);
  EXPECT_NEAR(w(2), 8.49, kPaperTol);
}

TEST(OmniKinematicsTest, Section42ForwardRecoversTheTwist) {
  const OmniKinematics dut;
  const Twist2 t = dut.body_twist(WheelVector(0.0, -8.49, 8.49));
  // vx = 0.051 (8.49 + 8.49) / sqrt(3) = 0.49998.
  EXPECT_NEAR(t.vx, 0.5, 1e-3);
  EXPECT_NEAR(t.vy, 0.0, kExactTol);
  EXPECT_NEAR(t.omega, 0.0, kExactTol);
}

TEST(OmniKinematicsTest, PapersForwardTestDrivesAlongMinusX) {
  // Fig. 9's wheel speeds (0, 10, -10) rad/s: vx = 0.051 (-10 - 10) / sqrt(3) = -0.5889 m/s.
  const OmniKinematics dut;
  const Twist2 t = dut.body_twist(WheelVector(0.0, 10.0, -10.0));
  EXPECT_NEAR(t.vx, -0.051 * 20.0 / std::sqrt(3.0), kExactTol);
  EXPECT_NEAR(t.vy, 0.0, kExactTol);
  EXPECT_NEAR(t.omega, 0.0, kExactTol);
}

TEST(OmniKinematicsTest, EqualWheelSpeedsSpinCounterClockwise) {
  // All wheels at w: omega = r w / R (eq. 5 with the corrected sign) = 0.051 * 10 / 0.13.
  const OmniKinematics dut;
  const Twist2 t = dut.body_twist(WheelVector(10.0, 10.0, 10.0));
  EXPECT_NEAR(t.omega, 0.051 * 10.0 / 0.13, kExactTol);
  EXPECT_NEAR(t.vx, 0.0, kExactTol);
  EXPECT_NEAR(t.vy, 0.0, kExactTol);
}

TEST(OmniKinematicsTest, ForwardMatrixMatchesThePapersInverseForm) {
  // r A^-1 with A^-1 = [[0, -1/sqrt3, 1/sqrt3], [2/3, -1/3, -1/3], [1/(3R), 1/(3R), 1/(3R)]].
  const OmniKinematics dut;
  const double r = 0.051;
  const double R = 0.13;
  const double s3 = std::sqrt(3.0);
  Eigen::Matrix3d expected;
  expected << 0.0, -1.0 / s3, 1.0 / s3, 2.0 / 3.0, -1.0 / 3.0, -1.0 / 3.0, 1.0 / (3 * R),
      1.0 / (3 * R), 1.0 / (3 * R);
  expected *= r;
  EXPECT_TRUE(dut.forward_matrix().isApprox(expected, kExactTol));
}

TEST(OmniKinematicsTest, InverseOfForwardIsIdentityForRandomTwistsAndHeadings) {
  const OmniKinematics dut;
  std::mt19937_64 rng(20261214);
  const auto speed = [](std::mt19937_64& draw) { return uniform(draw, -2.0, 2.0); };
  const auto spin = [](std::mt19937_64& draw) { return uniform(draw, -8.0, 8.0); };
  const auto heading = [](std::mt19937_64& draw) { return uniform(draw, -kPi, kPi); };
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const Twist2 twist_W{speed(rng), speed(rng), spin(rng)};
    const double theta = heading(rng);
    const WheelVector w = dut.wheel_speeds_from_world(twist_W, theta);
    const Twist2 back = body_to_world(dut.body_twist(w), theta);
    worst = std::max(worst, (back.vector() - twist_W.vector()).cwiseAbs().maxCoeff());
    const WheelVector w_again = dut.wheel_speeds(dut.body_twist(w));
    worst = std::max(worst, (w_again - w).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, kExactTol);
}

TEST(OmniKinematicsTest, WorldFormRotatesTheTwistIntoTheBody) {
  // At heading 90 deg a world-x velocity is a body -y velocity.
  const OmniKinematics dut;
  const WheelVector from_world = dut.wheel_speeds_from_world({0.5, 0.0, 0.0}, kPi / 2.0);
  const WheelVector from_body = dut.wheel_speeds({0.0, -0.5, 0.0});
  EXPECT_TRUE(from_world.isApprox(from_body, kExactTol));
}

TEST(OmniKinematicsTest, PerWheelRadiiScaleEachWheelAndStayExact) {
  OmniGeometry g;
  g.wheel_radii_m = {0.051, 0.051 * 1.01, 0.051 * 0.99};
  const OmniKinematics dut(g);
  const OmniKinematics nominal;
  const WheelVector w = dut.wheel_speeds({0.3, -0.2, 1.0});
  const WheelVector w0 = nominal.wheel_speeds({0.3, -0.2, 1.0});
  EXPECT_NEAR(w(0), w0(0), kExactTol);
  EXPECT_NEAR(w(1), w0(1) / 1.01, kExactTol);  // a larger wheel turns slower for the same motion
  EXPECT_NEAR(w(2), w0(2) / 0.99, kExactTol);
  const Twist2 back = dut.body_twist(w);
  EXPECT_NEAR(back.vx, 0.3, kExactTol);
  EXPECT_NEAR(back.vy, -0.2, kExactTol);
  EXPECT_NEAR(back.omega, 1.0, kExactTol);
}

TEST(OmniKinematicsTest, MountOffsetTiltsTheDriveDirection) {
  OmniGeometry g;
  g.mount_offsets_rad = {0.0, 1.0 * kDeg, 0.0};
  const OmniKinematics dut(g);
  // Wheel 2's row: (1/r)(-sin(121 deg), cos(121 deg), R cos(1 deg)).
  EXPECT_NEAR(dut.inverse_matrix()(1, 0), -std::sin(121.0 * kDeg) / 0.051, kExactTol);
  EXPECT_NEAR(dut.inverse_matrix()(1, 1), std::cos(121.0 * kDeg) / 0.051, kExactTol);
  EXPECT_NEAR(dut.inverse_matrix()(1, 2), 0.13 * std::cos(1.0 * kDeg) / 0.051, kExactTol);
  EXPECT_TRUE((dut.inverse_matrix() * dut.forward_matrix()).isIdentity(kExactTol));
}

TEST(PaperPrintedTest, MatchesTheCorrectFormAtHeadingZero) {
  const OmniKinematics correct;
  const OmniGeometry g;
  std::mt19937_64 rng(3);
  const auto u = [](std::mt19937_64& draw) { return uniform(draw, -1.0, 1.0); };
  for (int k = 0; k < 100; ++k) {
    const Twist2 t{u(rng), u(rng), 0.0};
    EXPECT_TRUE(paper_printed::wheel_speeds(g, t, 0.0)
                    .isApprox(correct.wheel_speeds_from_world(t, 0.0), kExactTol));
  }
  const WheelVector w = paper_printed::wheel_speeds(g, {0.5, 0.0, 0.0}, 0.0);
  // The paper's section 4.2 numbers: -/+ sin(120 deg) 0.5 / 0.051 = -/+8.4904 rad/s.
  EXPECT_NEAR(w(1), -8.49, kPaperTol);
  EXPECT_NEAR(w(2), 8.49, kPaperTol);
  const Twist2 back = paper_printed::body_twist(g, w);
  EXPECT_NEAR(back.vx, 0.5, kExactTol);
  EXPECT_NEAR(back.vy, 0.0, kExactTol);
}

TEST(PaperPrintedTest, DiffersFromTheCorrectFormAtNinetyDegrees) {
  const OmniKinematics correct;
  const OmniGeometry g;
  const Twist2 t{0.5, 0.0, 0.0};
  const WheelVector printed = paper_printed::wheel_speeds(g, t, kPi / 2.0);
  const WheelVector right = correct.wheel_speeds_from_world(t, kPi / 2.0);
  // diag(cos 90, cos 90, 1) zeroes the translation: no wheel turns at all.
  EXPECT_NEAR(printed.norm(), 0.0, kExactTol);
  // The correct form: body twist (0, -0.5, 0), phi1 = cos(0)(-0.5)/r = -9.80 rad/s.
  EXPECT_NEAR(right(0), -0.5 / 0.051, kExactTol);
  EXPECT_GT((printed - right).norm(), 10.0);  // |right| = (0.5 / 0.051) sqrt(1 + 2 x 0.25) = 12.01
}

TEST(PaperPrintedTest, EquationFiveHasTheOppositeSign) {
  const OmniGeometry g;
  const OmniKinematics correct;
  const WheelVector spin(10.0, 10.0, 10.0);
  EXPECT_NEAR(paper_printed::body_twist(g, spin).omega, -correct.body_twist(spin).omega,
              kExactTol);
}

// --- validation: every rule refuses its bad input with a message naming the field and range ---

void expect_refused(const OmniGeometry& g, const std::string& field, const std::string& range) {
  try {
    validate(g);
    ADD_FAILURE() << "accepted a geometry with a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(field), HasSubstr(range)));
  }
  EXPECT_THROW(OmniKinematics{g}, std::invalid_argument);
}

TEST(OmniGeometryTest, DefaultIsValid) { EXPECT_NO_THROW(validate(OmniGeometry{})); }

TEST(OmniGeometryTest, RefusesNonPositiveWheelRadius) {
  OmniGeometry g;
  g.wheel_radius_m = -0.051;
  expect_refused(g, "geometry.wheel_radius_m = -0.051", "(0, 1] m");
  g.wheel_radius_m = 0.0;
  expect_refused(g, "geometry.wheel_radius_m = 0", "(0, 1] m");
}

TEST(OmniGeometryTest, RefusesNanAndHugeRadii) {
  OmniGeometry g;
  g.wheel_radius_m = std::numeric_limits<double>::quiet_NaN();
  expect_refused(g, "geometry.wheel_radius_m = nan", "(0, 1] m");
  g = {};
  g.base_radius_m = 11.0;
  expect_refused(g, "geometry.base_radius_m = 11", "(0, 10] m");
  g = {};
  g.base_radius_m = std::numeric_limits<double>::infinity();
  expect_refused(g, "geometry.base_radius_m = inf", "(0, 10] m");
}

TEST(OmniGeometryTest, RefusesBadPerWheelRadius) {
  OmniGeometry g;
  g.wheel_radii_m = {0.05, -0.05, 0.05};
  expect_refused(g, "geometry.wheel_radii_m[1] = -0.05", "(0, 1] m");
}

TEST(OmniGeometryTest, RefusesNonFiniteAngle) {
  OmniGeometry g;
  g.wheel_angles_rad[2] = std::numeric_limits<double>::quiet_NaN();
  expect_refused(g, "geometry.wheel_angles_rad[2] = nan", "must be in [-6.283185307179586, 6.283185307179586] rad");
}

TEST(OmniGeometryTest, RefusesDuplicateAngles) {
  OmniGeometry g;
  g.wheel_angles_rad = {0.0, 2.0, 2.0};
  expect_refused(g, "geometry.wheel_angles_rad[2] = 2", "at least 1 deg");
  // The same position one turn apart is a duplicate too.
  g.wheel_angles_rad = {0.0, 2.0, 2.0 - 2.0 * kPi};  // the same direction, one turn round
  expect_refused(g, "geometry.wheel_angles_rad[2]", "at least 1 deg");
}

TEST(OmniGeometryTest, RefusesIllConditionedLayout) {
  OmniGeometry g;
  g.wheel_angles_rad = {0.0, 2.0 * kDeg, 4.0 * kDeg};  // distinct, but all on one side
  expect_refused(g, "geometry.wheel_angles_rad", "condition number");
}

TEST(OmniGeometryTest, RefusesLargeMountOffset) {
  OmniGeometry g;
  g.mount_offsets_rad = {0.0, 0.0, 0.2};
  expect_refused(g, "geometry.mount_offsets_rad[2] = 0.2", "[-0.1745, 0.1745] rad");
}

}  // namespace
}  // namespace omni
