#pragma once
// A motion segment's reference and its tracker, as the bench runs them ("offboard", as RoboCup SSL
// teams do): planned from the robot's estimated pose when the segment starts (omni::motion's plans,
// path and curves), followed every tick by omni::motion::track, and for a goal or an intercept
// planned again from the estimate when the reference has run away from it. docs/motion.md.

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "omni/bench/scenario.hpp"
#include "omni/core/se2.hpp"
#include "omni/motion/follower.hpp"
#include "omni/motion/path.hpp"
#include "omni/motion/settings.hpp"

namespace omni::bench {

/// What the bench's tracker needs of the robot besides its motion settings.
struct MotionSetup {
  motion::Settings settings;
  int pwm_limit = 255;  ///< the firmware's |PWM| limit: the tracking metrics time the wheels there
};

/// Where a motion segment's reference is at a tick, as the run records it.
struct MotionSample {
  Pose2 reference;     ///< the reference pose at the tick (world frame)
  Pose2 goal;          ///< where the reference ends (an intercept: the meeting point planned last)
  Pose2 estimate;      ///< the pose the tracker had at the tick (the pose source's: docs/motion.md)
  std::optional<std::array<double, 2>> target;  ///< an intercept's target at the tick, m
  double plan_time_s = 0.0;  ///< the first plan's duration (time-optimal under the limits)
  int replans = 0;           ///< plans made again from the estimate so far
  bool at_pwm_limit = false; ///< some wheel's |PWM| was at the firmware's limit this tick
  /// The rest of the plan from this tick to its end, (x, y) m, world frame, when the run was asked
  /// for it (RunOptions::plan_ahead_points: omni-view draws it); null otherwise, and onboard once
  /// the robot has planned again (its new plan is not on the wire).
  std::shared_ptr<const std::vector<std::array<double, 2>>> ahead;
};

class MotionReference {
 public:
  /// Horizon and grid of the intercept search, s.
  static constexpr double kInterceptHorizonS = 60.0;
  static constexpr double kInterceptStepS = 0.05;

  /// Plans seg (a motion command) from the estimated pose `start` at the segment's start, under
  /// setup's limits, for a firmware that holds each twist period_s.
  MotionReference(const Segment& seg, const Pose2& start, const MotionSetup& setup, double period_s);

  /// The body twist to send for the hold that starts t_s after the segment's start, with the
  /// estimated pose then. A goto or an intercept whose reference is more than replan_threshold_m
  /// from the estimate is planned again from the estimate (at the reference's velocity) first, and
  /// so is an intercept whose plan has run out without the target.
  [[nodiscard]] Twist2 command(double t_s, const Pose2& estimate);

  /// The reference as the run records it at t_s.
  [[nodiscard]] MotionSample sample(double t_s) const;

  /// The reference's positions from t_s to its end, at `points` (at least 2) instants evenly apart:
  /// the first the reference at t_s, the last its end. A hold, or a reference that has ended,
  /// gives its one point.
  [[nodiscard]] std::vector<std::array<double, 2>> ahead(double t_s, std::size_t points) const;

  /// Whether the segment has reached its goal at t_s with the estimate there: the reference has
  /// ended and the estimate is within the tolerance of its end; an intercept as soon as the
  /// estimate is within tolerance.position_m of the target.
  [[nodiscard]] bool reached(double t_s, const Pose2& estimate) const;

  /// Whether the estimate is within the tolerance of the reference's end (a goal, a path's last
  /// waypoint, a curve's end): reached() once the reference has ended.
  [[nodiscard]] bool within(const Pose2& estimate) const;

  /// False when the plan could not be made (an intercept with no meeting point within the
  /// horizon): the reference then holds the start pose.
  [[nodiscard]] bool planned() const noexcept { return planned_; }

  /// The portable follower behind it (the firmware's, onboard).
  [[nodiscard]] const motion::Follower<double, kMaxWaypoints>& follower() const noexcept { return follower_; }

 private:
  bool plan_intercept(const motion::State2<double>& from, const motion::State2<double>& velocity_W,
                      double at_s);
  [[nodiscard]] std::array<double, 2> target_at(double t_s) const;

  CommandKind kind_;
  MotionSpec spec_;
  motion::FollowerConfig<double> config_;
  Pose2 start_;
  bool planned_ = true;
  motion::Follower<double, kMaxWaypoints> follower_;
  motion::MovingTarget<double> target_{};
};

}  // namespace omni::bench
