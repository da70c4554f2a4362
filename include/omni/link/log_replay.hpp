#pragma once
// A recorded robot: the telemetry and ground truth of one robot read from an LCM log file
// (lcm-logger's format), served tick by tick through RobotLink, so that the bench's runner and
// metrics turn a recording into the same numbers as the live run (omni-bench analyze).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "omni/link/robot_link.hpp"

namespace omni::link {

class LogReplayLink final : public RobotLink {
 public:
  /// Reads every TELEMETRY, GROUND_TRUTH and STATUS message of the robot called name from the log.
  /// The replay starts, as the runner does, at the first telemetry after the bench's first command
  /// of a run (COMMAND with sequence 1) that shows that command in force (command_sequence 1). A recording started later, or one with a gap
  /// in the telemetry sequence (lost packets), is refused.
  /// @throws omni::FileError naming the file when it cannot be read or holds no telemetry.
  LogReplayLink(const std::string& path, const std::string& name);

  [[nodiscard]] const RobotInfo& info() const override { return info_; }
  LinkStatus send(const Command&) override { return LinkStatus::kOk; }  // a recording obeys no one
  /// The next recorded tick; kLost at the end of the recording.
  LinkStatus next(TickSample& tick) override;
  bool set_gains(double, double) override { return false; }  // a recording obeys no one
  bool set_period(double) override { return false; }
  bool set_conditions(const Conditions&) override { return info_.simulated; }
  /// An onboard run (tracker: robot) sets the pose and sends a path's waypoints: the recording
  /// already holds what the robot did with them (the telemetry's pose, reference, motion state and
  /// replans), so the replay takes them, as it takes the conditions, and the runner goes on.
  bool set_pose(const Pose2&) override { return true; }
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override {
    return !xy.empty() && xy.size() <= static_cast<std::size_t>(firmware::kMaxPathPoints);
  }

  /// Ticks in the recording from the start of the run.
  [[nodiscard]] std::size_t size() const noexcept { return ticks_.size(); }

 private:
  RobotInfo info_;
  std::vector<TickSample> ticks_;
  std::size_t next_ = 0;
};

}  // namespace omni::link
