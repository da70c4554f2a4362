#include "omni/core/odometry.hpp"

#include <cmath>

#include "omni/core/checks.hpp"

namespace omni {

Odometry::Odometry(const OmniKinematics& kinematics, double counts_per_rev, const Pose2& X_WB0)
    : X_WB_(X_WB0) {
  check_in_range("odometry.counts_per_rev", counts_per_rev, 0.0, 1e7, "counts", true);
  const double radians_per_count = 2.0 * std::numbers::pi / counts_per_rev;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      counts_to_displacement_.m[i][j] = kinematics.forward_matrix()(i, j) * radians_per_count;
    }
  }
}

const Pose2& Odometry::update(const CountDeltas& delta_counts) noexcept {
  return update_fractional({static_cast<double>(delta_counts[0]), static_cast<double>(delta_counts[1]),
                            static_cast<double>(delta_counts[2])});
}

const Pose2& Odometry::update_fractional(const std::array<double, kNumWheels>& delta_counts) noexcept {
  // The firmware's arithmetic (firmware::DeadReckoning), so that its odometry and this one agree
  // bit for bit: a displacement is a twist held for one unit of time.
  double d[3];
  firmware::displacement(counts_to_displacement_, delta_counts.data(), d);
  last_displacement_B_ = {d[0], d[1], d[2]};
  firmware::Pose<double> pose = {X_WB_.x, X_WB_.y, X_WB_.theta};
  firmware::step_pose(pose, d);
  X_WB_ = {pose.x, pose.y, pose.theta};
  path_length_m_ += std::hypot(last_displacement_B_.vx, last_displacement_B_.vy);
  return X_WB_;
}

void Odometry::reset(const Pose2& X_WB) noexcept {
  X_WB_ = X_WB;
  last_displacement_B_ = {};
  path_length_m_ = 0.0;
}

}  // namespace omni
