#pragma once
// A run's telemetry.csv played back as a robot, so that `omni-bench analyze` can compute a
// scenario's metrics again from a run folder (after a metric changed, or from a run made
// elsewhere). The file is checked as it is read: a bad one is refused with its line and column.

#include <array>
#include <atomic>
#include <cstdint>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/link/robot_link.hpp"

namespace omni::bench {

/// A telemetry.csv as a robot: its rows are the ticks, its true columns the ground truth. The file
/// is read twice and held never: once through when the link is made (every row checked, so that a
/// bad file is refused before a run starts), then a row per next(). A log of hours replays in the
/// memory of a row.
class CsvReplayLink final : public link::RobotLink {
 public:
  /// Reads csv_text (as telemetry_csv writes it, or the older file without the segment name,
  /// firmware counters and true slip, current and voltage, which then read as 0); source names it
  /// in messages. info describes the robot that ran (from the run's robot.yaml); simulated is set
  /// when the file has true columns. A row whose true fields are all empty has no ground truth.
  /// @throws omni::FileError "<source>:<line>: <column>: <what>" for a malformed file.
  CsvReplayLink(const std::string& csv_text, const std::string& source, link::RobotInfo info);
  /// The same from a file. @throws omni::FileError naming it when it cannot be read or is malformed.
  [[nodiscard]] static std::unique_ptr<CsvReplayLink> open(const std::string& path,
                                                           link::RobotInfo info);
  ~CsvReplayLink() override;

  [[nodiscard]] const link::RobotInfo& info() const override { return info_; }
  /// A recording obeys no one, but it echoes the command's sequence as the robot did.
  link::LinkStatus send(const link::Command& command) override;
  /// The next row; kLost after the last.
  link::LinkStatus next(link::TickSample& tick) override;
  bool set_gains(double, double) override { return false; }  // a recording obeys no one
  bool set_period(double) override { return false; }
  bool set_conditions(const link::Conditions&) override { return info_.simulated; }
  /// Refused: an onboard run (tracker: robot) cannot be replayed from the file, which does not hold
  /// what the robot did. It has no column for the firmware's motion state or replans (nor its own
  /// odometry and reference as such), so an onboard segment would never see its reference end and
  /// would run on to its timeout through the rows of the segments after it. The runner ends such a
  /// run at its start (IncompleteCause::kRefused) rather than give other numbers; an LCM recording
  /// (LogReplayLink) replays it.
  bool set_pose(const Pose2&) override { return false; }
  bool send_waypoints(const std::vector<std::array<double, 2>>&) override { return false; }

  /// Rows (ticks) in the file.
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  /// Sets *flag once the last row has been given: a run cancelled on it ends as the recorded run
  /// did when that was interrupted (analyze), not as a robot that fell silent.
  void signal_end(std::atomic<bool>* flag) noexcept { end_flag_ = flag; }

 private:
  struct Row {
    link::Telemetry telemetry;
    std::int64_t tick = 0;
    std::optional<link::TruthSample> truth;
  };
  CsvReplayLink(std::unique_ptr<std::istream> in, std::string source, link::RobotInfo info);
  [[noreturn]] void fail(const std::string& column, const std::string& what) const;
  // The next record's fields; false at the end of the file.
  bool read_fields(std::vector<std::string>& fields);
  // The next row, checked; false at the end of the file.
  bool read_row(Row& row);
  [[nodiscard]] std::size_t column(const char* name) const;

  link::RobotInfo info_;
  std::unique_ptr<std::istream> in_;
  std::string source_;
  std::vector<std::string> header_;
  bool truth_ = false;
  bool counters_ = false;
  int line_no_ = 0;             // of the last line read
  std::int64_t last_tick_ = -1;
  double last_time_s_ = -1.0;   // of that row
  std::streampos data_start_;   // where the rows begin
  std::size_t size_ = 0;
  std::uint32_t command_sequence_ = 0;
  bool started_ = false;
  std::size_t given_ = 0;                  // rows given by next()
  std::atomic<bool>* end_flag_ = nullptr;  // see signal_end
};

}  // namespace omni::bench
