#pragma once
// Dead reckoning from encoder count increments: counts -> wheel angle increments -> body
// displacement (forward kinematics) -> exact SE(2) step.

#include <array>
#include <cstdint>

#include "omni/core/kinematics.hpp"
#include "omni/core/se2.hpp"
#include "omni/firmware/dead_reckoning.hpp"

namespace omni {

/// Count increments of the three wheels over one sample interval, in wheel order.
using CountDeltas = std::array<std::int32_t, kNumWheels>;

/// Integrates the pose X_WB from encoder count increments, assuming each wheel turned at a constant
/// rate within the interval (so the body twist was constant and the SE(2) step is exact).
class Odometry {
 public:
  /// @param kinematics the robot's kinematic maps (copied).
  /// @param counts_per_rev encoder counts per wheel revolution; allowed (0, 1e7].
  /// @param X_WB0 the starting pose.
  /// @throws std::invalid_argument if counts_per_rev is out of range.
  Odometry(const OmniKinematics& kinematics, double counts_per_rev, const Pose2& X_WB0 = {});

  /// Advances by one interval: wheel angle increments dphi_i = 2 pi delta_i / CPR, body displacement
  /// (dx, dy, dtheta)_B = M^-1 dphi, and X_WB <- X_WB * exp(displacement). Valid immediately.
  /// @returns the new pose.
  const Pose2& update(const CountDeltas& delta_counts) noexcept;
  /// The same from increments that need not be whole counts (an encoder of unlimited resolution:
  /// a wheel angle increment times CPR / 2 pi); update(d) is update_fractional(d as doubles).
  const Pose2& update_fractional(const std::array<double, kNumWheels>& delta_counts) noexcept;

  /// Restarts from pose X_WB.
  void reset(const Pose2& X_WB = {}) noexcept;

  /// The current pose estimate X_WB.
  [[nodiscard]] const Pose2& pose() const noexcept { return X_WB_; }

  /// The body displacement (dx m, dy m, dtheta rad) of the last update(), in the body frame at its start.
  [[nodiscard]] const Twist2& last_displacement_B() const noexcept { return last_displacement_B_; }

  /// Distance travelled along the path so far, m (sum of |(dx, dy)| over updates).
  [[nodiscard]] double path_length_m() const noexcept { return path_length_m_; }

 private:
  firmware::OdometryMap<double> counts_to_displacement_;  // M^-1 * (2 pi / CPR), as the firmware's
  Pose2 X_WB_;
  Twist2 last_displacement_B_;
  double path_length_m_ = 0.0;
};

}  // namespace omni
