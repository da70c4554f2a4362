#include "omni/bench/motion_reference.hpp"

#include <algorithm>
#include <cmath>

namespace omni::bench {
namespace {

motion::State2<double> as_state(const Pose2& p) { return {p.x, p.y, p.theta}; }

}  // namespace

MotionReference::MotionReference(const Segment& seg, const Pose2& start, const MotionSetup& setup,
                                 double period_s)
    : kind_(seg.command),
      spec_(seg.motion),
      settings_(setup.settings),
      limits_(setup.settings.limits()),
      period_s_(period_s),
      start_(start),
      goal_(start) {
  const TargetSpec& t = spec_.target;
  target_ = {t.x_m, t.y_m, t.vx_mps, t.vy_mps, t.bounded, t.x_min_m, t.x_max_m, t.y_min_m, t.y_max_m};
  switch (kind_) {
    case CommandKind::kGoto:
      goal_ = {spec_.x_m, spec_.y_m, deg_to_rad(spec_.theta_deg)};
      plan_pose(start, {}, 0.0);
      break;
    case CommandKind::kPath: {
      double xy[kMaxWaypoints][2];
      const int n = static_cast<int>(std::min<std::size_t>(spec_.waypoints.size(), kMaxWaypoints));
      if (n == 0) {  // validate() refuses it; a hand-made segment gets no plan
        planned_ = false;
        break;
      }
      for (int i = 0; i < n; ++i) {
        xy[i][0] = spec_.waypoints[static_cast<std::size_t>(i)][0];
        xy[i][1] = spec_.waypoints[static_cast<std::size_t>(i)][1];
      }
      path_ = motion::WaypointPath<double, kMaxWaypoints>::plan(
          start.x, start.y, xy, n, std::min(spec_.speed_mps, limits_.v_max),
          std::min(spec_.corner_speed_mps, limits_.v_max), limits_.a_max);
      planned_ = path_.valid();
      goal_ = {xy[n - 1][0], xy[n - 1][1], start.theta};
      plan_time_s_ = path_.duration();
      break;
    }
    case CommandKind::kCircle:
    case CommandKind::kFigureEight: {
      const bool circle = kind_ == CommandKind::kCircle;
      curve_ = motion::ClosedCurve<double>::plan(circle ? motion::kCircle : motion::kFigureEight,
                                                 circle ? spec_.radius_m : spec_.size_m, spec_.laps,
                                                 std::min(spec_.speed_mps, limits_.v_max),
                                                 limits_.a_max, start.x, start.y, start.theta);
      planned_ = curve_.valid();
      double vx = 0.0;
      double vy = 0.0;
      curve_.state_at(curve_.duration(), goal_.x, goal_.y, vx, vy);
      goal_.theta = start.theta;
      plan_time_s_ = curve_.duration();
      break;
    }
    case CommandKind::kIntercept:
      planned_ = plan_intercept(start, {}, 0.0);
      break;
    default:
      planned_ = false;
      break;
  }
}

void MotionReference::plan_pose(const Pose2& from, const Twist2& velocity_W, double at_s) {
  pose_plan_ = motion::PoseTrajectory<double>::plan(as_state(from), {velocity_W.vx, velocity_W.vy, velocity_W.omega},
                                                    as_state(goal_), limits_);
  origin_s_ = at_s;
  if (at_s == 0.0) {
    plan_time_s_ = pose_plan_.duration();
  }
}

bool MotionReference::plan_intercept(const Pose2& from, const Twist2& velocity_W, double at_s) {
  // The target from now on: its state now, moving on as before (a bounce keeps its box).
  motion::MovingTarget<double> ahead = target_;
  target_.state_at(at_s, ahead.x, ahead.y, ahead.vx, ahead.vy);
  const double meet_s = motion::intercept_time(from.x, from.y, velocity_W.vx, velocity_W.vy, ahead,
                                               limits_.v_max, limits_.a_max, kInterceptHorizonS,
                                               kInterceptStepS);
  if (meet_s < 0.0) {
    return false;
  }
  double vx = 0.0;
  double vy = 0.0;
  ahead.state_at(meet_s, goal_.x, goal_.y, vx, vy);
  goal_.theta = start_.theta;
  plan_pose(from, velocity_W, at_s);
  return true;
}

void MotionReference::state(double t_s, motion::State2<double>& pose,
                            motion::State2<double>& velocity) const {
  const int plan = planned_ ? replans_ : -2 - replans_;  // a new plan, or none, is another state
  if (t_s == cached_.t_s && plan == cached_.plan) {
    pose = cached_.pose;
    velocity = cached_.velocity;
    return;
  }
  evaluate(t_s, pose, velocity);
  cached_ = {t_s, plan, pose, velocity};
}

void MotionReference::evaluate(double t_s, motion::State2<double>& pose,
                               motion::State2<double>& velocity) const {
  pose = as_state(start_);
  velocity = {0.0, 0.0, 0.0};
  if (!planned_) {
    return;
  }
  switch (kind_) {
    case CommandKind::kGoto:
    case CommandKind::kIntercept:
      pose = pose_plan_.pose(t_s - origin_s_);
      velocity = pose_plan_.velocity(t_s - origin_s_);
      break;
    case CommandKind::kPath:
      path_.state_at(t_s, pose.x, pose.y, velocity.x, velocity.y);
      break;
    case CommandKind::kCircle:
    case CommandKind::kFigureEight:
      curve_.state_at(t_s, pose.x, pose.y, velocity.x, velocity.y);
      break;
    default:
      break;
  }
}

Twist2 MotionReference::command(double t_s, const Pose2& estimate) {
  motion::State2<double> pose{};
  motion::State2<double> velocity{};
  state(t_s, pose, velocity);
  const bool replans = planned_ && (kind_ == CommandKind::kGoto || kind_ == CommandKind::kIntercept);
  // An intercept whose plan has run out without the target (the robot came late, the ball went on)
  // is planned again too: the meeting point has moved.
  const bool missed = kind_ == CommandKind::kIntercept && planned_ &&
                      t_s - origin_s_ >= pose_plan_.duration() && !reached(t_s, estimate);
  if (replans && (missed || std::hypot(pose.x - estimate.x, pose.y - estimate.y) > settings_.replan_threshold_m)) {
    const Twist2 v_W{velocity.x, velocity.y, velocity.theta};
    if (kind_ == CommandKind::kGoto) {
      plan_pose(estimate, v_W, t_s);
    } else if (!plan_intercept(estimate, v_W, t_s)) {
      planned_ = false;
      start_ = estimate;  // no meeting point any more: hold where it is
      cached_ = {};
    }
    ++replans_;
    state(t_s, pose, velocity);
  }
  motion::State2<double> ahead{};
  motion::State2<double> velocity_mid{};
  state(t_s + 0.5 * period_s_ + settings_.lead_s, ahead, velocity_mid);
  const motion::State2<double> twist =
      motion::track(pose, velocity_mid, as_state(estimate), settings_.gains(), period_s_);
  return {twist.x, twist.y, twist.theta};
}

std::array<double, 2> MotionReference::target_at(double t_s) const {
  std::array<double, 2> out{};
  double vx = 0.0;
  double vy = 0.0;
  target_.state_at(t_s, out[0], out[1], vx, vy);
  return out;
}

MotionSample MotionReference::sample(double t_s) const {
  motion::State2<double> pose{};
  motion::State2<double> velocity{};
  state(t_s, pose, velocity);
  MotionSample out;
  out.reference = {pose.x, pose.y, pose.theta};
  out.goal = goal_;
  if (kind_ == CommandKind::kIntercept) {
    out.target = target_at(t_s);
  }
  out.plan_time_s = planned_ || replans_ > 0 ? plan_time_s_ : NAN;
  out.replans = replans_;
  return out;
}

bool MotionReference::reached(double t_s, const Pose2& estimate) const {
  const double tolerance_m = spec_.tolerance.position_m;
  if (kind_ == CommandKind::kIntercept) {
    const std::array<double, 2> t = target_at(t_s);
    return planned_ && std::hypot(t[0] - estimate.x, t[1] - estimate.y) <= tolerance_m;
  }
  if (!planned_) {
    return false;
  }
  double end_s = 0.0;
  switch (kind_) {
    case CommandKind::kGoto:
      end_s = origin_s_ + pose_plan_.duration();
      break;
    case CommandKind::kPath:
      end_s = path_.duration();
      break;
    default:
      end_s = curve_.duration();
      break;
  }
  return t_s >= end_s && std::hypot(goal_.x - estimate.x, goal_.y - estimate.y) <= tolerance_m &&
         std::abs(motion::wrap_angle(goal_.theta - estimate.theta)) <=
             deg_to_rad(spec_.tolerance.heading_deg);
}

}  // namespace omni::bench
