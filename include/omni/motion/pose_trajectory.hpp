#pragma once
// A time-optimal move of the whole pose to rest at a goal: the position as a synchronised 2-D
// bang-bang (BangBang2D) under the linear limits, the heading as its own 1-D bang-bang under the
// angular limits, the shorter way round; and the tracker that follows it: the trajectory's velocity
// as feedforward plus a proportional correction of the world-frame position and heading error,
// turned into the body frame with the estimated heading (advanced by half the tick's turn).
// Portable under the firmware's rules.

#include "bang_bang.hpp"

namespace omni {
namespace motion {

/// A planar pose or velocity: x, y in the world frame (m, m/s), theta about z (rad, rad/s).
template <typename Scalar>
struct State2 {
  Scalar x;
  Scalar y;
  Scalar theta;
};

/// The limits a plan keeps to: |v| <= v_max and |a| <= a_max as vectors (m/s, m/s^2), |omega| <=
/// omega_max and |alpha| <= alpha_max (rad/s, rad/s^2).
template <typename Scalar>
struct Limits {
  Scalar v_max;
  Scalar a_max;
  Scalar omega_max;
  Scalar alpha_max;
};

/// theta wrapped into (-pi, pi].
template <typename Scalar>
inline Scalar wrap_angle(Scalar theta) {
  const Scalar pi = Scalar(3.14159265358979323846);
  const Scalar two_pi = Scalar(6.28318530717958647692);
  while (theta > pi) {
    theta -= two_pi;
  }
  while (theta <= -pi) {
    theta += two_pi;
  }
  return theta;
}

template <typename Scalar>
class PoseTrajectory {
 public:
  PoseTrajectory() {}

  /// Bisection steps of the heading's stretch: 2^-30 of its limits.
  static const int kStretchIterations = 30;

  /// From pose p0 moving at v0 (world frame) to rest at p1, heading the shorter way round. A
  /// heading that would arrive before the position is stretched to arrive with it: its limits are
  /// scaled down together (bisection on the scale; the duration falls as the scale grows), so that
  /// the robot turns while it moves rather than first turning and then moving with the wheels
  /// still catching up with the turn.
  static PoseTrajectory plan(const State2<Scalar>& p0, const State2<Scalar>& v0,
                             const State2<Scalar>& p1, const Limits<Scalar>& limits) {
    PoseTrajectory out;
    out.xy_ = BangBang2D<Scalar>::plan(p0.x, p0.y, v0.x, v0.y, p1.x, p1.y, limits.v_max, limits.a_max);
    const Scalar goal = p0.theta + wrap_angle(p1.theta - p0.theta);
    out.theta_ = BangBang1D<Scalar>::plan(p0.theta, v0.theta, goal, limits.omega_max, limits.alpha_max);
    const Scalar t_xy = out.xy_.duration();
    if (out.theta_.valid() && out.theta_.duration() > Scalar(0) && out.theta_.duration() < t_xy) {
      Scalar lo = Scalar(0);
      Scalar hi = Scalar(1);
      for (int i = 0; i < kStretchIterations; ++i) {
        const Scalar mid = Scalar(0.5) * (lo + hi);
        const BangBang1D<Scalar> slower = BangBang1D<Scalar>::plan(
            p0.theta, v0.theta, goal, limits.omega_max * mid, limits.alpha_max * mid);
        if (slower.duration() > t_xy) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      out.theta_ = BangBang1D<Scalar>::plan(p0.theta, v0.theta, goal, limits.omega_max * hi,
                                            limits.alpha_max * hi);
    }
    return out;
  }

  OMNI_NODISCARD bool valid() const { return xy_.valid() && theta_.valid(); }
  /// Until position and heading are both at rest on the goal, s.
  OMNI_NODISCARD Scalar duration() const {
    return xy_.duration() > theta_.duration() ? xy_.duration() : theta_.duration();
  }
  OMNI_NODISCARD State2<Scalar> pose(Scalar t) const {
    State2<Scalar> p = {xy_.x().position(t), xy_.y().position(t), theta_.position(t)};
    return p;
  }
  OMNI_NODISCARD State2<Scalar> velocity(Scalar t) const {
    State2<Scalar> v = {xy_.x().velocity(t), xy_.y().velocity(t), theta_.velocity(t)};
    return v;
  }
  /// pose(t) and velocity(t) together, each axis integrated once: the same numbers, bit for bit,
  /// at half the cost (on the Arduino's soft floats the tracker's evaluation each tick is most of
  /// a motion tick's time before its telemetry).
  void state(Scalar t, State2<Scalar>& pose, State2<Scalar>& velocity) const {
    xy_.x().state_at(t, pose.x, velocity.x);
    xy_.y().state_at(t, pose.y, velocity.y);
    theta_.state_at(t, pose.theta, velocity.theta);
  }
  OMNI_NODISCARD const BangBang2D<Scalar>& xy() const { return xy_; }
  OMNI_NODISCARD const BangBang1D<Scalar>& heading() const { return theta_; }

 private:
  BangBang2D<Scalar> xy_;
  BangBang1D<Scalar> theta_;
};

/// Proportional gains of the tracker on the world-frame error: 1/s each.
template <typename Scalar>
struct TrackerGains {
  Scalar k_position;
  Scalar k_heading;
};

/// The body twist (vx, vy in the body frame, m/s; omega, rad/s) that follows a reference from the
/// estimated pose, for a twist held hold_s seconds (the firmware period):
///   v_W = v_ref + k_position (p_ref - p_est),  omega = omega_ref + k_heading wrap(theta_ref - theta_est),
///   (vx, vy) = R(-(theta_est + omega hold_s / 2)) v_W.
/// velocity_ref is best taken at the middle of the hold (for constant acceleration the hold's mean
/// velocity), and the body frame is turned by half the hold's rotation, so that a twist held while
/// the robot turns moves it along v_W on average. With a plant that does exactly what it is told the
/// error then decays as (1 - k hold_s) a tick.
template <typename Scalar>
inline State2<Scalar> track(const State2<Scalar>& pose_ref, const State2<Scalar>& velocity_ref,
                            const State2<Scalar>& pose_est, const TrackerGains<Scalar>& gains,
                            Scalar hold_s) {
  const Scalar vx_w = velocity_ref.x + gains.k_position * (pose_ref.x - pose_est.x);
  const Scalar vy_w = velocity_ref.y + gains.k_position * (pose_ref.y - pose_est.y);
  const Scalar omega = velocity_ref.theta + gains.k_heading * wrap_angle(pose_ref.theta - pose_est.theta);
  const Scalar heading = pose_est.theta + omega * hold_s * Scalar(0.5);
  const Scalar c = cos_of(heading);
  const Scalar s = sin_of(heading);
  State2<Scalar> twist_B = {c * vx_w + s * vy_w, -s * vx_w + c * vy_w, omega};
  return twist_B;
}

/// The tracker on a plan at time t: the reference pose at t, its velocity at the middle of the hold.
template <typename Scalar>
inline State2<Scalar> track(const PoseTrajectory<Scalar>& plan, Scalar t, const State2<Scalar>& pose_est,
                            const TrackerGains<Scalar>& gains, Scalar hold_s) {
  return track(plan.pose(t), plan.velocity(t + hold_s * Scalar(0.5)), pose_est, gains, hold_s);
}

}  // namespace motion
}  // namespace omni
