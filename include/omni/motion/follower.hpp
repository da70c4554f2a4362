#pragma once
// A motion segment's reference and its tracker, portable: the one piece of code that follows a goal
// pose, a waypoint path or a closed curve, on the bench ("offboard": bench::MotionReference holds
// one) and in the firmware core ("onboard": the robot's own odometry is its estimate). Planned from
// the estimate when it starts; followed by track() every tick with the reference's velocity at the
// middle of the hold plus lead_s as feedforward; a goal pose whose reference has run more than
// replan_threshold_m from the estimate is planned again from the estimate, at the reference's
// velocity. Portable under the firmware's rules: no heap, no exceptions, no standard library.

#include "body_controller.hpp"
#include "path.hpp"
#include "pose_trajectory.hpp"

namespace omni {
namespace motion {

/// How a Follower keeps to the robot's limits and corrects its error.
template <typename Scalar>
struct FollowerConfig {
  Limits<Scalar> limits;          ///< what plans keep to
  TrackerGains<Scalar> gains;     ///< 1/s
  Scalar lead_s;                  ///< feedforward this far ahead of the hold's middle, s
  Scalar replan_threshold_m;      ///< a goal is planned again when the reference is this far, m
  Scalar period_s;                ///< how long each twist is held (the firmware period), s
};

/// What a Follower follows.
enum FollowKind {
  kFollowNothing = 0,  ///< holds a pose at rest (a plan that could not be made)
  kFollowGoal = 1,     ///< a time-optimal move to a goal pose, planned again when far behind
  kFollowPath = 2,     ///< waypoints passed through at a corner speed
  kFollowCurve = 3,    ///< a closed curve (circle, figure-eight) for a number of laps
};

template <typename Scalar, int MaxWaypoints>
class Follower {
 public:
  Follower() : kind_(kFollowNothing), origin_s_(0), plan_time_s_(0), replans_(0) {
    const State2<Scalar> zero = {Scalar(0), Scalar(0), Scalar(0)};
    start_ = zero;
    goal_ = zero;
    config_.limits.v_max = Scalar(0);
    config_.limits.a_max = Scalar(0);
    config_.limits.omega_max = Scalar(0);
    config_.limits.alpha_max = Scalar(0);
    config_.gains.k_position = Scalar(0);
    config_.gains.k_heading = Scalar(0);
    config_.lead_s = Scalar(0);
    config_.replan_threshold_m = Scalar(0);
    config_.period_s = Scalar(0);
    cache_.t_s = Scalar(-1);
    cache_.plan = -1;
    cache_.pose = zero;
    cache_.velocity = zero;
  }

  /// Holds `at` at rest from the segment's start: the reference of a plan that could not be made.
  void hold(const FollowerConfig<Scalar>& config, const State2<Scalar>& at) {
    begin(config, kFollowNothing, at);
  }

  /// Holds `at` at rest from now on, keeping the goal, the first plan's time and the replans (a
  /// goal that can no longer be planned: an intercept whose target got away).
  void stop_at(const State2<Scalar>& at) {
    kind_ = kFollowNothing;
    start_ = at;
    cache_.t_s = Scalar(-1);
  }

  /// A move from `from` (at rest) to goal, planned at the segment's start.
  void start_goal(const FollowerConfig<Scalar>& config, const State2<Scalar>& from,
                  const State2<Scalar>& goal) {
    begin(config, kFollowGoal, from);
    goal_ = goal;
    const State2<Scalar> rest = {Scalar(0), Scalar(0), Scalar(0)};
    plan_goal(from, rest, Scalar(0));
  }

  /// Through count waypoints (x, y) from `from`'s position, heading held; speeds are capped at the
  /// limits' v_max. False (and a hold at `from`) when no path can be made.
  bool start_path(const FollowerConfig<Scalar>& config, const State2<Scalar>& from,
                  const Scalar (*xy)[2], int count, Scalar speed, Scalar corner_speed) {
    begin(config, kFollowPath, from);
    if (count < 1 || count > MaxWaypoints) {
      kind_ = kFollowNothing;
      goal_ = from;
      return false;
    }
    const Scalar v_max = config.limits.v_max;
    path_.build(from.x, from.y, xy, count,
                                                     speed < v_max ? speed : v_max,
                                                     corner_speed < v_max ? corner_speed : v_max,
                                                     config.limits.a_max);
    goal_.x = xy[count - 1][0];
    goal_.y = xy[count - 1][1];
    goal_.theta = from.theta;
    plan_time_s_ = path_.duration();
    if (!path_.valid()) {
      kind_ = kFollowNothing;
      return false;
    }
    return true;
  }

  /// A closed curve of `shape` and size (radius or length, m) for laps from `from`, in the frame of
  /// its start; the speed is capped at v_max. False (and a hold) when no plan can be made.
  bool start_curve(const FollowerConfig<Scalar>& config, const State2<Scalar>& from, CurveShape shape,
                   Scalar size, Scalar laps, Scalar speed) {
    begin(config, kFollowCurve, from);
    const Scalar v_max = config.limits.v_max;
    curve_.build(shape, size, laps, speed < v_max ? speed : v_max, config.limits.a_max, from.x,
                 from.y, from.theta);
    Scalar vx = Scalar(0);
    Scalar vy = Scalar(0);
    curve_.state_at(curve_.duration(), goal_.x, goal_.y, vx, vy);
    goal_.theta = from.theta;
    plan_time_s_ = curve_.duration();
    if (!curve_.valid()) {
      kind_ = kFollowNothing;
      return false;
    }
    return true;
  }

  /// Plans the move to goal again from `from` at velocity_W (world frame), at_s after the segment's
  /// start: the replanning of a goal, and an intercept's new meeting point.
  void plan_goal(const State2<Scalar>& from, const State2<Scalar>& velocity_W, Scalar at_s,
                 const State2<Scalar>& goal) {
    kind_ = kFollowGoal;
    goal_ = goal;
    plan_goal(from, velocity_W, at_s);
  }

  /// The reference pose and velocity at t_s after the segment's start.
  void state(Scalar t_s, State2<Scalar>& pose, State2<Scalar>& velocity) const {
    if (t_s == cache_.t_s && replans_ == cache_.plan) {
      pose = cache_.pose;
      velocity = cache_.velocity;
      return;
    }
    evaluate(t_s, pose, velocity);
    cache_.t_s = t_s;
    cache_.plan = replans_;
    cache_.pose = pose;
    cache_.velocity = velocity;
  }

  /// The reference at t_s, leaving the cache of the tick's state as it is (to look ahead).
  void peek(Scalar t_s, State2<Scalar>& pose, State2<Scalar>& velocity) const { evaluate(t_s, pose, velocity); }

  /// True when a goal's reference at t_s is more than replan_threshold_m from the estimate.
  OMNI_NODISCARD bool behind(Scalar t_s, const State2<Scalar>& estimate) const {
    if (kind_ != kFollowGoal) {
      return false;
    }
    State2<Scalar> pose;
    State2<Scalar> velocity;
    state(t_s, pose, velocity);
    const Scalar dx = pose.x - estimate.x;
    const Scalar dy = pose.y - estimate.y;
    return sqrt_of(dx * dx + dy * dy) > config_.replan_threshold_m;
  }

  /// The goal planned again from the estimate at the reference's velocity at t_s (counted).
  void replan(Scalar t_s, const State2<Scalar>& estimate) {
    State2<Scalar> pose;
    State2<Scalar> velocity;
    state(t_s, pose, velocity);
    plan_goal(estimate, velocity, t_s);
    ++replans_;
  }

  /// Counts a plan made again from outside (an intercept's new meeting point, a hold).
  void count_replan() { ++replans_; }

  /// The body twist to hold from t_s after the segment's start, from the estimate then (the
  /// estimated pose at t_s). A goal that is behind is planned again first.
  State2<Scalar> command(Scalar t_s, const State2<Scalar>& estimate) {
    if (behind(t_s, estimate)) {
      replan(t_s, estimate);
    }
    return twist(t_s, estimate);
  }

  /// The tracker's twist at t_s without replanning.
  State2<Scalar> twist(Scalar t_s, const State2<Scalar>& estimate) const {
    State2<Scalar> pose;
    State2<Scalar> velocity;
    state(t_s, pose, velocity);
    State2<Scalar> ahead;
    State2<Scalar> velocity_mid;
    state(t_s + Scalar(0.5) * config_.period_s + config_.lead_s, ahead, velocity_mid);
    if (tracker_ != 0) {
      BodyControlInput<Scalar> in;
      in.reference_pose = pose;
      in.reference_velocity = velocity_mid;
      in.estimate = estimate;
      in.hold_s = config_.period_s;
      in.gains = config_.gains;
      return tracker_->twist(in);
    }
    return track(pose, velocity_mid, estimate, config_.gains, config_.period_s);
  }

  /// A body controller of one's own in place of track() from the next twist on (0: track()). Not
  /// owned; it is reset whenever a segment begins.
  void set_tracker(BodyController<Scalar>* tracker) { tracker_ = tracker; }

  /// When the reference ends, s after the segment's start (0 for a hold).
  OMNI_NODISCARD Scalar end_s() const {
    switch (kind_) {
      case kFollowGoal:
        return origin_s_ + goal_plan_.duration();
      case kFollowPath:
        return path_.duration();
      case kFollowCurve:
        return curve_.duration();
      case kFollowNothing:
        break;
    }
    return Scalar(0);
  }

  /// Whether the reference has ended at t_s and the estimate is within position_m and heading_rad
  /// of its end.
  OMNI_NODISCARD bool reached(Scalar t_s, const State2<Scalar>& estimate, Scalar position_m,
                              Scalar heading_rad) const {
    return kind_ != kFollowNothing && !(t_s < end_s()) && within(estimate, position_m, heading_rad);
  }

  /// Whether the estimate is within position_m and heading_rad of the reference's end.
  OMNI_NODISCARD bool within(const State2<Scalar>& estimate, Scalar position_m, Scalar heading_rad) const {
    const Scalar dx = goal_.x - estimate.x;
    const Scalar dy = goal_.y - estimate.y;
    const Scalar dtheta = wrap_angle(goal_.theta - estimate.theta);
    return sqrt_of(dx * dx + dy * dy) <= position_m &&
           (dtheta < Scalar(0) ? -dtheta : dtheta) <= heading_rad;
  }

  OMNI_NODISCARD FollowKind kind() const { return kind_; }
  /// Where the reference ends.
  OMNI_NODISCARD const State2<Scalar>& goal() const { return goal_; }
  /// The first plan's duration (time-optimal under the limits), s.
  OMNI_NODISCARD Scalar plan_time_s() const { return plan_time_s_; }
  /// Plans made again since the start.
  OMNI_NODISCARD int replans() const { return replans_; }
  /// The current goal plan's start, s after the segment's start.
  OMNI_NODISCARD Scalar origin_s() const { return origin_s_; }
  OMNI_NODISCARD const PoseTrajectory<Scalar>& goal_plan() const { return goal_plan_; }

 private:
  void begin(const FollowerConfig<Scalar>& config, FollowKind kind, const State2<Scalar>& from) {
    config_ = config;
    kind_ = kind;
    start_ = from;
    goal_ = from;
    origin_s_ = Scalar(0);
    plan_time_s_ = Scalar(0);
    replans_ = 0;
    cache_.t_s = Scalar(-1);
    cache_.plan = -1;
    if (tracker_ != 0) {
      tracker_->reset();
    }
  }

  void plan_goal(const State2<Scalar>& from, const State2<Scalar>& velocity_W, Scalar at_s) {
    goal_plan_ = PoseTrajectory<Scalar>::plan(from, velocity_W, goal_, config_.limits);
    origin_s_ = at_s;
    if (at_s == Scalar(0)) {
      plan_time_s_ = goal_plan_.duration();
    }
    cache_.t_s = Scalar(-1);
  }

  void evaluate(Scalar t_s, State2<Scalar>& pose, State2<Scalar>& velocity) const {
    pose = start_;
    velocity.x = Scalar(0);
    velocity.y = Scalar(0);
    velocity.theta = Scalar(0);
    switch (kind_) {
      case kFollowGoal:
        goal_plan_.state(t_s - origin_s_, pose, velocity);
        break;
      case kFollowPath:
        path_.state_at(t_s, pose.x, pose.y, velocity.x, velocity.y);
        break;
      case kFollowCurve:
        curve_.state_at(t_s, pose.x, pose.y, velocity.x, velocity.y);
        break;
      case kFollowNothing:
        break;
    }
  }

  struct Cache {
    Scalar t_s;
    int plan;
    State2<Scalar> pose;
    State2<Scalar> velocity;
  };

  FollowerConfig<Scalar> config_;
  FollowKind kind_;
  State2<Scalar> start_;
  State2<Scalar> goal_;
  Scalar origin_s_;
  Scalar plan_time_s_;
  int replans_;
  BodyController<Scalar>* tracker_ = 0;
  PoseTrajectory<Scalar> goal_plan_;
  WaypointPath<Scalar, MaxWaypoints> path_;
  ClosedCurve<Scalar> curve_;
  mutable Cache cache_;
};

}  // namespace motion
}  // namespace omni
