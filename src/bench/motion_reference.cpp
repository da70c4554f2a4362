#include "omni/bench/motion_reference.hpp"

#include <algorithm>
#include <cmath>

namespace omni::bench {
namespace {

motion::State2<double> as_state(const Pose2& p) { return {p.x, p.y, p.theta}; }
Pose2 as_pose(const motion::State2<double>& s) { return {s.x, s.y, s.theta}; }

}  // namespace

MotionReference::MotionReference(const Segment& seg, const Pose2& start, const MotionSetup& setup,
                                 double period_s)
    : kind_(seg.command),
      spec_(seg.motion),
      config_(setup.settings.follower<double>(period_s)),
      start_(start) {
  const TargetSpec& t = spec_.target;
  target_ = {t.x_m, t.y_m, t.vx_mps, t.vy_mps, t.bounded, t.x_min_m, t.x_max_m, t.y_min_m, t.y_max_m};
  const motion::State2<double> from = as_state(start);
  switch (kind_) {
    case CommandKind::kGoto:
      follower_.start_goal(config_, from, {spec_.x_m, spec_.y_m, deg_to_rad(spec_.theta_deg)});
      break;
    case CommandKind::kPath: {
      double xy[kMaxWaypoints][2];
      const int n = static_cast<int>(std::min<std::size_t>(spec_.waypoints.size(), kMaxWaypoints));
      for (int i = 0; i < n; ++i) {
        xy[i][0] = spec_.waypoints[static_cast<std::size_t>(i)][0];
        xy[i][1] = spec_.waypoints[static_cast<std::size_t>(i)][1];
      }
      // No waypoints: validate() refuses it; a hand-made segment gets no plan.
      planned_ = follower_.start_path(config_, from, xy, n, spec_.speed_mps, spec_.corner_speed_mps);
      break;
    }
    case CommandKind::kCircle:
      planned_ = follower_.start_curve(config_, from, motion::kCircle, spec_.radius_m, spec_.laps,
                                       spec_.speed_mps);
      break;
    case CommandKind::kFigureEight:
      planned_ = follower_.start_curve(config_, from, motion::kFigureEight, spec_.size_m, spec_.laps,
                                       spec_.speed_mps);
      break;
    case CommandKind::kIntercept:
      follower_.hold(config_, from);  // until a meeting point is found
      planned_ = plan_intercept(from, {0.0, 0.0, 0.0}, 0.0);
      break;
    default:
      planned_ = false;
      follower_.hold(config_, from);
      break;
  }
}

bool MotionReference::plan_intercept(const motion::State2<double>& from,
                                     const motion::State2<double>& velocity_W, double at_s) {
  // The target from now on: its state now, moving on as before (a bounce keeps its box).
  motion::MovingTarget<double> ahead = target_;
  target_.state_at(at_s, ahead.x, ahead.y, ahead.vx, ahead.vy);
  const double meet_s = motion::intercept_time(from.x, from.y, velocity_W.x, velocity_W.y, ahead,
                                               config_.limits.v_max, config_.limits.a_max,
                                               kInterceptHorizonS, kInterceptStepS);
  if (meet_s < 0.0) {
    return false;
  }
  motion::State2<double> goal{0.0, 0.0, start_.theta};
  double vx = 0.0;
  double vy = 0.0;
  ahead.state_at(meet_s, goal.x, goal.y, vx, vy);
  follower_.plan_goal(from, velocity_W, at_s, goal);
  return true;
}

Twist2 MotionReference::command(double t_s, const Pose2& estimate) {
  const motion::State2<double> est = as_state(estimate);
  if (kind_ != CommandKind::kIntercept) {
    const motion::State2<double> twist = follower_.command(t_s, est);
    return {twist.x, twist.y, twist.theta};
  }
  // An intercept whose plan has run out without the target (the robot came late, the ball went on)
  // is planned again from the robot to where the ball is going, and so is one whose reference has
  // run away from the robot. A ball at rest on the meeting point has gone nowhere: the reference
  // holds it, so the tracker goes on closing the gap as a goto's does. Planned again from the
  // robot, it had no gap to close: a robot held by its wheels' friction 2.5 cm short of a ball at
  // rest was planned again 38 times in 20 s and never reached it.
  if (planned_) {
    double bx = 0.0;
    double by = 0.0;
    double bvx = 0.0;
    double bvy = 0.0;
    target_.state_at(t_s, bx, by, bvx, bvy);
    const motion::State2<double>& meet = follower_.goal();
    const bool at_rest_there = bvx == 0.0 && bvy == 0.0 && bx == meet.x && by == meet.y;
    const bool missed = t_s - follower_.origin_s() >= follower_.goal_plan().duration() && !at_rest_there &&
                        !reached(t_s, estimate);
    if (missed || follower_.behind(t_s, est)) {
      motion::State2<double> pose{};
      motion::State2<double> velocity{};
      follower_.state(t_s, pose, velocity);
      if (!plan_intercept(est, velocity, t_s)) {
        planned_ = false;
        follower_.stop_at(est);  // no meeting point any more: hold where it is
      }
      follower_.count_replan();
    }
  }
  const motion::State2<double> twist = follower_.twist(t_s, est);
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
  follower_.state(t_s, pose, velocity);
  MotionSample out;
  out.reference = as_pose(pose);
  out.goal = as_pose(follower_.goal());
  if (kind_ == CommandKind::kIntercept) {
    out.target = target_at(t_s);
  }
  out.plan_time_s = planned_ || follower_.replans() > 0 ? follower_.plan_time_s() : NAN;
  out.replans = follower_.replans();
  return out;
}

std::vector<std::array<double, 2>> MotionReference::ahead(double t_s, std::size_t points) const {
  motion::State2<double> pose{};
  motion::State2<double> velocity{};
  const double end_s = follower_.end_s();
  if (!(t_s < end_s) || points < 2) {
    follower_.peek(t_s, pose, velocity);
    return {{pose.x, pose.y}};
  }
  std::vector<std::array<double, 2>> out;
  out.reserve(points);
  for (std::size_t k = 0; k < points; ++k) {
    const double at = k + 1 == points ? end_s : t_s + (end_s - t_s) * static_cast<double>(k) / static_cast<double>(points - 1);
    follower_.peek(at, pose, velocity);
    out.push_back({pose.x, pose.y});
  }
  return out;
}

bool MotionReference::reached(double t_s, const Pose2& estimate) const {
  const double tolerance_m = spec_.tolerance.position_m;
  if (kind_ == CommandKind::kIntercept) {
    const std::array<double, 2> t = target_at(t_s);
    return planned_ && std::hypot(t[0] - estimate.x, t[1] - estimate.y) <= tolerance_m;
  }
  return planned_ && follower_.reached(t_s, as_state(estimate), tolerance_m,
                                       deg_to_rad(spec_.tolerance.heading_deg));
}

bool MotionReference::within(const Pose2& estimate) const {
  return follower_.within(as_state(estimate), spec_.tolerance.position_m,
                          deg_to_rad(spec_.tolerance.heading_deg));
}

}  // namespace omni::bench
