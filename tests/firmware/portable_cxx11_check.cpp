// Compiled as C++11 with -fno-exceptions -fno-rtti -nostdinc++ (tests/CMakeLists.txt): the firmware
// headers must build as the Arduino sketch builds them. The run then checks a few results in float,
// the Arduino's type, and returns non-zero on a mismatch.

#include <math.h>
#include <stdint.h>

#include "omni/firmware/dead_reckoning.hpp"
#include "omni/firmware/firmware_core.hpp"
#include "omni/firmware/messages.hpp"
#include "omni/firmware/portable.hpp"
#include "omni/firmware/serial_codec.hpp"
#include "omni/firmware/speed_estimator.hpp"
#include "omni/firmware/twist_map.hpp"
#include "omni/firmware/velocity_pi.hpp"
#include "omni/motion/bang_bang.hpp"
#include "omni/motion/follower.hpp"
#include "omni/motion/path.hpp"
#include "omni/motion/pose_trajectory.hpp"
#include "omni/motion/settings.hpp"
// A controller of one's own, as the example project writes it (examples/own-controller), under the
// same rules: it compiles into the sketch as it is.
#include "pi_feedforward.hpp"

namespace fw = omni::firmware;

static int failures = 0;

static void expect_near(float actual, float expected, float tol) {
  if (fabsf(actual - expected) > tol) {
    ++failures;
  }
}

int main() {
  fw::VelocityPi<float>::Config config;
  if (fw::VelocityPi<float>::check(config) != fw::PiConfigError::kNone) {
    return 1;
  }
  fw::VelocityPi<float> pi(config);
  expect_near(pi.step(15.0f, 0.0f), 6.0f, 1e-5f);  // 0.1 * 15 + 0.3 * 15
  expect_near(pi.step(15.0f, 2.0f), 9.7f, 1e-5f);  // 6 - 0.2 + 3.9

  fw::SpeedEstimator<float, int16_t> estimator(550.0f, 0.015f, static_cast<int16_t>(32767));
  expect_near(estimator.update(static_cast<int16_t>(-32768)), 0.761598f, 1e-5f);

  fw::TwistMap<float> map = {{{0.0f, 1.0f / 0.051f, 0.13f / 0.051f},
                              {-0.8660254f / 0.051f, -0.5f / 0.051f, 0.13f / 0.051f},
                              {0.8660254f / 0.051f, -0.5f / 0.051f, 0.13f / 0.051f}}};
  float wheels[3];
  map.apply(0.5f, 0.0f, 0.0f, wheels);
  expect_near(wheels[1], -8.490445f, 1e-4f);  // the paper's section 4.2: -0.4330127 / 0.051
  expect_near(wheels[2], 8.490445f, 1e-4f);

  // The whole loop over a HAL that does nothing, in float, as on the Arduino.
  struct NullHal {
    int32_t c;
    void read_counts(int32_t counts[3]) { counts[0] = counts[1] = counts[2] = c; }
    void write_pwm(const int16_t pwm[3]) { c += pwm[0] > 0 ? 1 : 0; }
    uint32_t micros() { return 0; }
    float battery_v() { return 12.0f; }
  };
  NullHal hal = {0};
  fw::FirmwareConfig<float> fc;
  fc.twist_map = map;
  if (fw::FirmwareCore<float, NullHal>::check(fc) != fw::FirmwareConfigError::kNone) {
    return 3;
  }
  fw::FirmwareCore<float, NullHal> core(fc, hal);
  fw::Command<float> cmd;
  cmd.mode = fw::Mode::kWheelSpeeds;
  cmd.values[0] = 15.0f;
  if (core.on_command(cmd) != fw::CommandStatus::kAccepted) {
    return 4;
  }
  core.tick();
  if (core.telemetry().pwm[0] != 6) {  // round(0.1 * 15 + 0.3 * 15)
    ++failures;
  }

  // The serial codec, both ways, in float.
  uint8_t wire[fw::serial::kMaxEncoded];
  const int n = fw::serial::encode_command(cmd, wire);
  fw::serial::FrameDecoder decoder;
  bool framed = false;
  for (int i = 0; i < n; ++i) {
    framed = decoder.feed(wire[i]);
  }
  fw::Command<float> back;
  if (!framed || !fw::serial::decode_command(decoder.payload(), decoder.payload_size(), back) ||
      back.values[0] != 15.0f) {
    ++failures;
  }
  // omni::motion under the same rules, in float: 1 m from rest at v 1, a 0.8 is a triangle of
  // 2 sqrt(1 / 0.8) = 2.236 s; the diagonal of the same length takes as long.
  const omni::motion::BangBang1D<float> line = omni::motion::BangBang1D<float>::plan(0.0f, 0.0f, 1.0f, 1.0f, 0.8f);
  expect_near(line.duration(), 2.2360680f, 1e-5f);
  expect_near(line.position(line.duration()), 1.0f, 1e-5f);
  const omni::motion::BangBang2D<float> diagonal =
      omni::motion::BangBang2D<float>::plan(0.0f, 0.0f, 0.0f, 0.0f, 0.70710678f, 0.70710678f, 1.0f, 0.8f);
  expect_near(diagonal.duration(), 2.2360680f, 1e-4f);
  // The path, the curves and the intercept in float: 1 m along x from rest to rest is the same
  // triangle; a circle of r 0.5 is pi m a lap; a standing target at (1, 0) is met when that move ends.
  const float xy[1][2] = {{1.0f, 0.0f}};
  const omni::motion::WaypointPath<float, 4> path =
      omni::motion::WaypointPath<float, 4>::plan(0.0f, 0.0f, xy, 1, 1.0f, 0.2f, 0.8f);
  expect_near(path.duration(), 2.2360680f, 1e-5f);
  const omni::motion::ClosedCurve<float, 64> circle =
      omni::motion::ClosedCurve<float, 64>::plan(omni::motion::kCircle, 0.5f, 1.0f, 0.3f, 0.5f, 0.0f, 0.0f, 0.0f);
  expect_near(circle.perimeter(), 3.14159265f, 1e-4f);
  const omni::motion::MovingTarget<float> still = {1.0f, 0.0f, 0.0f, 0.0f, false, 0.0f, 0.0f, 0.0f, 0.0f};
  expect_near(omni::motion::intercept_time(0.0f, 0.0f, 0.0f, 0.0f, still, 1.0f, 0.8f, 10.0f, 0.05f),
              2.2360680f, 1e-4f);
  const omni::motion::Settings settings;
  const omni::motion::PoseTrajectory<float> pose = omni::motion::PoseTrajectory<float>::plan(
      omni::motion::State2<float>{0.0f, 0.0f, 0.0f}, omni::motion::State2<float>{0.0f, 0.0f, 0.0f},
      omni::motion::State2<float>{1.0f, 0.0f, 0.0f},
      omni::motion::Limits<float>{1.0f, 0.8f, static_cast<float>(settings.top_turn_rate_rad_s), 6.0f});
  expect_near(pose.duration(), 2.2360680f, 1e-4f);
  // The onboard goto in float: the core takes it with motion settings, and the first tick's
  // reference is still at the start (the pose the plan began from).
  fc.motion = settings.follower<float>(fc.period_s);
  fw::FirmwareCore<float, NullHal> mover(fc, hal);
  if (!mover.set_pose(0.5f, 0.0f, 0.0f) ||
      mover.on_command(fw::make_command(fw::Mode::kGoto, 1.5f, 0.0f, 0.0f, 1)) != fw::CommandStatus::kAccepted) {
    return 5;
  }
  mover.tick();
  if (mover.telemetry().motion_state != fw::MotionState::kFollowing) {
    ++failures;
  }
  expect_near(mover.telemetry().reference[0], 0.5f, 1e-3f);
  // The example's PI with feedforward in the loop, in float: the first sample is the PI's
  // 0.1 * 15 + 0.3 * 15 = 6 plus the feedforward 2 * 15 = 30.
  static PiFeedforward<float> feedforward(2.0f);
  fw::FirmwareCore<float, NullHal> own(fc, hal, &feedforward);
  if (own.on_command(cmd) != fw::CommandStatus::kAccepted) {
    return 6;
  }
  own.tick();
  if (own.telemetry().pwm[0] != 36) {
    ++failures;
  }
  return failures == 0 ? 0 : 2;
}
