// The pose source: the odometry passed through; the camera fused with it, which pulls an odometry
// that drifts back onto the truth, keeps its noise well under the camera's own, counts its lost
// frames, draws the same frames for the same seed, and is refused on a robot without ground truth.
#include "omni/bench/pose_estimator.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "omni/bench/experiment.hpp"
#include "omni/link/sim_link.hpp"
#include "../support/constants.hpp"
#include "../support/stub_link.hpp"

namespace omni::bench {
namespace {

using omni::testing::kTickS;

TEST(PoseEstimatorTest, TheOdometrySourceIsTheOdometry) {
  PoseEstimator dut(PoseSource::kOdometry, CameraSpec{}, 1);
  dut.start(0.0, {1, 2, 3}, std::nullopt);
  EXPECT_EQ(dut.update(kTickS, {1.5, 2, 3}, Pose2{9, 9, 9}).x, 1.5);
  EXPECT_EQ(dut.frames_used(), 0);
}

// A robot moving at 0.3 m/s along x whose odometry reads 5 % long and sees a turn of 0.02 rad/s that
// is not there: the fused estimate stays on the truth, the odometry does not.
TEST(PoseEstimatorTest, TheCameraHoldsADriftingOdometryOnTheTruth) {
  CameraSpec camera;  // 60 Hz, 3 mm, 0.5 deg, 30 ms, 1 % lost, gain 0.2
  PoseEstimator dut(PoseSource::kCamera, camera, 7);
  dut.start(0.0, {}, Pose2{});
  double worst = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  Pose2 odometry;
  Pose2 truth;
  for (int k = 1; k <= 2000; ++k) {  // 30 s
    const double t = k * kTickS;
    truth = {0.3 * t, 0.0, 0.0};
    odometry = integrate(odometry, {1.05 * 0.3, 0.0, 0.02}, kTickS);  // its own way of seeing it
    const Pose2 est = dut.update(t, odometry, truth);
    if (t > 2.0) {  // after the first frames have pulled it in
      const double e = std::hypot(est.x - truth.x, est.y - truth.y);
      worst = std::max(worst, e);
      sum_sq += e * e;
      ++n;
    }
  }
  EXPECT_GT(std::hypot(odometry.x - truth.x, odometry.y - truth.y), 0.5);  // the odometry is lost
  EXPECT_LT(worst, 0.007);                   // observed 4.8 mm
  EXPECT_LT(std::sqrt(sum_sq / n), 0.003);   // observed 2.1 mm: half the camera's own 4.2 mm
                                             // (3 mm on x and on y)
  EXPECT_NEAR(dut.pose().theta, 0.0, 0.01);  // the odometry's heading is 0.6 rad off by now
  // 30 s of 60 Hz frames, 30 ms late: about 1798 delivered, 1 % of them lost.
  EXPECT_NEAR(static_cast<double>(dut.frames_used() + dut.frames_lost()), 1798.0, 2.0);
  EXPECT_GT(dut.frames_lost(), 5);
  EXPECT_LT(dut.frames_lost(), 40);
}

TEST(PoseEstimatorTest, TheSameSeedDrawsTheSameFramesAndAnotherOthers) {
  const auto run = [](std::uint64_t seed) {
    PoseEstimator dut(PoseSource::kCamera, CameraSpec{}, seed);
    dut.start(0.0, {}, Pose2{});
    for (int k = 1; k <= 200; ++k) {
      (void)dut.update(k * kTickS, {0.01 * k, 0, 0}, Pose2{0.01 * k, 0, 0});
    }
    return dut.pose();
  };
  EXPECT_EQ(run(3).x, run(3).x);
  EXPECT_EQ(run(3).theta, run(3).theta);
  EXPECT_NE(run(3).x, run(4).x);
}

TEST(PoseEstimatorTest, FramesWithNoTruthAroundThemAreLost) {
  CameraSpec camera;
  camera.drop_pct = 0.0;
  PoseEstimator dut(PoseSource::kCamera, camera, 1);
  dut.start(0.0, {}, std::nullopt);
  for (int k = 1; k <= 100; ++k) {
    (void)dut.update(k * kTickS, {}, std::nullopt);
  }
  EXPECT_EQ(dut.frames_used(), 0);
  EXPECT_GT(dut.frames_lost(), 80);
  EXPECT_EQ(dut.pose().x, 0.0);
}

Scenario camera_goto() {
  Scenario s;
  s.name = "c";
  s.pose_source = PoseSource::kCamera;
  Segment go;
  go.command = CommandKind::kGoto;
  go.motion.x_m = 0.5;
  go.until.kind = EndKind::kReached;
  go.until.timeout_s = 20.0;
  s.sequence = {go};
  return s;
}

TEST(PoseEstimatorTest, ACameraRunOnARobotWithoutGroundTruthIsRefused) {
  ScenarioOptions options;
  options.motion = MotionSetup{};
  link::RobotInfo info;
  info.simulated = false;
  info.source = "omni-bridge";
  const LinkFactory make = [&info](const Case&, std::uint64_t) {
    return std::unique_ptr<link::RobotLink>(new testing::SilentLink(info));
  };
  try {
    (void)run_scenario(camera_goto(), make, 1, options);
    FAIL() << "a camera ran on a robot with no ground truth";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose_source camera samples ground truth"), std::string::npos)
        << e.what();
  }
}

TEST(PoseEstimatorTest, ACameraGotoEndsNearerTheGoalOnTheFloorThanAnOdometryOne) {
  // The robot as built (a wheel 1.1 % large, one as much small): its odometry misjudges the floor.
  plant::RobotConfig robot;
  robot.tolerances.wheel_radius_scale = {1.0, 1.011, 0.989};
  const LinkFactory make = [&robot](const Case&, std::uint64_t seed) {
    plant::RobotConfig config = robot;
    config.sim.seed = seed;
    return std::unique_ptr<link::RobotLink>(new link::SimLink(config));
  };
  ScenarioOptions options;
  options.motion = MotionSetup{};
  Scenario with_odometry = camera_goto();
  with_odometry.pose_source = PoseSource::kOdometry;
  with_odometry.sequence[0].motion.y_m = 1.0;
  Scenario with_camera = with_odometry;
  with_camera.pose_source = PoseSource::kCamera;
  const Metrics odo = run_scenario(with_odometry, make, 1, options).cases[0].metrics;
  const Metrics cam = run_scenario(with_camera, make, 1, options).cases[0].metrics;
  EXPECT_LT(cam.get("tracking.final_position_error_m"), 0.015);
  EXPECT_GT(odo.get("tracking.final_position_error_m"), 2.0 * cam.get("tracking.final_position_error_m"));
}

}  // namespace
}  // namespace omni::bench
