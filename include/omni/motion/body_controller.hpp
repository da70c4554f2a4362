#pragma once
// The user's own body controller: the extension point a Follower calls each tick in place of its
// tracker (track() in pose_trajectory.hpp), in the firmware core ("onboard") and on the bench
// ("offboard") alike. Under the firmware's rules: no heap, no exceptions, no standard library;
// C++11. docs/own-controller.md.

#include "pose_trajectory.hpp"

namespace omni {
namespace motion {

/// What a Follower hands a body controller each tick.
template <typename Scalar>
struct BodyControlInput {
  State2<Scalar> reference_pose;      ///< the plan's pose at this tick (world frame; m, m, rad)
  State2<Scalar> reference_velocity;  ///< the plan's velocity at the middle of the hold plus lead_s
  State2<Scalar> estimate;            ///< the pose estimate (the odometry on the robot)
  Scalar hold_s;                      ///< how long the twist is held: the firmware period, s
  TrackerGains<Scalar> gains;         ///< the robot file's motion gains, 1/s
};

/// A body controller: the body twist (vx, vy in the body frame, m/s; omega, rad/s) to hold next.
template <typename Scalar>
class BodyController {
 public:
  virtual State2<Scalar> twist(const BodyControlInput<Scalar>& in) = 0;

  /// A new segment begins (a goal, a path, a curve or a hold; not a replan within one): forgets
  /// the past.
  virtual void reset() = 0;

 protected:
  ~BodyController() {}  // not deleted through this interface: objects on the robot are static
};

}  // namespace motion
}  // namespace omni
