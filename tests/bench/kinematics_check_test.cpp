#include "omni/bench/kinematics_check.hpp"

#include <numbers>

#include <gtest/gtest.h>

#include "../support/constants.hpp"

namespace omni::bench {
namespace {

using omni::testing::kExactTol;

TEST(KinematicsCheckTest, PapersCaseRoundTrips) {
  const OmniKinematics kin;
  const KinematicsCheck dut = check_kinematics(kin, {0.5, 0.0, 0.0}, 0.0);
  // The paper's section 4.2: -/+ sin(120 deg) 0.5 / 0.051 = -/+8.4904 rad/s, printed to 0.01.
  EXPECT_NEAR(dut.wheel_speeds_rad_s(1), -8.49, 0.01);
  EXPECT_NEAR(dut.wheel_speeds_rad_s(2), 8.49, 0.01);
  EXPECT_NEAR(dut.twist_recovered_W.vx, 0.5, kExactTol);
  EXPECT_LT(dut.round_trip_error, kExactTol);
  EXPECT_TRUE(dut.printed_wheel_speeds_rad_s.isApprox(dut.wheel_speeds_rad_s, kExactTol));
}

TEST(KinematicsCheckTest, PrintedFormPartsWaysAtNinetyDegrees) {
  const OmniKinematics kin;
  const KinematicsCheck dut = check_kinematics(kin, {0.5, 0.0, 0.3}, std::numbers::pi / 2.0);
  EXPECT_LT(dut.round_trip_error, kExactTol);  // the correct form still round-trips
  // The printed eq. 1 keeps only the R omega term: all three wheels at R omega / r = 0.7647 rad/s.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dut.printed_wheel_speeds_rad_s(i), 0.13 * 0.3 / 0.051, kExactTol);
  }
  // ... and the printed eq. 5 turns that spin the wrong way.
  EXPECT_NEAR(dut.printed_twist_recovered.omega, -0.3, kExactTol);
}

}  // namespace
}  // namespace omni::bench
