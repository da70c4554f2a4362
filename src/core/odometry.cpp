#include "omni/core/odometry.hpp"

#include <cmath>

#include "omni/core/checks.hpp"

namespace omni {

Odometry::Odometry(const OmniKinematics& kinematics, double counts_per_rev, const Pose2& X_WB0)
    : X_WB_(X_WB0) {
  check_in_range("odometry.counts_per_rev", counts_per_rev, 0.0, 1e7, "counts", true);
  counts_to_displacement_ =
      kinematics.forward_matrix() * (2.0 * std::numbers::pi / counts_per_rev);
}

const Pose2& Odometry::update(const CountDeltas& delta_counts) noexcept {
  const Eigen::Vector3d counts(static_cast<double>(delta_counts[0]),
                               static_cast<double>(delta_counts[1]),
                               static_cast<double>(delta_counts[2]));
  last_displacement_B_ = Twist2::from_vector(counts_to_displacement_ * counts);
  // A displacement is a twist held for one unit of time.
  X_WB_ = integrate(X_WB_, last_displacement_B_, 1.0);
  path_length_m_ += std::hypot(last_displacement_B_.vx, last_displacement_B_.vy);
  return X_WB_;
}

void Odometry::reset(const Pose2& X_WB) noexcept {
  X_WB_ = X_WB;
  last_displacement_B_ = {};
  path_length_m_ = 0.0;
}

}  // namespace omni
