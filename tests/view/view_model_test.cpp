// omni-view's display-free parts: the projection and the state it draws.

#include "omni/view/view_model.hpp"

#include <gtest/gtest.h>

namespace omni::view {
namespace {

TEST(ProjectionTest, FloorAndScreenRoundTripWithYUp) {
  Projection p;
  p.centre_x_m = 1.0;
  p.centre_y_m = -2.0;
  p.pixels_per_m = 100.0;
  p.region_x_px = 10.0;
  p.region_w_px = 800.0;
  p.region_h_px = 600.0;
  const auto c = p.to_screen(1.0, -2.0);
  EXPECT_DOUBLE_EQ(c[0], 410.0);  // the centre is in the middle of the region
  EXPECT_DOUBLE_EQ(c[1], 300.0);
  const auto up = p.to_screen(1.0, -1.0);
  EXPECT_DOUBLE_EQ(up[1], 200.0);  // +y is up the screen
  const auto right = p.to_screen(1.5, -2.0);
  EXPECT_DOUBLE_EQ(right[0], 460.0);
  const auto back = p.to_floor(123.0, 456.0);
  const auto again = p.to_screen(back[0], back[1]);
  EXPECT_NEAR(again[0], 123.0, 1e-9);
  EXPECT_NEAR(again[1], 456.0, 1e-9);
}

TEST(ProjectionTest, ZoomKeepsThePointUnderTheCursor) {
  Projection p;
  const auto before = p.to_floor(600.0, 100.0);
  p.zoom_about(2.0, 600.0, 100.0);
  EXPECT_DOUBLE_EQ(p.pixels_per_m, 400.0);
  const auto after = p.to_floor(600.0, 100.0);
  EXPECT_NEAR(before[0], after[0], 1e-12);
  EXPECT_NEAR(before[1], after[1], 1e-12);
  p.zoom_about(1e9, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(p.pixels_per_m, 5000.0);  // clamped
}

TEST(ViewModelTest, PwmColourGoesRedForwardAndBlueBackward) {
  const Rgb rest = pwm_colour(0.0);
  EXPECT_EQ(rest.r, rest.b);
  const Rgb fwd = pwm_colour(255.0);
  EXPECT_EQ(fwd.r, 255);
  EXPECT_LT(fwd.b, 60);
  const Rgb back = pwm_colour(-400.0);  // beyond full scale: clamped
  EXPECT_EQ(back.b, 255);
  EXPECT_LT(back.r, 60);
}

TEST(ViewModelTest, StateIntegratesOdometryAndKeepsBoundedHistory) {
  link::RobotInfo info;
  ViewState s(info, 10);
  link::Telemetry t;
  link::TruthSample truth;
  truth.X_WB = {0.5, 0.25, 0.0};
  s.on_tick(t, truth);  // the first tick puts the odometry where the robot is
  EXPECT_DOUBLE_EQ(s.odometry_pose().x, 0.5);
  // Wheels 2 and 3 turn equal and opposite: "forward", -x in the body frame.
  for (int k = 1; k <= 30; ++k) {
    t.counts[1] = 10 * k;
    t.counts[2] = -10 * k;
    t.pwm[1] = 100;
    s.on_tick(t, std::nullopt);
  }
  EXPECT_LT(s.odometry_pose().x, 0.5 - 0.1);
  EXPECT_NEAR(s.odometry_pose().y, 0.25, 1e-9);
  EXPECT_EQ(s.plots().size(), 10u);  // the newest ten
  EXPECT_FLOAT_EQ(s.plots().back().pwm[1], 100.0F);
  EXPECT_GT(s.odometry_trace().size(), 5u);
  EXPECT_EQ(s.truth_trace().size(), 1u);
  EXPECT_EQ(s.ticks(), 31);
  EXPECT_DOUBLE_EQ(s.robot_pose().x, s.odometry_pose().x);  // no truth now: the estimate is drawn
}

TEST(ViewModelTest, ACopyIntegratesOnItsOwn) {
  // The odometry holds its own copy of the kinematics: a copied state needs nothing of the
  // original's (the viewer assigns a fresh state in place at every new run).
  link::RobotInfo info;
  ViewState original(info);
  link::Telemetry t;
  original.on_tick(t, std::nullopt);
  ViewState dut = original;
  t.counts[1] = 100;
  t.counts[2] = -100;
  dut.on_tick(t, std::nullopt);
  EXPECT_LT(dut.odometry_pose().x, -0.01);
  EXPECT_DOUBLE_EQ(original.odometry_pose().x, 0.0);
  EXPECT_EQ(original.ticks(), 1);
}

}  // namespace
}  // namespace omni::view
