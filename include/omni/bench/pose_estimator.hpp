#pragma once
// The pose the bench's motion commands plan from, track and end on: the robot's odometry, or an
// overhead camera (as RoboCup SSL vision) fused with it. The camera samples ground truth (so it
// needs a simulated robot) at its frame times with seeded normal noise, delivers each frame
// latency_s later and loses drop_pct of them. The filter keeps the odometry's short-term motion and
// the camera's long-term position: the estimate is C o X_odometry, C a frame correction; a frame
// captured at t_c moves the estimate at t_c a share `gain` of the way to the frame (position and
// heading, wrapped), C is made again from that, and the odometry since t_c carries it to now, so a
// late frame corrects the present and not the past it shows. docs/motion.md, "Pose source".

#include <cstdint>
#include <deque>
#include <optional>
#include <random>

#include "omni/bench/scenario.hpp"
#include "omni/core/se2.hpp"

namespace omni::bench {

class PoseEstimator {
 public:
  /// seed: the case's; the camera's draws come from RandomStream::kCamera.
  PoseEstimator(PoseSource source, const CameraSpec& camera, std::uint64_t seed);

  /// Starts at the run's first tick: the estimate is the odometry there.
  void start(double t_s, const Pose2& odometry, const std::optional<Pose2>& truth);

  /// After a tick at t_s: the odometry then and (camera) the truth; takes every frame delivered by
  /// t_s. Returns the estimate at t_s.
  const Pose2& update(double t_s, const Pose2& odometry, const std::optional<Pose2>& truth);

  [[nodiscard]] const Pose2& pose() const noexcept { return estimate_; }
  [[nodiscard]] PoseSource source() const noexcept { return source_; }
  /// Camera frames taken and lost (drops, and frames with no truth around their time).
  [[nodiscard]] std::int64_t frames_used() const noexcept { return used_; }
  [[nodiscard]] std::int64_t frames_lost() const noexcept { return lost_; }

 private:
  struct Sample {
    double t_s;
    Pose2 odometry;
    std::optional<Pose2> truth;
  };
  void take_frames(double now_s);
  // The odometry and truth at t_s, linear between the ticks around it; false outside them.
  bool at(double t_s, Pose2& odometry, Pose2& truth) const;

  PoseSource source_;
  CameraSpec camera_;
  std::mt19937_64 rng_;
  std::deque<Sample> history_;
  Pose2 correction_;  // C: estimate = C o odometry
  Pose2 estimate_;
  std::int64_t next_frame_ = 0;
  double t0_s_ = 0.0;
  std::int64_t used_ = 0;
  std::int64_t lost_ = 0;
};

}  // namespace omni::bench
