#pragma once
// The firmware's own odometry: count increments -> body displacement through a 3x3 matrix (the
// forward kinematics times 2 pi / counts per turn, computed on the host from the geometry, as the
// twist map is) -> an exact SE(2) step. The host's omni::Odometry takes its steps with the same two
// functions, so that a double build gives the bench's numbers bit for bit
// (tests/firmware/dead_reckoning_test.cpp holds it to that).

#include "../motion/bang_bang.hpp"
#include "portable.hpp"

namespace omni {
namespace firmware {

/// displacement_j = sum_i m[j][i] delta_counts_i: (dx m, dy m, dtheta rad) in the body frame at the
/// interval's start.
template <typename Scalar>
struct OdometryMap {
  Scalar m[3][3];
};

template <typename Scalar>
struct Pose {
  Scalar x;
  Scalar y;
  Scalar theta;  ///< not wrapped: it counts whole turns
};

/// d = map * delta: the body displacement of count increments delta (as Scalars), each row summed
/// from the first column on.
template <typename Scalar>
inline void displacement(const OdometryMap<Scalar>& map, const Scalar delta[3], Scalar d[3]) {
  for (int j = 0; j < 3; ++j) {
    d[j] = map.m[j][0] * delta[0] + map.m[j][1] * delta[1] + map.m[j][2] * delta[2];
  }
}

/// pose <- pose * exp(d): the exact SE(2) step of a body displacement d (dx, dy, dtheta) taken at
/// a constant rate.
template <typename Scalar>
inline void step_pose(Pose<Scalar>& pose, const Scalar d[3]) {
  const Scalar phi = d[2];
  Scalar a;  // sin(phi) / phi
  Scalar b;  // (1 - cos(phi)) / phi
  if (motion::abs_of(phi) < Scalar(1e-4)) {
    // Taylor series; the first omitted terms are below 1e-17 at |phi| = 1e-4.
    const Scalar phi2 = phi * phi;
    a = Scalar(1) - phi2 / Scalar(6) + phi2 * phi2 / Scalar(120);
    b = phi / Scalar(2) - phi * phi2 / Scalar(24);
  } else {
    a = motion::sin_of(phi) / phi;
    b = (Scalar(1) - motion::cos_of(phi)) / phi;
  }
  const Scalar sx = a * d[0] - b * d[1];
  const Scalar sy = b * d[0] + a * d[1];
  const Scalar c = motion::cos_of(pose.theta);
  const Scalar s = motion::sin_of(pose.theta);
  pose.x = pose.x + c * sx - s * sy;
  pose.y = pose.y + s * sx + c * sy;
  pose.theta = pose.theta + phi;
}

template <typename Scalar>
class DeadReckoning {
 public:
  DeadReckoning() {
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) {
        map_.m[j][i] = Scalar(0);
      }
      last_[j] = 0;
    }
    pose_.x = Scalar(0);
    pose_.y = Scalar(0);
    pose_.theta = Scalar(0);
  }

  /// Starts at the origin from the counters now.
  DeadReckoning(const OdometryMap<Scalar>& map, const int32_t counts[3]) : DeadReckoning() {
    map_ = map;
    for (int i = 0; i < 3; ++i) {
      last_[i] = counts[i];
    }
  }

  /// Advances by the counters' increments since the last call (wrap-safe).
  void update(const int32_t counts[3]) {
    Scalar delta[3];
    for (int i = 0; i < 3; ++i) {
      delta[i] = static_cast<Scalar>(count_delta(counts[i], last_[i]));
      last_[i] = counts[i];
    }
    Scalar d[3];
    displacement(map_, delta, d);
    step_pose(pose_, d);
  }

  /// The pose from now on (the counters' last values stay the base).
  void set_pose(const Pose<Scalar>& pose) { pose_ = pose; }

  /// Restarts from the counters now, keeping the pose.
  void rebase(const int32_t counts[3]) {
    for (int i = 0; i < 3; ++i) {
      last_[i] = counts[i];
    }
  }

  OMNI_NODISCARD const Pose<Scalar>& pose() const { return pose_; }

 private:
  OdometryMap<Scalar> map_;
  int32_t last_[3];
  Pose<Scalar> pose_;
};

}  // namespace firmware
}  // namespace omni
