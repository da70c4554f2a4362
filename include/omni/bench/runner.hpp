#pragma once
// Runs one case of a scenario on any robot link, tick by tick, and keeps what it saw.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/scenario.hpp"
#include "omni/core/se2.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::bench {

/// One firmware tick as the bench saw it.
struct TickRecord {
  int cycle = 0;
  int segment = 0;                  ///< index into the case's sequence
  std::int64_t tick = 0;            ///< firmware ticks since the run started, from the sequence
  double t_s = 0.0;                 ///< since the run started: tick x T
  link::Telemetry telemetry;
  Pose2 odometry;                   ///< X_WB from the encoder counts (what the robot knows)
  std::optional<link::TruthSample> truth;
  CommandKind command = CommandKind::kStop;
  std::array<double, 3> command_values{0, 0, 0};  ///< as sent (a world twist already in the body)
};

/// Where one segment of one cycle lies in the ticks.
struct SegmentSpan {
  int cycle = 0;
  int segment = 0;
  std::size_t first = 0;  ///< index of its first tick
  std::size_t last = 0;   ///< index of its last tick
  bool timed_out = false;
};

/// Everything one case run produced.
struct CaseRun {
  std::string case_name;
  link::RobotInfo info;
  std::uint64_t seed = 0;
  std::vector<Segment> sequence;  ///< the sequence that ran
  std::vector<TickRecord> ticks;  ///< ticks[0] is the state before the first segment
  std::vector<SegmentSpan> spans;
  bool complete = true;
  std::string incomplete_reason;
  std::int64_t telemetry_stale = 0;  ///< duplicates or late ones (sequence not newer): ignored
  std::int64_t telemetry_gaps = 0;   ///< ticks whose telemetry never came (sequence skipped)
};

/// Called every so many ticks with (ticks done, a rough total), for progress lines; may be empty.
using Progress = std::function<void(std::size_t, std::size_t)>;

/// Runs the case on the link: a stop command and the first tick that shows it in force (to read the
/// counters and fix the start, see docs/lcm.md), then the
/// sequence for scenario.cycles cycles. Every tick the segment's command is sent again (keeping the
/// robot's watchdog fed); a world twist is turned into a body twist with the odometry heading. With
/// a simulated link and a variation in the scenario, the battery voltage is drawn per cycle
/// (RandomStream::kRun) and each wheel's rolling resistance per segment (kSegment) from seed.
/// A lost link, or cancel becoming true (Ctrl-C), ends the run with complete = false, after a stop
/// command to the robot.
[[nodiscard]] CaseRun run_case(link::RobotLink& link, const Scenario& scenario, const Case& c,
                               std::uint64_t seed, const Progress& progress = {},
                               const std::atomic<bool>* cancel = nullptr);

}  // namespace omni::bench
