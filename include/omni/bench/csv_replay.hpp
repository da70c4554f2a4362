#pragma once
// A run's telemetry.csv played back as a robot, so that `omni-bench analyze` can compute a
// scenario's metrics again from a run folder (after a metric changed, or from a run made
// elsewhere). The file is checked as it is read: a bad one is refused with its line and column.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "omni/link/robot_link.hpp"

namespace omni::bench {

/// A telemetry.csv as a robot: its rows are the ticks, its true columns the ground truth.
class CsvReplayLink final : public link::RobotLink {
 public:
  /// Parses csv_text (as telemetry_csv writes it, or the older file without the segment name,
  /// firmware counters and true slip, current and voltage, which then read as 0); source names it
  /// in messages. info describes the robot that ran (from the run's robot.yaml); simulated is set
  /// when the file has true columns. A row whose true fields are all empty has no ground truth.
  /// @throws omni::FileError "<source>:<line>: <column>: <what>" for a malformed file.
  CsvReplayLink(const std::string& csv_text, const std::string& source, link::RobotInfo info);

  [[nodiscard]] const link::RobotInfo& info() const override { return info_; }
  /// A recording obeys no one, but it echoes the command's sequence as the robot did.
  link::LinkStatus send(const link::Command& command) override;
  /// The next row; kLost after the last.
  link::LinkStatus next(link::TickSample& tick) override;
  bool set_gains(double, double) override { return false; }  // a recording obeys no one
  bool set_period(double) override { return false; }
  bool set_conditions(const link::Conditions&) override { return info_.simulated; }

  [[nodiscard]] std::size_t size() const noexcept { return rows_.size(); }

 private:
  struct Row {
    link::Telemetry telemetry;
    std::int64_t tick = 0;
    std::optional<link::TruthSample> truth;
  };
  link::RobotInfo info_;
  std::vector<Row> rows_;
  std::size_t next_ = 0;
  std::uint32_t command_sequence_ = 0;
  bool started_ = false;
};

/// The text of a file, for CsvReplayLink. @throws omni::FileError naming the path.
[[nodiscard]] std::string read_csv_file(const std::string& path);

}  // namespace omni::bench
