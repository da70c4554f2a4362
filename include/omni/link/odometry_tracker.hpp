#pragma once
// The robot's odometry as the bench sees it, from a stream of telemetry: the counts and sequence of
// the first tick fix the start; every later tick that is newer (by sequence number, wrap-safe)
// advances the estimate by its count increments; a duplicate or a late one is counted and never
// used, so no count delta is taken twice; a skipped one is counted as a gap. One implementation for
// the runner's metrics and the viewer's trace.

#include <cstdint>
#include <optional>

#include "omni/core/odometry.hpp"
#include "omni/firmware/portable.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::link {

class OdometryTracker {
 public:
  /// For the robot info describes (its nominal geometry and encoder).
  explicit OdometryTracker(const RobotInfo& info)
      : odometry_(OmniKinematics(info.geometry), info.counts_per_rev) {}

  /// Takes the first tick: its counts and sequence are the start; the estimate starts at X_WB0
  /// where given (a simulated robot's true start), else at the origin.
  void start(const Telemetry& first, const std::optional<Pose2>& X_WB0) noexcept {
    for (int i = 0; i < 3; ++i) {
      last_counts_[i] = first.counts[i];
    }
    first_sequence_ = first.sequence;
    last_sequence_ = first.sequence;
    odometry_.reset(X_WB0.value_or(Pose2{}));
    started_ = true;
  }

  /// Takes a later tick: false (counted in stale()) when its sequence is not newer than the last
  /// taken; else the estimate advances by the count increments, and skipped sequences are counted
  /// in gaps(). Valid after start().
  bool update(const Telemetry& t) noexcept {
    const auto ahead = static_cast<std::int32_t>(t.sequence - last_sequence_);
    if (ahead <= 0) {
      ++stale_;
      return false;
    }
    gaps_ += ahead - 1;
    last_sequence_ = t.sequence;
    CountDeltas delta{};
    for (int i = 0; i < 3; ++i) {
      delta[static_cast<std::size_t>(i)] = firmware::count_delta(t.counts[i], last_counts_[i]);
      last_counts_[i] = t.counts[i];
    }
    odometry_.update(delta);
    return true;
  }

  [[nodiscard]] bool started() const noexcept { return started_; }
  /// X_WB as the encoder counts say.
  [[nodiscard]] const Pose2& pose() const noexcept { return odometry_.pose(); }
  /// Path travelled since the start, m.
  [[nodiscard]] double path_length_m() const noexcept { return odometry_.path_length_m(); }
  /// Firmware ticks from the first tick to the last taken (by sequence number).
  [[nodiscard]] std::int64_t ticks_since_start() const noexcept {
    return static_cast<std::int64_t>(static_cast<std::uint32_t>(last_sequence_ - first_sequence_));
  }
  /// Ticks refused as not newer (duplicates, late ones).
  [[nodiscard]] std::int64_t stale() const noexcept { return stale_; }
  /// Ticks whose telemetry never came (sequence numbers skipped).
  [[nodiscard]] std::int64_t gaps() const noexcept { return gaps_; }

 private:
  Odometry odometry_;
  std::int32_t last_counts_[3] = {0, 0, 0};
  std::uint32_t first_sequence_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::int64_t stale_ = 0;
  std::int64_t gaps_ = 0;
  bool started_ = false;
};

}  // namespace omni::link
